"""What the web server does to a robot of nodes (``teachbot serve --nodes``).

The same methods as :class:`~teachbot.interfaces.web.robot_access.RobotAccess`,
answered over the nodes' client API (:class:`teachbot.nodes.client.RemoteController`
and its bus): a turn is the dialogue node's, the head view is the dialogue
node's ``Controller.view`` over the camera and perception nodes, the arm view
and direct motion go to the motion node (which owns the simulator), and memory
edits go through the dialogue node's Controller (so its words reload at once).

In the imagined scene (``--scene demo``) the base and arm move an
:class:`~teachbot.agent.views.ImaginedBody` kept here, from which the view is
drawn, as in one process.

A stop while a skill runs goes to the dialogue node's urgent channel
(``dialogue/urgent/cancel``, answered beside the running turn), which names the
turn to the motion node's (``motion/urgent/cancel``). Not over
nodes: the teacher's panel (its Q-learning session runs on the robot in one
process).
"""

from __future__ import annotations

import math
import time
from typing import Any

import numpy as np

from teachbot.agent.views import (
    CameraView,
    ImaginedBody,
    ViewObject,
    check_camera,
    imagined_frame,
    imagined_objects,
    view_objects,
)
from teachbot.interfaces.web.robot_access import MAX_ANGULAR, MAX_LINEAR, Motion
from teachbot.types import ActionResult

__all__ = ["NodeAccess"]


def _png_rgb(data: bytes) -> np.ndarray:
    import cv2

    image = cv2.imdecode(np.frombuffer(data, np.uint8), cv2.IMREAD_COLOR)
    if image is None:
        raise ValueError("the robot sent a frame that is not a readable PNG")
    return np.ascontiguousarray(image[:, :, ::-1])


class _Lexicon:
    def __init__(self, bus: Any) -> None:
        self.bus = bus

    def forms(self, language: str) -> list:
        return list(self.bus.call("dialogue", "lexicon_forms", language))


class _Dialogue:
    """``controller.dialogue`` as the voice channel reads it (lexicon and state)."""

    def __init__(self, remote: Any) -> None:
        self.remote = remote
        self.lexicon = _Lexicon(remote.bus)

    def tick(self) -> str | None:
        return self.remote.tick()


class NodeController:
    """The :class:`RemoteController` with the little more the web server reads of a
    Controller (``dialogue.lexicon``, ``state``, ``close``)."""

    def __init__(self, remote: Any) -> None:
        self.remote = remote
        self.bus = remote.bus
        self.dialogue = _Dialogue(remote)

    @property
    def state(self) -> str:
        return self.remote.state

    def respond(self, text: str) -> Any:
        return self.remote.respond(text)

    def close(self) -> None:
        self.remote.close()


