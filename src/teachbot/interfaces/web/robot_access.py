"""What the web server does to the robot, through the Controller.

Every method here runs on the server's one worker thread (the Controller and
the simulator are not thread-safe; MuJoCo's OpenGL context belongs to the
thread that made it), except :meth:`RobotAccess.cancel`, which any thread may
call. Camera snapshots come from :meth:`Controller.view`, stopping a running
skill from :meth:`Controller.cancel`, memory edits from the Controller's
forget / rename, the teacher's panel from :func:`teachbot.agent.teacher.open_teacher`.
Direct base and arm motion goes to the Controller's robot (``controller.world``).

In the imagined scene (``--scene demo``) nothing physical exists: the base and
arm move the Controller's ``imagined_body``, from which its view is drawn, so
every motion the page shows is marked ``imagined``.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from teachbot.agent.controller import Controller
from teachbot.agent.teacher import TeacherSession, open_teacher
from teachbot.agent.views import CAMERAS, check_camera
from teachbot.types import ActionResult

__all__ = ["CAMERAS", "MAX_ANGULAR", "MAX_LINEAR", "Motion", "RobotAccess"]

MAX_LINEAR = 0.5  # m/s
MAX_ANGULAR = 1.5  # rad/s


@dataclass
class Motion:
    """The base motion in progress: velocities, when it ends, who asked."""

    linear: float
    angular: float
    until: float
    client: str


class RobotAccess:
    """The robot as the server sees it: one Controller and what it is doing.

    Parameters
    ----------
    controller : Controller
        Opened on the worker thread that will call every method here.
    teacher_seed : int
        Seed of the teacher panel's Q-learning session.
    """

    def __init__(self, controller: Controller, *, teacher_seed: int = 0) -> None:
        self.controller = controller
        self.world = controller.world
        self.body = controller.imagined_body
        self.motion: Motion | None = None
        self.last_action: dict[str, Any] | None = None
        self.last_turn: dict[str, Any] | None = None
        self.teacher_seed = teacher_seed
        self._teacher: TeacherSession | None = None
        self.views = 0

    def cancel(self) -> None:
        """From any thread: no further tick moves the base, and a skill running now
        stops at its next control tick."""
        self.motion = None
        self.controller.cancel("stop")

    # ------------------------------------------------------------------ conversation

    def say(self, text: str) -> dict[str, Any]:
        """One dialogue turn; the turn as JSON data (``Turn.to_dict()``).

        A stop pressed while the turn's skill runs ends the skill at its next
        control tick; the action's cause is then "cancelled" and the turn says
        ``stopped: true``."""
        turn = self.controller.respond(text).to_dict()
        if (turn.get("action") or {}).get("cause") == "cancelled":
            turn["stopped"] = True
        self.last_turn = turn
        if turn.get("action"):
            self.last_action = dict(turn["action"])
        return turn

    @property
    def imagined(self) -> bool:
        return self.world is None

    def state(self) -> dict[str, Any]:
        """Phase, held object, last action and its cause, motion, pose, joints."""
        motion = self.controller.motion
        held = getattr(motion, "holding", None)
        held = getattr(held, "id", held)
        if self.world is not None:
            x, y, yaw = self.world.base_pose()
            positions = self.world.joint_states().positions
            joints = {k: round(v, 4) for k, v in positions.items() if not k.startswith("finger")}
            gripper = round(float(self.world.gripper_opening()), 4)
            sim_time = round(float(self.world.time), 3)
        else:
            x, y, yaw = self.body.x, self.body.y, self.body.yaw
            joints = {k: round(v, 4) for k, v in self.body.joints.items()}
            gripper = 0.0 if self.body.gripper_closed else 1.0
            sim_time = None
        referent = (self.last_turn or {}).get("referent")
        return {
            "phase": self.controller.state,
            "held": held,
            "last_action": self.last_action,
            "referent": referent,
            "moving": self.motion is not None,
            "motion": None if self.motion is None else
            {"linear": self.motion.linear, "angular": self.motion.angular},
            "base_pose": [round(x, 4), round(y, 4), round(yaw, 4)],
            "joints": joints,
            "gripper_opening": gripper,
            "imagined": self.imagined,
            "sim_time": sim_time,
        }

    # ------------------------------------------------------------------ cameras

    def frame(self, camera: str, *, overlay: bool = False) -> np.ndarray:
        """The current RGB frame of ``camera`` ("head" or "arm"), with what
        perception found drawn over it when ``overlay``."""
        check_camera(camera)
        self.views += 1
        view = self.controller.view(camera, perceive=overlay)
        return view.drawn() if overlay else view.image

    def view(self, camera: str) -> dict[str, Any]:
        """What the camera shows and what perception found in it, for drawing over it.

        Objects: ``id``, ``colour``, ``shape``, ``kind``, ``label`` (the learned
        name, if recognised), ``box`` ``[x, y, w, h]`` in normalised view
        coordinates, ``referent`` (the object under discussion).
        """
        check_camera(camera)
        self.views += 1
        data = self.controller.view(camera).to_dict()
        data["frame"] = self.views
        return data

    # ------------------------------------------------------------------ motion

    def drive(self, linear: float, angular: float, seconds: float, client: str) -> dict[str, Any]:
        """Start moving the base (m/s, rad/s) for at most ``seconds``; ticks advance it."""
        for name, value, top in (("linear", linear, MAX_LINEAR), ("angular", angular, MAX_ANGULAR)):
            if not math.isfinite(value) or abs(value) > top:
                raise ValueError(f"{name} must be within ±{top}, got {value!r}")
        if not (math.isfinite(seconds) and 0 < seconds <= 30):
            raise ValueError(f"seconds must be in (0, 30], got {seconds!r}")
        if linear == 0 and angular == 0:
            return self.stop("zero velocity")
        self.motion = Motion(float(linear), float(angular), time.monotonic() + seconds, client)
        if self.world is not None:
            r, track = self.world.wheel_radius, self.world.wheel_track
            self.world.set_wheel_velocities((linear - angular * track / 2) / r,
                                            (linear + angular * track / 2) / r)
        self._record(ActionResult("drive", True, None, f"{linear:+.2f} m/s {angular:+.2f} rad/s",
                                  imagined=self.imagined))
        return self.state()

    def tick(self, dt: float) -> bool:
        """Advance the motion in progress by ``dt`` seconds; False once it has ended."""
        motion = self.motion
        if motion is None:
            return False
        if time.monotonic() >= motion.until:
            self.stop("time up")
            return False
        if self.world is not None:
            self.world.wait(dt)
        else:
            self.body.advance(motion.linear, motion.angular, dt)
        return True

    def stop(self, cause: str = "stop") -> dict[str, Any]:
        """Stop the base and hold the arm where it is."""
        self.motion = None
        self._record(self.controller.stop(cause))
        return self.state()

    def set_arm(self, joints: dict[str, float]) -> dict[str, Any]:
        """Arm joint targets in radians (clamped to the joint limits in the simulator)."""
        known = tuple(self.body.joints) if self.world is None else tuple(
            k for k in self.world.joint_states().positions if not k.startswith("finger"))
        bad = sorted(set(joints) - set(known))
        if bad or not joints:
            raise ValueError(f"unknown arm joint(s) {bad}; known: {', '.join(known)}")
        for name, value in joints.items():
            if not math.isfinite(value) or abs(value) > 2 * math.pi:
                raise ValueError(f"joint {name} must be finite radians within ±2π, got {value!r}")
        if self.world is not None:
            self.world.set_joint_targets(joints)
            self.world.wait(0.5)
        else:
            self.body.joints.update({k: float(v) for k, v in joints.items()})
        self._record(ActionResult("arm", True, None, ",".join(sorted(joints)),
                                  imagined=self.imagined))
        return self.state()

    def grip(self) -> dict[str, Any]:
        """Close the gripper on whatever is between the fingers."""
        if self.world is not None:
            self.world.set_gripper(0.0)
            self.world.wait(0.5)
        else:
            self.body.gripper_closed = True
        self._record(ActionResult("grip", True, None, None, imagined=self.imagined))
        return self.state()

    def release(self) -> dict[str, Any]:
        """Open the gripper (the Controller's own release)."""
        self.body.gripper_closed = False
        result = self.controller.motion.release()
        if result.name == "release" and not result.ok and self.world is None:
            result = ActionResult("release", True, None, None, imagined=True)
        self._record(result)
        return self.state()

    def _record(self, result: ActionResult) -> None:
        self.last_action = result.to_dict()

    # ------------------------------------------------------------------ memory

    def memory(self) -> dict[str, Any]:
        """Remembered objects, learned words and places."""
        return self.controller.memory()

    def _known_object(self, object_id: int) -> None:
        ids = {o["id"] for o in self.controller.memory()["objects"]}
        if object_id not in ids:
            raise LookupError(f"no remembered object with id {object_id}; known ids: {sorted(ids)}")

    def forget_object(self, object_id: int) -> dict[str, Any]:
        """Forget one remembered object (by its id in :meth:`memory`)."""
        self._known_object(object_id)
        self.controller.forget_object(object_id)
        return self.memory()

    def rename_object(self, object_id: int, name: str) -> dict[str, Any]:
        """Call one remembered object something else (its type; a new one if unknown)."""
        self._known_object(object_id)
        self.controller.rename_object(object_id, name)
        return self.memory()

    def _known_word(self, word: str, language: str) -> None:
        words = self.controller.memory()["words"]
        if not any(w["word"] == word and w["language"] == language for w in words):
            known = ", ".join(f"{w['word']} ({w['language']})" for w in words) or "none"
            raise LookupError(f"no learned word {word!r} ({language}); learned: {known}")

    def forget_word(self, word: str, language: str) -> dict[str, Any]:
        """Forget one learned word (as listed in :meth:`memory`)."""
        self._known_word(word, language)
        self.controller.forget_word(word, language)
        return self.memory()

    def rename_word(self, word: str, language: str, new: str) -> dict[str, Any]:
        """Spell one learned word differently."""
        self._known_word(word, language)
        self.controller.rename_word(word, language, new)
        return self.memory()

    @property
    def teacher(self) -> TeacherSession:
        """The teacher's session, made on first use (over the simulator's own
        tracking env when the robot is simulated)."""
        if self._teacher is None:
            self._teacher = open_teacher(self.controller, seed=self.teacher_seed)
        return self._teacher

    def snapshot_teacher(self) -> dict[str, Any]:
        return self.teacher.snapshot()

    def close(self) -> None:
        if self._teacher is not None:
            self._teacher.close()
        self.controller.close()
