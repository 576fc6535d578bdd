"""What the web server does to the robot, through the Controller's public parts.

Every method here runs on the server's one worker thread (the Controller and
the simulator are not thread-safe; MuJoCo's OpenGL context belongs to the
thread that made it). Things the agent layer does not offer yet live here as
small adapters over public methods (see the H9 report for what the agent
should offer instead): camera frames of both cameras with what perception
found, direct base and arm motion with a stop, the gripper, and forgetting or
renaming a remembered object.

In the imagined scene (``--scene demo``) nothing physical exists: the base and
arm are integrated here and the camera view is drawn from the scripted
objects, shifted as the imagined base turns and drives, so every motion the
page shows is marked ``imagined``.
"""

from __future__ import annotations

import math
import threading
import time
from dataclasses import dataclass, field
from typing import Any

import cv2
import numpy as np

from teachbot.agent.controller import Controller, RegionPerception
from teachbot.interfaces.web.teacher import TeacherSession
from teachbot.types import ActionResult

CAMERAS = ("head", "arm")
#: Imagined arm joints of the demo scene (names as the simulator's arm).
DEMO_JOINTS = ("yaw", "shoulder", "elbow", "wrist", "roll")
_DEMO_SIZE = (320, 240)
_RGB = {"red": (220, 40, 40), "green": (40, 170, 60), "blue": (40, 70, 220),
        "yellow": (235, 210, 40), "orange": (240, 140, 30), "magenta": (200, 50, 200),
        "white": (245, 245, 245), "black": (20, 20, 20), "grey": (128, 128, 128),
        "cyan": (40, 200, 210), "brown": (120, 70, 30)}
_STOPPED = {"en": "I stopped, as you asked.", "ar": "توقفت كما طلبت."}
MAX_LINEAR = 0.5  # m/s
MAX_ANGULAR = 1.5  # rad/s


class StopRequested(Exception):
    """Raised inside the simulator's clock when the person pressed stop during a skill."""


@dataclass
class Motion:
    """The base motion in progress: velocities, when it ends, who asked."""

    linear: float
    angular: float
    until: float
    client: str


