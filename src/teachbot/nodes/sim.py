"""``--scene sim`` split into nodes: one simulator, owned by the motion node.

The MuJoCo world is one process's state (physics, renderer, the arm), so it
lives in exactly one node: the **motion** node (:class:`SimBody`). It runs the
skills (:class:`~teachbot.agent.controller.SimMotion`), renders the head and
arm cameras (``frame``), takes the arm camera's views of an object for the
learning node (``views``), and tells the ground truth (``truth``) and the base
pose (``pose``). Rendering never steps the physics, so frames asked between
turns do not change what the skills do.

The **camera** node is fed by the motion node: it asks ``motion/call/frame``
at ``frame_hz`` and publishes each new simulated instant on ``camera/frame``
(head) and ``camera/arm/frame`` (arm), PNG + float32 depth. While a skill runs
the motion node is busy and the stream holds the last frame.

The **perception** node runs the one-process depth perception
(:class:`~teachbot.agent.controller.RgbdPerception`) over :class:`FrameRobot`:
before each answer it asks the camera for a frame newer than the one it holds
(``grab(since=stamp)``), so it never answers from a frame taken before the
last action, and it answers from the stream's frame when that is current.

The **learning** node holds the camera ensemble (seed 002) and its file beside
the database, as in one process; only the views come from the motion node
(:class:`RemoteViewsAppearance`): the arm that takes them is the simulator's.
"""

from __future__ import annotations

import threading
from typing import Any

import numpy as np

from teachbot.nodes.bus import Bus
from teachbot.nodes.messages import Frame


def frame_message(frame: Any, seq: int, source: str = "sim") -> Frame:
    """A :class:`~teachbot.robot.base.Frame` as the bus's PNG frame (depth exact)."""
    import cv2

    ok, buffer = cv2.imencode(".png", np.ascontiguousarray(frame.rgb[:, :, ::-1]))
    if not ok:
        raise ValueError(f"could not encode the {frame.camera} frame as PNG")
    k = frame.intrinsics
    depth = None
    if frame.depth is not None:
        depth = np.ascontiguousarray(frame.depth, dtype="<f4").tobytes()
    return Frame(seq=seq, stamp=float(frame.time), source=source, png=buffer.tobytes(),
                 camera=frame.camera, depth=depth,
                 intrinsics=[float(k.fx), float(k.fy), float(k.cx), float(k.cy),
                             float(k.width), float(k.height)],
                 pose=[float(v) for v in np.asarray(frame.pose, dtype=float).ravel()])


def robot_frame(message: Frame) -> Any:
    """The :class:`~teachbot.robot.base.Frame` a bus frame carries.

    Raises
    ------
    ValueError
        If the frame has no pixels, no camera geometry, or a depth of the wrong size.
    """
    from teachbot.nodes.messages import image_of
    from teachbot.robot.base import CameraIntrinsics
    from teachbot.robot.base import Frame as RobotFrame

    if message.png is None or message.intrinsics is None or message.pose is None:
        raise ValueError(f"frame {message.seq} is not a simulator frame (no pixels, "
                         "intrinsics or pose)")
    rgb = image_of(message)
    h, w = rgb.shape[:2]
    depth = None
    if message.depth is not None:
        if len(message.depth) != 4 * h * w:
            raise ValueError(f"frame {message.seq}: depth of {len(message.depth)} bytes for "
                             f"a {w}x{h} image (want {4 * h * w})")
        depth = np.frombuffer(message.depth, dtype="<f4").reshape(h, w).astype(np.float32)
    fx, fy, cx, cy, width, height = message.intrinsics
    return RobotFrame(message.camera, rgb, depth,
                      CameraIntrinsics(fx, fy, cx, cy, int(width), int(height)),
                      np.asarray(message.pose, dtype=float).reshape(4, 4), message.stamp)


class BusPolicies:
    """The one store method the simulated arm reads (the taught tracking
    Q-table), from the knowledge node."""

    def __init__(self, bus: Bus) -> None:
        self.bus = bus

    def load_policy(self, name: str) -> Any:
        kept = self.bus.call("knowledge", "load_policy", name)
        return None if kept is None else (kept[0], kept[1])


