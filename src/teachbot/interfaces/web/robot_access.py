"""What the web server does to the robot, through the Controller.

Every method here runs on the server's one worker thread (the Controller and
the simulator are not thread-safe; MuJoCo's OpenGL context belongs to the
thread that made it), except :meth:`RobotAccess.cancel`, which any thread may
call. Camera snapshots come from :meth:`Controller.view`, stopping a running
skill from :meth:`Controller.cancel`, memory edits from the Controller's
forget / rename, the teacher's panel from :func:`teachbot.agent.teacher.open_teacher`.
Direct base and arm motion goes through ``Controller.body``
(:class:`teachbot.agent.body.Body`).

In the imagined scene (``--scene demo``) nothing physical exists: the body
moves the Controller's ``imagined_body``, from which its view is drawn, so
every motion the page shows is marked ``imagined``.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from teachbot.agent.body import BodyLimits
from teachbot.agent.controller import Controller
from teachbot.agent.teacher import TeacherSession, open_teacher
from teachbot.agent.views import CAMERAS, check_camera
from teachbot.types import ActionResult

__all__ = ["CAMERAS", "MAX_ANGULAR", "MAX_LINEAR", "Motion", "RobotAccess"]

#: The base speeds a remote control may ask (``teachbot.agent.body.BodyLimits``).
MAX_LINEAR = BodyLimits().max_linear  # m/s
MAX_ANGULAR = BodyLimits().max_angular  # rad/s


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

    def say(self, text: str, asked_at: float | None = None) -> dict[str, Any]:
        """One dialogue turn; the turn as JSON data (``Turn.to_dict()``).

        A stop pressed while the turn's skill runs (or since ``asked_at``, while
        the turn waited for the robot) ends the skill at its next control tick;
        the action's cause is then "cancelled" and the turn says ``stopped: true``."""
        turn = self.controller.respond(text, asked_at=asked_at).to_dict()
        if (turn.get("action") or {}).get("cause") == "cancelled":
            turn["stopped"] = True
        self.last_turn = turn
        if turn.get("action"):
            self.last_action = dict(turn["action"])
        return turn

    @property
    def imagined(self) -> bool:
        return self.controller.world is None

    def state(self) -> dict[str, Any]:
        """Phase, held object, last action and its cause, motion, pose, joints."""
        held = getattr(self.controller.motion, "holding", None)
        held = getattr(held, "id", held)
        return {
            "phase": self.controller.state,
            "held": held,
            "last_action": self.last_action,
            "referent": (self.last_turn or {}).get("referent"),
            "moving": self.motion is not None,
            "motion": None if self.motion is None else
            {"linear": self.motion.linear, "angular": self.motion.angular},
            **self.controller.body.pose(),
            "imagined": self.imagined,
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
        if not (math.isfinite(seconds) and 0 < seconds <= 30):
            raise ValueError(f"seconds must be in (0, 30], got {seconds!r}")
        result = self.controller.body.set_velocity(linear, angular)
        if result.name == "drive":
            self.motion = Motion(float(linear), float(angular), time.monotonic() + seconds,
                                 client)
        else:  # a zero velocity halts
            self.motion = None
        self._record(result)
        return self.state()

    def tick(self, dt: float) -> bool:
        """Advance the motion in progress by ``dt`` seconds; False once it has ended."""
        motion = self.motion
        if motion is None:
            return False
        if time.monotonic() >= motion.until:
            self.stop("time up")
            return False
        self.controller.body.advance(dt)
        return True

    def stop(self, cause: str = "stop") -> dict[str, Any]:
        """Stop the base and hold the arm where it is."""
        self.motion = None
        self._record(self.controller.body.halt(cause))
        return self.state()

    def set_arm(self, joints: dict[str, float]) -> dict[str, Any]:
        """Arm joint targets in radians (clamped to the joint limits in the simulator)."""
        self._record(self.controller.body.set_arm(joints))
        return self.state()

    def grip(self) -> dict[str, Any]:
        """Close the gripper on whatever is between the fingers."""
        self._record(self.controller.body.grip())
        return self.state()

    def release(self) -> dict[str, Any]:
        """Open the gripper (the Controller's own release)."""
        self._record(self.controller.body.release())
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