@dataclass
class ImaginedBody:
    """The demo scene's base pose and arm (nothing moves for real)."""

    x: float = 0.0
    y: float = 0.0
    yaw: float = 0.0
    joints: dict[str, float] = field(default_factory=lambda: dict.fromkeys(DEMO_JOINTS, 0.0))
    gripper_closed: bool = False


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
        self.world = getattr(controller.motion, "world", None)
        self.body = ImaginedBody()
        self.motion: Motion | None = None
        self.last_action: dict[str, Any] | None = None
        self.last_turn: dict[str, Any] | None = None
        self.teacher_seed = teacher_seed
        self._teacher: TeacherSession | None = None
        self.views = 0
        # stop from any thread: the next simulated tick of a running dialogue skill raises
        self.halt = threading.Event()
        self._in_turn = False
        if self.world is not None:
            self.world.listeners.append(self._check_halt)

    def _check_halt(self, _world: Any) -> None:
        if self._in_turn and self.halt.is_set():
            raise StopRequested("stopped by the person")

    # ------------------------------------------------------------------ conversation

    def say(self, text: str) -> dict[str, Any]:
        """One dialogue turn; the turn as JSON data (``Turn.to_dict()``).

        A stop pressed while the turn's skill runs ends the skill at its next
        simulated tick (the dialogue replies that something went wrong and
        the turn's ``error`` says it was stopped)."""
        self.halt.clear()
        self._in_turn = True
        try:
            turn = self.controller.respond(text).to_dict()
        finally:
            self._in_turn = False
        if StopRequested.__name__ in (turn.get("error") or ""):
            # the dialogue's own words ("nothing was changed") would not be true: the
            # robot moved until the stop
            turn["reply"] = _STOPPED.get(turn.get("language") or "en", _STOPPED["en"])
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

    def frame(self, camera: str) -> np.ndarray:
        """The current RGB frame of ``camera`` ("head" or "arm")."""
        if camera not in CAMERAS:
            raise ValueError(f"camera must be one of {CAMERAS}, got {camera!r}")
        self.views += 1
        if self.world is not None:
            name = "scene" if camera == "head" else "arm"
            return np.ascontiguousarray(self.world.frame(name, depth=False).rgb)
        return self._demo_frame(camera)

    def _demo_objects(self) -> list[Any]:
        """The scripted objects where the imagined camera sees them now."""
        from dataclasses import replace

        shift = -self.body.yaw * 0.4 - self.body.y * 0.5
        scale = 1.0 / max(0.4, 1.0 - self.body.x)
        out = []
        for obj in self.controller.perception.visible_objects():
            px, py = obj.position
            nx = 0.5 + (px - 0.5) * scale + shift
            if 0.0 <= nx <= 1.0:
                out.append(replace(obj, position=(nx, py), area=obj.area * scale * scale))
        return out

    def _demo_frame(self, camera: str) -> np.ndarray:
        w, h = _DEMO_SIZE
        img = np.zeros((h, w, 3), np.uint8)
        img[: h // 3] = (200, 215, 230)  # wall
        img[h // 3:] = (150, 120, 90)  # table
        horizon = int(h // 3 + (self.body.joints["shoulder"] * 30 if camera == "arm" else 0))
        cv2.line(img, (0, horizon), (w, horizon), (90, 70, 50), 2)
        for obj in self._demo_objects() if camera == "head" else self._demo_objects()[:1]:
            colour = _RGB.get(obj.colour or "", (128, 128, 128))
            cx, cy = int(obj.position[0] * w), int(obj.position[1] * h)
            r = max(4, int(math.sqrt(obj.area * w * h) / 2))
            if obj.shape == "square" or obj.shape == "rectangle":
                cv2.rectangle(img, (cx - r, cy - r), (cx + r, cy + r), colour, -1)
            elif obj.shape == "triangle":
                pts = np.array([[cx, cy - r], [cx - r, cy + r], [cx + r, cy + r]], np.int32)
                cv2.fillPoly(img, [pts], colour)
            else:
                cv2.circle(img, (cx, cy), r, colour, -1)
        return img

    def view(self, camera: str) -> dict[str, Any]:
        """What the camera shows and what perception found in it, for drawing over it.

        Objects: ``id``, ``colour``, ``shape``, ``label`` (the learned name, if
        recognised), ``box`` ``[x, y, w, h]`` in normalised view coordinates,
        ``referent`` (the object under discussion).
        """
        frame = self.frame(camera)
        h, w = frame.shape[:2]
        referent = ((self.last_turn or {}).get("referent") or {}).get("id")
        objects: list[dict[str, Any]] = []
        if camera == "head" and self.world is None:
            seen, boxes = self._demo_objects(), None
        elif camera == "head":
            perception = self.controller.perception
            seen = perception.visible_objects()
            boxes = [r.bbox for r in getattr(perception, "regions", [])]
        else:
            arm = RegionPerception(lambda: frame, static=True)
            seen = arm.visible_objects()
            boxes = [r.bbox for r in arm.regions]
        for obj in seen:
            index = obj.features[0] if obj.features else None
            if boxes is not None and isinstance(index, int) and 0 <= index < len(boxes):
                bx, by, bw, bh = boxes[index]
                box = [bx / w, by / h, bw / w, bh / h]
            else:
                side = math.sqrt(max(obj.area, 1e-6))
                box = [obj.position[0] - side / 2, obj.position[1] - side / 2, side, side]
            label = None
            if camera == "head":
                known = self.controller.appearance.recognise(obj)
                label = known[0] if known else None
            objects.append({"id": obj.id, "colour": obj.colour, "shape": obj.shape,
                            "kind": obj.kind, "label": label,
                            "box": [round(float(v), 4) for v in box],
                            "referent": camera == "head" and obj.id == referent})
        return {"camera": camera, "width": w, "height": h, "objects": objects,
                "frame": self.views, "imagined": self.imagined}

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
            b = self.body
            b.yaw += motion.angular * dt
            b.x += motion.linear * math.cos(b.yaw) * dt
            b.y += motion.linear * math.sin(b.yaw) * dt
        return True

    def stop(self, cause: str = "stop") -> dict[str, Any]:
        """Stop the base and hold the arm where it is."""
        self.motion = None
        if self.world is not None:
            self.world.stop()
        else:
            self.controller.motion.stop()
        self.halt.clear()
        self._record(ActionResult("stop", True, cause, None, imagined=self.imagined))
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
        store = self.controller.store
        return {
            "objects": [{"id": o.id, "type": o.type, "colour": o.colour, "shape": o.shape,
                         "size": o.size, "place": o.place} for o in store.objects()],
            "words": [{"word": w, "language": lang, "concept": c}
                      for w, lang, c in store.learned_words()],
            "places": [{"name": n, "level": lv, "parent": p} for n, lv, p in store.places()],
            "counts": store.counts(),
        }

    def _rewrite(self, edit: Any) -> None:
        # The store has no forget / rename: export, edit, restore exactly (one transaction).
        store = self.controller.store
        data = store.export_data()
        edit(data)
        store.import_data(data, replace=True)

    def forget_object(self, object_id: int) -> dict[str, Any]:
        """Forget one remembered object (by its id in :meth:`memory`)."""
        ids = {o.id for o in self.controller.store.objects()}
        if object_id not in ids:
            raise LookupError(f"no remembered object with id {object_id}; known ids: {sorted(ids)}")

        def edit(data: dict[str, Any]) -> None:
            data["objects"] = [o for o in data["objects"] if o["id"] != object_id]

        self._rewrite(edit)
        return self.memory()

    def rename_object(self, object_id: int, name: str) -> dict[str, Any]:
        """Call one remembered object something else (its type, a new concept if unknown)."""
        store = self.controller.store
        ids = {o.id for o in store.objects()}
        if object_id not in ids:
            raise LookupError(f"no remembered object with id {object_id}; known ids: {sorted(ids)}")
        name = name.strip().lower()
        if not name or len(name) > 40 or not all(c.isalpha() or c in " -_" for c in name):
            raise ValueError("name must be 1-40 letters (spaces, '-' and '_' allowed)")
        if not store.has_concept(name):
            store.add_concept(name, words=[(name, "en")], origin="dialogue")

        def edit(data: dict[str, Any]) -> None:
            for o in data["objects"]:
                if o["id"] == object_id:
                    o["type"] = name

        self._rewrite(edit)
        return self.memory()

    @property
    def teacher(self) -> TeacherSession:
        """The teacher's session, made on first use: over the simulator's own
        tracking env (MuJoCo arm camera) when the robot is simulated."""
        if self._teacher is None:
            env, name = None, "kinematic model"
            if self.world is not None:
                from teachbot.robot.sim.guided import GuidedSimConfig, make_env

                env, name = make_env(GuidedSimConfig()), "simulator arm camera"
            self._teacher = TeacherSession(seed=self.teacher_seed, env=env, env_name=name)
        return self._teacher

    def snapshot_teacher(self) -> dict[str, Any]:
        return self.teacher.snapshot()

    def close(self) -> None:
        if self._teacher is not None:
            self._teacher.close()
        self.controller.close()
