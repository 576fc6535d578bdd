"""The simulated robot's body as the dialogue's :class:`MotionPort`: the skills of
:mod:`teachbot.agent.skills` on a :class:`~teachbot.robot.sim.world.SimWorld`,
each action an :class:`~teachbot.types.ActionResult`; and the ground truth a
turn reports in the simulator."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from teachbot.agent.cancel import CANCELLED, Cancelled, active
from teachbot.dialogue.ports import (
    SeenObject,
)
from teachbot.types import ActionResult, BaseMotion


class SimMotion:
    """A :class:`MotionPort` on the simulated robot through the skills of
    :mod:`teachbot.agent.skills`; every action returns an
    :class:`~teachbot.types.ActionResult` with the skill's real cause.

    fetch = "bring" (to the user), grip = "grip", put = carry the held (or the
    given) object to a placement point the simulator knows (table, tray,
    user), point_at and track run the pointing and tracking skills, drive the
    base-motion skill. After each task the robot goes back to its home pose
    (where it started, facing the table; the arm at rest), so the next
    question finds the table in view. ``outcomes`` keeps each skill run's report.
    """

    def __init__(
        self,
        world: Any,
        *,
        places: dict[str, tuple[float, float, float]] | None = None,
        params: Any = None,
        home: tuple[float, float, float] | None = None,
        taught_policy: Callable[[], Any] | None = None,
    ) -> None:
        from teachbot.agent.skills.config import SkillParams
        from teachbot.robot.sim.scenes import PLACES

        self.world = world
        #: Returns the centring Q-table a person taught (seed 000 §2D), kept in
        #: the memory, or None; asked at every track so a new lesson counts.
        self.taught_policy = taught_policy
        self.places = dict(PLACES if places is None else places)
        self.params = params if params is not None else SkillParams()
        self.home = tuple(home) if home is not None else tuple(world.base_pose())
        self.holding: SeenObject | None = None
        self.outcomes: list[dict] = []
        # a stop from another thread ends a running skill at its next control tick (a
        # robot without a clock hook is stopped between the skill's phases only)
        listeners = getattr(world, "listeners", None)
        if isinstance(listeners, list):
            listeners.append(_check_active_token)

    def _track_policy(self) -> Any:
        taught = self.taught_policy() if self.taught_policy is not None else None
        return taught if taught is not None else self.params.track_policy()

    def _target(self, verb: str, obj: SeenObject, place: str | None = None):
        """The skill target for a seen object: its colour and, when perception
        told one, its kind (a 2-D outline alone does not constrain the kind)."""
        from teachbot.agent.skills.target import SEEN_TO_KIND, Target

        kind = SEEN_TO_KIND.get(obj.kind or "")
        if obj.colour is None and kind is None:
            return None
        return Target(verb=verb, colour=obj.colour, kind=kind, place=place)

    def _result(self, name: str, outcome: Any, target: str | None) -> ActionResult:
        self.outcomes.append(outcome.to_dict())
        ok = bool(outcome.success)
        return ActionResult(name, ok, None if ok else (outcome.failure_cause or "failed"), target)

    def _go_home(self, *, rest_arm: bool = True) -> None:
        """Back to the home pose; a failed drive home is recorded, not raised.
        After a stop the robot stays where it stopped."""
        from teachbot.agent.skills.motion import drive_to_pose, go_home
        from teachbot.agent.skills.run import SkillFailure

        token = active()
        if token is not None and token.is_set():
            return
        obstacles = self.outcomes[-1].get("obstacles", []) if self.outcomes else []
        try:
            if rest_arm:
                go_home(self.world, self.home, self.params.grip.base, obstacles=obstacles)
            else:
                drive_to_pose(self.world, self.home, self.params.grip.base, obstacles=obstacles)
        except (SkillFailure, ValueError) as exc:
            self.outcomes.append({"skill": "home", "success": False, "failure_cause": str(exc)})
        except Cancelled:
            self.world.stop()
            self.outcomes.append({"skill": "home", "success": False, "failure_cause": CANCELLED})

    def _grip_skill(self, name: str, verb: str, obj: SeenObject, place: str | None = None
                    ) -> ActionResult:
        from teachbot.agent.skills.grip import find_approach_grip

        target = self._target(verb, obj, place)
        if target is None:
            return ActionResult(name, False, "no_description", obj.id)
        outcome = find_approach_grip(self.world, target, places=self.places,
                                     policy=self.params.grip_policy(), params=self.params.grip)
        result = self._result(name, outcome, obj.id if place is None else place)
        self._go_home(rest_arm=not (verb == "grip" and result.ok))
        return result

    def point_at(self, obj: SeenObject) -> ActionResult:
        """Point the arm at ``obj``, hold it a second, then lower the arm out of
        the head camera's view (a raised arm hides objects the next question
        may be about) and go home."""
        from dataclasses import replace

        from teachbot.agent.skills.point import point_at

        target = self._target("point", obj)
        if target is None:
            return ActionResult("point_at", False, "no_description", obj.id)
        outcome = point_at(self.world, target, params=replace(self.params.point, rest_after=True),
                           grip_params=self.params.grip)
        result = self._result("point_at", outcome, obj.id)
        self._go_home()
        return result

    def track(self, obj: SeenObject) -> ActionResult:
        """Follow ``obj`` with the arm camera for a few seconds, then stow the
        arm and go home."""
        from teachbot.agent.skills.track import track

        target = self._target("track", obj)
        if target is None:
            return ActionResult("track", False, "no_description", obj.id)
        tp = self.params.track
        outcome = track(self.world, target, seconds=tp.seconds, policy=self._track_policy(),
                        params=tp, grip_params=self.params.grip)
        result = self._result("track", outcome, obj.id)
        self._go_home()
        return result

    def fetch(self, obj: SeenObject) -> ActionResult:
        result = self._grip_skill("fetch", "bring", obj, "user")
        self.holding = None
        return result

    def grip(self, obj: SeenObject) -> ActionResult:
        result = self._grip_skill("grip", "grip", obj)
        self.holding = obj if result.ok else None
        return result

    def put(self, place: str, obj: SeenObject | None = None) -> ActionResult:
        """Put ``obj`` (or what the robot holds) on / in ``place``. What it holds
        is carried straight there; another object is found and gripped first."""
        target = obj or self.holding
        if target is None:
            return ActionResult("put", False, "not_holding", place)
        if place not in self.places:
            return ActionResult("put", False, "unknown_place", place)
        if self.holding is not None and (obj is None or obj.id == self.holding.id):
            result = self._put_held(place)
        else:
            result = self._grip_skill("put", "put", target, place)
        self.holding = None
        return result

    def _put_held(self, place: str) -> ActionResult:
        from teachbot.agent.skills.grip import put_held

        grip = next((o for o in reversed(self.outcomes) if o.get("task", "").startswith("grip")),
                    {})
        target = self._target("put", self.holding, place)
        if target is None:
            return ActionResult("put", False, "no_description", place)
        outcome = put_held(self.world, target, height=grip.get("estimated_height") or 0.05,
                           places=self.places, params=self.params.grip,
                           obstacles=grip.get("obstacles", []))
        result = self._result("put", outcome, place)
        self._go_home()
        return result

    def release(self) -> ActionResult:
        if self.holding is None and self.world.gripper_opening() >= \
                self.world.geometry.max_opening - 1e-3:
            return ActionResult("release", False, "not_holding")
        self.world.set_gripper(self.world.geometry.max_opening)
        self.world.wait(0.5)
        self.holding = None
        return ActionResult("release", True)

    def drive(self, motion: BaseMotion) -> ActionResult:
        """Drive the base as asked ("turn left", "move forward 20 cm"); the new
        pose becomes home (the person moved the robot on purpose)."""
        from teachbot.agent.skills.drive import drive

        try:
            outcome = drive(self.world, motion, params=self.params.drive)
        except ValueError:
            return ActionResult("drive", False, "bad_motion", motion.direction)
        result = self._result("drive", outcome, motion.direction)
        self.home = tuple(self.world.base_pose())
        return result

    def stop(self) -> None:
        self.world.stop()


def _check_active_token(_world: Any) -> None:
    """World listener: raise :class:`Cancelled` when the skill running on this
    thread (inside :meth:`Controller.respond`) was asked to stop."""
    token = active()
    if token is not None:
        token.check()


#: The memory's name of the centring Q-table a person teaches (train-tracking, the demo).
TRACKING_POLICY = "tracking"


def stored_policy(store: Any, name: str) -> Any:
    """The Q-learner kept in the memory under ``name``, or None when none (or it is unusable)."""
    from teachbot.control.qlearning import QLearner

    kept = store.load_policy(name) if hasattr(store, "load_policy") else None
    if kept is None:
        return None
    table, meta = kept
    if len(table) != 5 or any(len(row) != 5 for row in table):
        return None  # not the seed's 5 states x 5 actions: keep the default rule
    allowed = ("alpha", "gamma", "selection", "temperature", "epsilon")
    options = {k: v for k, v in (meta or {}).items() if k in allowed}
    try:
        return QLearner.from_table(table, options)
    except ValueError:  # a table of another shape: keep the default rule
        return None


def sim_truth(world: Any, since: dict[str, Any] | None = None, *, moved_above: float = 0.02
              ) -> dict:
    """Ground truth of a simulated world now: each object's position, which is
    held (in the gripper, lifted), and which moved more than ``moved_above``
    metres since the positions ``since`` (name -> xyz), and whether the robot's
    lamp is on."""
    truth = world.truth
    positions = truth.object_positions()
    grasp = world.grasp_site_position()
    held = [name for name, p in positions.items()
            if p[2] > world.scene.get(name).height / 2 + 0.02
            and float(np.linalg.norm(p - grasp)) < 0.06]
    moved = {}
    for name, p in positions.items():
        before = None if since is None else since.get(name)
        if before is not None:
            d = float(np.linalg.norm(np.asarray(p)[:2] - np.asarray(before)[:2]))
            if d > moved_above:
                moved[name] = round(d, 4)
    return {"held": held[0] if held else None, "moved": moved,
            "objects": {n: [round(float(v), 4) for v in p] for n, p in positions.items()},
            "base_pose": [round(float(v), 4) for v in world.base_pose()],
            "lamp": bool(getattr(world, "lamp_on", False))}
