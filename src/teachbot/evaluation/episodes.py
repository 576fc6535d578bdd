"""Simulated episodes judged by ground truth: the runners behind ``teachbot sim``,
``evaluate grasp`` and ``evaluate skills``.

A task is a :class:`~teachbot.agent.skills.target.Target` (or text parsed by
the language layer); the verdict checks the object's colour, kind and final
place in the simulator's own state, never the robot's belief.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from teachbot.config import Settings

#: Verbs and places a random task is drawn from (grip, put on table / in tray, bring).
_TASK_FORMS = (("grip", None), ("put", "table"), ("put", "tray"), ("bring", "user"))



@dataclass
class Episode:
    """One simulated task: the skill's outcome plus the ground-truth verdict."""

    outcome: dict
    truth_success: bool
    truth_cause: str | None
    object_name: str | None
    true_final_position: list[float] | None
    displaced: dict[str, float] = field(default_factory=dict)


def task_for_scene(scene, seed: int):
    """A task (:class:`~teachbot.agent.skills.target.Target`) on a random
    object of ``scene``, reproducible by seed."""
    from teachbot.agent.skills.target import Target

    rng = np.random.default_rng(seed + 7919)
    obj = scene.objects[int(rng.integers(len(scene.objects)))]
    verb, place = _TASK_FORMS[seed % len(_TASK_FORMS)]
    return Target(verb=verb, colour=obj.colour, kind=obj.kind, place=place)


def parse_task(text: str):
    """The task of a sentence, through the language layer (English or Arabic).

    Raises ValueError saying what was missing and what is accepted.
    """
    from teachbot.agent.skills.target import Target
    from teachbot.robot.sim.scenes import PLACES

    return Target.parse(text, places=tuple(PLACES))


def matching_objects(scene, target) -> list:
    """Scene objects (ground truth) the target names: its colour, if said,
    and a kind it accepts."""
    return [o for o in scene.objects if (target.colour is None or o.colour == target.colour)
            and o.kind in target.kinds]


def displaced_objects(before: dict, after: dict, *, but: str | None = None,
                      above: float = 0.02) -> dict[str, float]:
    """Objects (other than ``but``) whose floor position moved more than ``above`` metres."""
    out = {}
    for name, p in after.items():
        if name == but or name not in before:
            continue
        d = float(np.linalg.norm(np.asarray(p)[:2] - np.asarray(before[name])[:2]))
        if d > above:
            out[name] = round(d, 4)
    return out


def run_episode(
    seed: int,
    task_text=None,
    *,
    settings: Settings | None = None,
    layout: str = "front",
    mono: bool = False,
    n_objects: int | None = None,
    spacing: float = 0.13,
    policy=None,
    recorder=None,
    on_phase=None,
    scene=None,
) -> Episode:
    """Build scene ``seed`` (or use ``scene``), run the grip skill on the task
    (text, a Target, or None for a random one), judge it by ground truth:
    the object must be one the task names (colour and kind).

    Raises ValueError for a task that cannot be parsed.
    """
    from dataclasses import replace

    from teachbot.agent.skills.config import SkillParams
    from teachbot.agent.skills.grip import find_approach_grip
    from teachbot.agent.skills.target import Target
    from teachbot.robot.sim.scenes import PLACES, random_scene
    from teachbot.robot.sim.world import SimWorld

    settings = settings or Settings()
    params = SkillParams.from_settings(settings)
    if scene is None:
        scene = random_scene(seed, layout=layout, n_objects=n_objects, min_spacing=spacing)
    if task_text is None:
        task = task_for_scene(scene, seed)
    elif isinstance(task_text, Target):
        task = task_text
    else:
        task = parse_task(task_text)
    if task.verb not in ("grip", "bring", "put"):
        task = task.but(verb="grip", place=None)
    matches = matching_objects(scene, task)
    backend = settings.sim.gl_backend or None
    with SimWorld(scene, scene_size=(settings.sim.width, settings.sim.height),
                  gl_backend=backend) as world:
        if recorder is not None:
            world.listeners.append(recorder)
        before = world.truth.object_positions()
        outcome = find_approach_grip(world, task, places=PLACES, on_phase=on_phase,
                                     policy=policy or params.grip_policy(),
                                     params=replace(params.grip, head_depth=not mono))
        world.wait(0.5)  # let a released object settle before judging
        after = world.truth.object_positions()
        name = matches[0].name if matches else None
        displaced = displaced_objects(before, after, but=name)
        if not matches:  # the robot searched for something the scene lacks
            return Episode(outcome.to_dict(), False, outcome.failure_cause or "no_such_object",
                           None, None, displaced)
        ok, cause = world.truth.judge(name, place=task.place)
        final = world.truth.object_position(name).round(4).tolist()
    if not ok and outcome.failure_cause:
        cause = outcome.failure_cause
    return Episode(outcome.to_dict(), ok, cause, name, final, displaced)