class NodeAccess:
    """The robot of nodes as the server sees it.

    Parameters
    ----------
    remote : RemoteController
        A client of the running robot (:func:`teachbot.nodes.client.open_remote`).
    """

    def __init__(self, remote: Any, *, teacher_seed: int = 0) -> None:
        from teachbot.nodes.messages import Frame

        self.remote = remote
        self.bus = remote.bus
        self.controller = NodeController(remote)
        grabbed = self.bus.call("camera", "grab")
        self.simulated = isinstance(grabbed, Frame)
        self.world = None  # the simulator is the motion node's
        self.body = ImaginedBody()
        self.motion: Motion | None = None
        self.last_action: dict[str, Any] | None = None
        self.last_turn: dict[str, Any] | None = None
        self.views = 0
        status = self.bus.call("motion", "status")
        self.imagined = bool(status.get("imagined", True))

    def cancel(self) -> None:
        """From any thread: no further tick moves the base, and a skill running on the
        motion node stops at its next control tick (the urgent channels)."""
        self.motion = None
        self.remote.cancel("stop")

    # ------------------------------------------------------------------ conversation

    def say(self, text: str, asked_at: float | None = None) -> dict[str, Any]:
        """One dialogue turn through the dialogue node; the turn as JSON data.

        ``asked_at`` is accepted for the same call as :class:`RobotAccess`; the
        nodes' stop channel already reaches a turn that has not started."""
        turn = self.remote.respond(text).to_dict()
        if (turn.get("action") or {}).get("cause") == "cancelled":
            turn["stopped"] = True
        self.last_turn = turn
        if turn.get("action"):
            self.last_action = dict(turn["action"])
        return turn

    def state(self) -> dict[str, Any]:
        """Phase, held object, last action and its cause, motion, pose, joints."""
        status = self.bus.call("motion", "status")
        if self.simulated:
            pose, joints = status["base_pose"], status["joints"]
            gripper, sim_time = status["gripper_opening"], status["sim_time"]
        else:
            pose = [self.body.x, self.body.y, self.body.yaw]
            joints = dict(self.body.joints)
            gripper, sim_time = (0.0 if self.body.gripper_closed else 1.0), None
        return {
            "phase": self.remote.state,
            "held": status.get("held"),
            "last_action": self.last_action,
            "referent": (self.last_turn or {}).get("referent"),
            "moving": self.motion is not None,
            "motion": None if self.motion is None else
            {"linear": self.motion.linear, "angular": self.motion.angular},
            "base_pose": [round(float(v), 4) for v in pose],
            "joints": {k: round(float(v), 4) for k, v in joints.items()},
            "gripper_opening": gripper,
            "imagined": self.imagined,
            "sim_time": sim_time,
        }

    # ------------------------------------------------------------------ cameras

    def _view(self, camera: str, *, perceive: bool = True) -> CameraView:
        check_camera(camera)
        if camera == "arm":
            if not self.simulated:
                if self.imagined:
                    return self._imagined("arm", perceive)
                raise ValueError("this scene (a camera or an image) has no arm camera; "
                                 "ask for the 'head' camera")
            from teachbot.agent.controller import RegionPerception
            from teachbot.nodes.sim import robot_frame

            frame = np.ascontiguousarray(robot_frame(self.bus.call("motion", "frame", "arm")).rgb)
            if not perceive:
                return CameraView("arm", frame, (), imagined=False)
            arm = RegionPerception(lambda: frame, static=True)
            return CameraView("arm", frame,
                              view_objects(arm.visible_objects(), arm.regions, frame.shape),
                              imagined=False)
        answer = self.bus.call("dialogue", "view", timeout=self.bus.settings.motion_timeout_s)
        if answer["png"] is None:
            return self._imagined("head", perceive)
        image = _png_rgb(answer["png"])
        objects = tuple(ViewObject(o["id"], o.get("colour"), o.get("shape"), o.get("kind"),
                                   o.get("label"), tuple(o["box"]),
                                   referent=bool(o.get("referent")))
                        for o in (answer["view"] or {}).get("objects", ())) if perceive else ()
        return CameraView("head", image, objects, imagined=False)

    def _imagined(self, camera: str, perceive: bool) -> CameraView:
        seen = imagined_objects(self.bus.call("perception", "visible_objects"), self.body)
        frame = imagined_frame(seen, self.body, camera)
        objects = ()
        if camera == "head" and perceive:
            referent = self.bus.call("dialogue", "referent")

            def recognise(obj: Any) -> Any:
                return self.bus.call("learning", "recognise", obj)

            objects = view_objects(seen, None, frame.shape, recognise=recognise,
                                   referent=referent)
        return CameraView(camera, frame, objects, imagined=True)

    def frame(self, camera: str, *, overlay: bool = False) -> np.ndarray:
        """The current RGB frame of ``camera`` ("head" or "arm"), with what
        perception found drawn over it when ``overlay``."""
        self.views += 1
        view = self._view(camera, perceive=overlay)
        return view.drawn() if overlay else view.image

    def view(self, camera: str) -> dict[str, Any]:
        """What the camera shows and what perception found in it (as RobotAccess.view)."""
        self.views += 1
        data = self._view(camera).to_dict()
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
        if self.simulated:
            self.bus.call("motion", "wheels", float(linear), float(angular))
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
        if self.simulated:
            self.bus.call("motion", "advance", float(dt))
        else:
            self.body.advance(motion.linear, motion.angular, dt)
        return True

    def stop(self, cause: str = "stop") -> dict[str, Any]:
        """Stop the base and hold the arm where it is."""
        self.motion = None
        self.bus.call("motion", "stop")
        self._record(ActionResult("stop", True, cause, None, imagined=self.imagined))
        return self.state()

    def set_arm(self, joints: dict[str, float]) -> dict[str, Any]:
        """Arm joint targets in radians (clamped to the joint limits in the simulator)."""
        known = tuple(self.state()["joints"])
        bad = sorted(set(joints) - set(known))
        if bad or not joints:
            raise ValueError(f"unknown arm joint(s) {bad}; known: {', '.join(known)}")
        for name, value in joints.items():
            if not math.isfinite(value) or abs(value) > 2 * math.pi:
                raise ValueError(f"joint {name} must be finite radians within ±2π, got {value!r}")
        if self.simulated:
            self.bus.call("motion", "arm", {k: float(v) for k, v in joints.items()})
        else:
            self.body.joints.update({k: float(v) for k, v in joints.items()})
        self._record(ActionResult("arm", True, None, ",".join(sorted(joints)),
                                  imagined=self.imagined))
        return self.state()

    def grip(self) -> dict[str, Any]:
        """Close the gripper on whatever is between the fingers."""
        if self.simulated:
            self.bus.call("motion", "gripper", 0.0)
        else:
            self.body.gripper_closed = True
        self._record(ActionResult("grip", True, None, None, imagined=self.imagined))
        return self.state()

    def release(self) -> dict[str, Any]:
        """Open the gripper (the motion node's own release)."""
        self.body.gripper_closed = False
        result = self.bus.call("motion", "release", timeout=self.bus.settings.motion_timeout_s)
        if result.name == "release" and not result.ok and not self.simulated:
            result = ActionResult("release", True, None, None, imagined=True)
        self._record(result)
        return self.state()

    def _record(self, result: ActionResult) -> None:
        self.last_action = result.to_dict()

    # ------------------------------------------------------------------ memory

    def memory(self) -> dict[str, Any]:
        """Remembered objects, learned words and places (the knowledge node's)."""
        return dict(self.bus.call("dialogue", "memory"))

    def _known_object(self, object_id: int) -> None:
        ids = {o["id"] for o in self.memory()["objects"]}
        if object_id not in ids:
            raise LookupError(f"no remembered object with id {object_id}; known ids: {sorted(ids)}")

    def forget_object(self, object_id: int) -> dict[str, Any]:
        self._known_object(object_id)
        self.bus.call("dialogue", "forget_object", object_id)
        return self.memory()

    def rename_object(self, object_id: int, name: str) -> dict[str, Any]:
        self._known_object(object_id)
        self.bus.call("dialogue", "rename_object", object_id, name)
        return self.memory()

    def _known_word(self, word: str, language: str) -> None:
        words = self.memory()["words"]
        if not any(w["word"] == word and w["language"] == language for w in words):
            known = ", ".join(f"{w['word']} ({w['language']})" for w in words) or "none"
            raise LookupError(f"no learned word {word!r} ({language}); learned: {known}")

    def forget_word(self, word: str, language: str) -> dict[str, Any]:
        self._known_word(word, language)
        self.bus.call("dialogue", "forget_word", word, language)
        return self.memory()

    def rename_word(self, word: str, language: str, new: str) -> dict[str, Any]:
        self._known_word(word, language)
        self.bus.call("dialogue", "rename_word", word, language, new)
        return self.memory()

    @property
    def teacher(self) -> Any:
        raise ValueError("the teacher's panel needs the robot in this process; it is not "
                         "available with 'serve --nodes' (use 'teachbot serve --scene sim')")

    def snapshot_teacher(self) -> dict[str, Any]:
        return self.teacher

    def close(self) -> None:
        self.remote.close()