class SimBody:
    """The motion node's simulator: the skills, the cameras, the views, the truth.

    Parameters
    ----------
    bus : Bus
        For the taught tracking policy (asked from the knowledge node at each track).
    seed : int
        The seeded scene (:func:`teachbot.robot.sim.scenes.random_scene`).
    app : Settings
        Sim size and renderer, every skill's parameters (as ``Controller.open``).
    """

    def __init__(self, bus: Bus, seed: int, app: Any) -> None:
        from teachbot.agent.controller import TRACKING_POLICY, SimMotion, stored_policy
        from teachbot.agent.skills.config import SkillParams
        from teachbot.robot.sim.scenes import random_scene
        from teachbot.robot.sim.world import SimWorld

        try:
            self.world = SimWorld(random_scene(seed),
                                  scene_size=(app.sim.width, app.sim.height),
                                  gl_backend=app.sim.gl_backend or None)
        except Exception as exc:  # MuJoCo / OpenGL set-up failures come in many types
            raise ValueError(f"simulation scene could not start: {type(exc).__name__}: "
                             f"{exc}") from exc
        policies = BusPolicies(bus)
        self.motion = SimMotion(self.world, params=SkillParams.from_settings(app),
                                taught_policy=lambda: stored_policy(policies, TRACKING_POLICY))
        from teachbot.agent.cancel import CancelToken

        #: Cancelled by ``motion/urgent/cancel`` (another thread): the skill stops at
        #: its next control tick, as ``Controller.cancel`` in one process.
        self.token = CancelToken()
        self._lock = threading.Lock()
        self._turn: int | None = None
        self._stopped_turn: int | None = None
        self._stop_reason = "stop"
        self._frames: dict[tuple[str, bool], Frame] = {}
        self._seq = 0
        self.rendered = 0
        self._truth_since = self.world.truth.object_positions()

    def cancellable(self, action: Any) -> Any:
        """``action`` run under this body's cancel token.

        The dialogue node names its turn (``_turn``): a stop for that turn that
        came before the action started (the dialogue was still looking) cancels
        it from the start, as ``Controller.cancel`` does in one process; a stop
        for an older turn does not.
        """
        from teachbot.agent.cancel import watching

        def run(*args: Any, _turn: int | None = None, **kwargs: Any) -> Any:
            with self._lock:
                self._turn = _turn
                if _turn is not None and self._stopped_turn == _turn:
                    self.token.cancel(self._stop_reason)  # stopped before it started
                else:
                    self.token.clear()
            with watching(self.token):
                return action(*args, **kwargs)

        return run

    def cancel(self, reason: str = "stop", turn: int | None = None) -> bool:
        """Stop the running skill of ``turn`` (any turn when None), and any later skill
        of that turn (any thread; returns at once)."""
        with self._lock:
            self._stopped_turn, self._stop_reason = turn, str(reason)
            if turn is None or turn == self._turn:
                self.token.cancel(str(reason))
        return True

    def frame(self, camera: str = "scene", since: float | None = None,
              depth: bool = True) -> Frame | None:
        """The camera's frame now; None when ``since`` is already the simulator's time
        (nothing moved since the caller's frame). One render per camera and instant."""
        now = self.world.time
        if since is not None and float(since) == now:
            return None
        key = (str(camera), bool(depth))
        kept = self._frames.get(key)
        if kept is None or kept.stamp != now:
            self._seq += 1
            kept = frame_message(self.world.frame(str(camera), depth=bool(depth)), self._seq)
            self._frames[key] = kept
            self.rendered += 1
        return kept

    def views(self, obj: Any, recognise: bool = False) -> list:
        """The arm camera's views of ``obj`` (empty when it cannot be found or
        viewed), as :class:`CameraAppearance` takes them in one process."""
        from teachbot.agent.appearance import RecognitionParams
        from teachbot.agent.recognition import locate
        from teachbot.agent.skills.views import take_views

        params = RecognitionParams().views
        centre = locate(self.world, obj, params=params)
        if centre is None:
            return []
        return list(take_views(self.world, centre, params=params, recognise=recognise,
                               clearance=self.motion.params.views).rois)

    def pose(self) -> tuple[float, float, float]:
        return tuple(self.world.base_pose())

    # -- direct motion (the web panel's drive, arm and gripper) -------------
    def status(self) -> dict:
        """Base pose, arm joints, gripper opening, simulator time, what is held."""
        positions = self.world.joint_states().positions
        held = self.motion.holding
        return {"base_pose": [round(v, 4) for v in self.world.base_pose()],
                "joints": {k: round(v, 4) for k, v in positions.items()
                           if not k.startswith("finger")},
                "gripper_opening": round(float(self.world.gripper_opening()), 4),
                "sim_time": round(float(self.world.time), 3),
                "held": None if held is None else held.id, "imagined": False}

    def wheels(self, linear: float, angular: float) -> bool:
        """Set the base's velocity (m/s, rad/s) until the next ``wheels`` or ``stop``."""
        r, track = self.world.wheel_radius, self.world.wheel_track
        self.world.set_wheel_velocities((linear - angular * track / 2) / r,
                                        (linear + angular * track / 2) / r)
        return True

    def advance(self, seconds: float) -> float:
        """Let ``seconds`` of simulated time pass (at most 1 s a call); the new time."""
        seconds = float(seconds)
        if not 0 < seconds <= 1.0:
            raise ValueError(f"seconds must be in (0, 1], got {seconds!r}")
        self.world.wait(seconds)
        return float(self.world.time)

    def arm(self, joints: dict) -> bool:
        """Arm joint targets (radians, clamped to the limits), then half a second."""
        self.world.set_joint_targets({str(k): float(v) for k, v in joints.items()})
        self.world.wait(0.5)
        return True

    def gripper(self, opening: float) -> bool:
        self.world.set_gripper(float(opening))
        self.world.wait(0.5)
        return True

    def truth(self) -> dict:
        """Ground truth since the previous call (as ``Controller.truth`` in one process)."""
        from teachbot.agent.controller import sim_truth

        out = sim_truth(self.world, self._truth_since)
        self._truth_since = self.world.truth.object_positions()
        return out

    def close(self) -> None:
        self.world.close()