class VideoRecorder:
    """Renders the overview and head cameras every ``1/fps`` simulated seconds."""

    def __init__(self, fps: float) -> None:
        self.period = 1.0 / fps
        self.next = 0.0
        self.frames: list[np.ndarray] = []

    def compose(self, world) -> np.ndarray:
        over = world.frame("overview", depth=False).rgb
        head = world.frame("scene", depth=False).rgb
        arm = world.frame("arm", depth=False).rgb
        h, w = arm.shape[:2]
        head = head.copy()
        head[-h:, -w:] = arm  # arm camera inset, bottom right
        return np.hstack([over, head])

    def __call__(self, world) -> None:
        if world.time + 1e-9 >= self.next:
            self.next += self.period
            self.frames.append(self.compose(world))


def skill_of(text: str) -> str | None:
    """``"point"`` or ``"track"`` if the task (through the language layer) asks
    for that skill, else None (also for text that does not parse)."""
    try:
        verb = parse_task(text).verb
    except ValueError:
        return None
    return verb if verb in ("point", "track") else None


def run_skill_episode(
    seed: int,
    task_text,
    *,
    settings: Settings | None = None,
    layout: str = "front",
    mono: bool = False,
    n_objects: int | None = None,
    spacing: float = 0.13,
    seconds: float = 3.0,
    push: float = 0.02,
    policy=None,
    recorder=None,
    on_phase=None,
    scene=None,
) -> dict:
    """Point at or track the object the task names in scene ``seed``; judge by ground truth.

    Pointing succeeds when the scene has an object the task names (colour and
    kind) and the real gripper axis is within 10 degrees of its true centre;
    tracking when the robot kept such an object and it is in the arm camera's
    view at the end. Raises ValueError for an unreadable task.
    """
    from dataclasses import replace

    from teachbot.agent.skills.config import SkillParams
    from teachbot.agent.skills.point import point_at
    from teachbot.agent.skills.target import Target
    from teachbot.agent.skills.track import track
    from teachbot.evaluation.judges import GOAL_POINT_DEG, Pusher, true_pointing_errors
    from teachbot.robot.sim.scenes import random_scene
    from teachbot.robot.sim.world import SimWorld

    settings = settings or Settings()
    params = SkillParams.from_settings(settings)
    task = task_text if isinstance(task_text, Target) else parse_task(task_text)
    skill = task.verb
    if skill not in ("point", "track"):
        raise ValueError(f"task {task.text!r} is not a point or track task")
    if scene is None:
        scene = random_scene(seed, layout=layout, n_objects=n_objects, min_spacing=spacing)
    matches = matching_objects(scene, task)
    name = matches[0].name if matches else None
    # the object pushed while tracking: the one the task names, else the one of its colour
    pushed = name or next((o.name for o in scene.objects if o.colour == task.colour), None)
    grip_params = replace(params.grip, head_depth=not mono)
    ok = False
    with SimWorld(scene, scene_size=(settings.sim.width, settings.sim.height),
                  gl_backend=settings.sim.gl_backend or None) as world:
        if recorder is not None:
            world.listeners.append(recorder)
        before = world.truth.object_positions()
        truth: dict = {}
        if skill == "point":
            outcome = point_at(world, task, params=params.point, grip_params=grip_params,
                               on_phase=on_phase)
            if name is not None:
                error, bearing = true_pointing_errors(world, name)
                truth = {"true_error_deg": round(error, 3), "true_bearing_error_deg":
                         round(bearing, 3)}
                ok = outcome.success and error <= GOAL_POINT_DEG
        else:
            pusher = None
            if pushed is not None and push > 0:
                pusher = Pusher(world, pushed, (0.0, push))
                world.listeners.append(pusher)

            def phases(phase: str, robot) -> None:
                if pusher is not None:
                    pusher.on = phase == "track"
                if on_phase is not None:
                    on_phase(phase, robot)

            outcome = track(world, task, seconds=seconds,
                            policy=policy or params.track_policy(), grip_params=grip_params,
                            params=replace(params.track, rest_after=False), on_phase=phases)
            if pusher is not None:
                pusher.on = False
            if name is not None:
                in_view = bool(world.truth.segmentation("arm")[name].any())
                truth = {"true_in_arm_view_at_end": in_view}
                ok = outcome.success and in_view
        after = world.truth.object_positions()
        final = None if name is None else world.truth.object_position(name).round(4).tolist()
    moved_but = name if skill == "point" else pushed
    o = outcome.to_dict()
    o.pop("offsets_px", None)
    cause = None if ok else (outcome.failure_cause or ("no_such_object" if name is None
                                                       else "off_target"))
    return {"task": task.text, "skill": skill, "seed": seed, "layout": layout, "mono": mono,
            "success": ok, "target": task.target, "final_object_position": final,
            "sim_seconds": outcome.sim_seconds, "wall_seconds": outcome.wall_seconds,
            "failure_cause": cause, "robot_believed_success": outcome.success,
            "alternatives": outcome.alternatives, "candidates": outcome.candidates,
            "seen_kind": outcome.seen_kind,
            "displaced": displaced_objects(before, after, but=moved_but), **truth,
            "outcome": o, "phases": outcome.phases}
