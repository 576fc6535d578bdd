"""``HardwareRobot``: the :class:`~teachbot.robot.base.Robot` interface over real
parts: a camera, a servo arm on an LSC board, and a wheeled base with sensors
behind the ``teachbot_base`` microcontroller. Any part may be absent; asking an
absent part to act raises :class:`HardwareError` saying which setting is empty.

What real hardware cannot give, it does not pretend: frames have no depth
(``depth`` is None), and odometry integrates the commanded wheel speeds (the
seed 001 base has no encoders), so it drifts with slip and battery.
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping

import numpy as np

from teachbot.control.kinematics import ArmGeometry
from teachbot.robot.base import Frame, JointStates, Robot
from teachbot.robot.hardware.arm import ServoArm
from teachbot.robot.hardware.base_link import PWM_MAX, BaseLink
from teachbot.robot.hardware.calibration import intrinsics_from_fov, load_calibration
from teachbot.robot.hardware.camera import Camera
from teachbot.robot.hardware.errors import HardwareError
from teachbot.robot.hardware.lsc import LscBoard
from teachbot.robot.hardware.settings import ArmSettings, BaseSettings, CameraSettings


class HardwareRobot(Robot):
    """A real robot from its parts (each optional).

    Parameters
    ----------
    camera : Camera, optional
        Started.
    arm : ServoArm, optional
    base : BaseLink, optional
    base_settings : BaseSettings
        Wheel radius and track, and the wheel speed of full PWM.
    """

    cameras = ("scene",)

    def __init__(self, *, camera: Camera | None = None, arm: ServoArm | None = None,
                 base: BaseLink | None = None, base_settings: BaseSettings | None = None) -> None:
        self.camera = camera
        self.arm = arm
        self.base = base
        self.base_settings = base_settings or BaseSettings()
        self.joint_names = arm.names if arm is not None else ()
        self._t0 = time.monotonic()
        self._pose = [0.0, 0.0, 0.0]
        self._wheels = (0.0, 0.0)
        self._odom_at = self._t0
        self._intrinsics = None
        self._last_read: tuple[float, dict[str, float]] | None = None

    @classmethod
    def open(cls, camera: CameraSettings | None = None, arm: ArmSettings | None = None,
             base: BaseSettings | None = None) -> HardwareRobot:
        """Open the configured parts: a camera when ``camera.device`` is set, the arm
        and base when their ports are. Parts opened before a failure are closed."""
        parts: list = []
        try:
            cam = Camera(camera).start() if camera is not None and camera.device else None
            parts.append(cam)
            servo = None
            if arm is not None and arm.port:
                board = LscBoard(arm.port, baud=arm.baud, timeout_s=arm.timeout_s)
                parts.append(board)
                servo = ServoArm(board, arm)
            link = None
            if base is not None and base.port:
                link = BaseLink(base.port, baud=base.baud, timeout_s=base.timeout_s)
                parts.append(link)
                link.ping()
        except Exception:
            for part in parts:
                if part is not None:
                    part.close()
            raise
        robot = cls(camera=cam, arm=servo, base=link, base_settings=base)
        if cam is not None and camera.calibration:
            robot._intrinsics = load_calibration(camera.calibration)
        return robot

    def _need(self, part: object, what: str, setting: str) -> None:
        if part is None:
            raise HardwareError(f"this robot has no {what} ({setting} is not set)")

    # -- Robot interface ---------------------------------------------------

    @property
    def geometry(self) -> ArmGeometry:
        return self.arm.geometry() if self.arm is not None else ArmGeometry()

    @property
    def time(self) -> float:
        return time.monotonic() - self._t0

    def frame(self, camera: str, *, depth: bool = True) -> Frame:
        if camera != "scene":
            raise ValueError(f"unknown camera {camera!r}; this robot has: scene")
        self._need(self.camera, "camera", "[camera] device")
        latest = self.camera.latest()
        h, w = latest.rgb.shape[:2]
        k = (self._intrinsics.intrinsics(w, h) if self._intrinsics is not None
             else intrinsics_from_fov(self.camera.settings.fov_deg, w, h))
        return Frame("scene", latest.rgb, None, k, np.eye(4), self.time)

    def joint_states(self) -> JointStates:
        self._need(self.arm, "arm", "[arm] port")
        now, positions = self.time, self.arm.read()
        velocities = {n: 0.0 for n in positions}
        if self._last_read is not None and now > self._last_read[0]:
            dt = now - self._last_read[0]
            velocities = {n: (p - self._last_read[1].get(n, p)) / dt for n, p in positions.items()}
        self._last_read = (now, positions)
        if self.arm.settings.gripper_id >= 0:
            half = self.arm.gripper_opening() / 2
            positions.update(finger_l=half, finger_r=half)
        return JointStates(positions, velocities)

    def set_joint_targets(self, targets: Mapping[str, float]) -> None:
        self._need(self.arm, "arm", "[arm] port")
        self.arm.move(targets)

    def joint_targets(self) -> dict[str, float]:
        return self.arm.targets() if self.arm is not None else {}

    def set_gripper(self, opening: float) -> None:
        self._need(self.arm, "arm", "[arm] port")
        self.arm.set_gripper(opening)

    def gripper_opening(self) -> float:
        self._need(self.arm, "arm", "[arm] port")
        return self.arm.gripper_opening()

    def set_wheel_velocities(self, left: float, right: float) -> None:
        self._need(self.base, "wheeled base", "[base] port")
        for value in (left, right):
            if not math.isfinite(value):
                raise ValueError(f"wheel velocities must be finite, got {left}, {right}")
        self._integrate()
        top = self.base_settings.max_wheel_speed
        left, right = (max(-top, min(top, float(v))) for v in (left, right))
        self._wheels = (left, right)
        self._send_wheels()

    def _send_wheels(self) -> None:
        top = self.base_settings.max_wheel_speed
        left, right = self._wheels
        self.base.motors(round(left / top * PWM_MAX), round(right / top * PWM_MAX))

    def _integrate(self) -> None:
        now = time.monotonic()
        dt, self._odom_at = now - self._odom_at, now
        left, right = self._wheels
        r, b = self.wheel_radius, self.wheel_track
        v, w = r * (left + right) / 2, r * (right - left) / b
        x, y, yaw = self._pose
        mid = yaw + w * dt / 2
        self._pose = [x + v * dt * math.cos(mid), y + v * dt * math.sin(mid), yaw + w * dt]

    def base_pose(self) -> tuple[float, float, float]:
        self._integrate()
        x, y, yaw = self._pose
        return x, y, yaw

    @property
    def wheel_radius(self) -> float:
        return self.base_settings.wheel_radius

    @property
    def wheel_track(self) -> float:
        return self.base_settings.wheel_track

    def base_from_world(self) -> np.ndarray:
        x, y, yaw = self.base_pose()
        c, s = math.cos(yaw), math.sin(yaw)
        t = np.eye(4)
        t[:2, :2] = [[c, s], [-s, c]]
        t[:2, 3] = -t[:2, :2] @ np.array([x, y])
        return t

    def wait(self, seconds: float) -> None:
        """Sleep ``seconds``, re-sending the wheel command often enough that the
        base's watchdog (500 ms by default) keeps the motors on while driving."""
        end = time.monotonic() + max(0.0, float(seconds))
        while True:
            left = end - time.monotonic()
            if left <= 0:
                break
            time.sleep(min(left, 0.2))
            if self.base is not None and self._wheels != (0.0, 0.0):
                self._integrate()
                self._send_wheels()

    def stop(self) -> None:
        if self.base is not None:
            self._integrate()
            self._wheels = (0.0, 0.0)
            self.base.stop()
        if self.arm is not None:
            self.arm.move(self.arm.read())  # hold where it is

    # -- sensors of the base -------------------------------------------------

    def range_m(self) -> float | None:
        """HC-SR04 range ahead, metres (None: no echo)."""
        self._need(self.base, "wheeled base", "[base] port")
        return self.base.range_m()

    def light(self) -> float:
        """Light sensor level in [0, 1]."""
        self._need(self.base, "wheeled base", "[base] port")
        return self.base.light()

    def set_lamp(self, on: bool) -> bool:
        """Switch the lamp LEDs (D13 of the base's sketch); False without a base."""
        if self.base is None:
            return False
        self.base.lamp(bool(on))
        self.lamp_on = bool(on)
        return True

    def close(self) -> None:
        """Stop and release every part."""
        try:
            if self.base is not None:
                self.base.stop()
        except HardwareError:
            pass  # closing must not fail on a base that went away
        for part in (self.camera, self.arm.board if self.arm else None, self.base):
            if part is not None:
                part.close()