class FrameRobot:
    """The few things :class:`~teachbot.agent.controller.RgbdPerception` asks of a
    robot (``time``, ``frame``), answered by the camera node.

    ``time`` fetches a frame newer than the one held (``grab(since=...)``), or
    keeps the held one when the simulator has not moved; ``frame`` returns it.
    """

    def __init__(self, bus: Bus, latest: Any = None) -> None:
        self.bus = bus
        self.latest = latest
        self.current: Frame | None = None
        self.grabbed = 0
        self.from_stream = 0

    @property
    def time(self) -> float:
        held = self.current
        streamed = None if self.latest is None else self.latest.frame
        if streamed is not None and streamed.png is not None and (
                held is None or streamed.stamp > held.stamp):
            held = streamed
        answer = self.bus.call("camera", "grab", since=None if held is None else held.stamp)
        if answer is None:
            if held is not self.current:
                self.from_stream += 1
        else:
            held = answer
            self.grabbed += 1
        if held is None:
            raise ValueError("the camera sent no frame")
        self.current = held
        return held.stamp

    def frame(self, camera: str, *, depth: bool = True) -> Any:
        if self.current is None:
            self.time  # noqa: B018 - fetches the frame
        assert self.current is not None
        return robot_frame(self.current)


class RemoteBody:
    """The base pose of the simulated robot (the appearance's answer cache key)."""

    def __init__(self, bus: Bus) -> None:
        self.bus = bus

    def base_pose(self) -> tuple[float, float, float]:
        return tuple(self.bus.call("motion", "pose"))


def remote_views_appearance(bus: Bus, db_url: str, timeout: float) -> Any:
    """The one-process camera appearance of ``--scene sim``, its views taken by the
    motion node's arm and its fallback view (the head camera's region) from the
    perception node."""
    from teachbot.agent.appearance import CameraAppearance
    from teachbot.knowledge.appearance import appearance_path

    class RemoteViewsAppearance(CameraAppearance):
        """A :class:`CameraAppearance` whose body is on the motion node."""

        def views_of(self, obj: Any, *, recognise: bool = False) -> list:
            rois = bus.call("motion", "views", obj, recognise=recognise, timeout=timeout)
            if rois:
                return list(rois)
            if not obj.features:
                return []
            roi = bus.call("perception", "roi", obj.features[0])
            return [] if roi is None else [roi]

    try:
        path = appearance_path(db_url)
    except ValueError:  # in-memory or server database: keep the memory in this process
        path = None

    def colours_of(label: str) -> set:
        return {o.colour for o in bus.call("knowledge", "objects", type=label,
                                           include_subtypes=False)}

    return RemoteViewsAppearance(None, colours_of=colours_of, path=path, robot=RemoteBody(bus))

