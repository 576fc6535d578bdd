"""The ``Robot`` interface: what the agent may ask of a body, simulated or real.

A robot has cameras that give RGB frames with depth, an arm of position-servoed
joints, a parallel gripper, a differential wheeled base with odometry, a clock
and a stop. The MuJoCo world (:mod:`teachbot.robot.sim.world`) implements it;
hardware drivers implement the same methods.

Conventions
-----------
* Images are RGB ``uint8`` ``(H, W, 3)``; depth is ``float32`` metres along the
  optical axis (z-depth), ``inf`` where nothing was seen.
* Camera poses are 4x4 ``world_from_camera`` transforms in the OpenCV camera
  convention: x right, y down, z forward (out of the lens). "World" is the
  robot's odometry frame, fixed at its start pose.
* Angles are radians, lengths metres, time seconds.
"""

from __future__ import annotations

import abc
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from teachbot.control.kinematics import ArmGeometry
from teachbot.vision.geometry import Intrinsics, backproject


@dataclass(frozen=True)
class CameraIntrinsics(Intrinsics):
    """Pinhole intrinsics in pixels (square pixels, no distortion) and the image size;
    usable wherever :mod:`teachbot.vision.geometry` takes an ``Intrinsics``."""

    width: int
    height: int

    def matrix(self) -> np.ndarray:
        """The 3x3 camera matrix K."""
        return np.array([[self.fx, 0.0, self.cx], [0.0, self.fy, self.cy], [0.0, 0.0, 1.0]])


@dataclass(frozen=True)
class Frame:
    """One camera image with depth and where the camera was.

    Attributes
    ----------
    camera : str
        Camera name (``"scene"`` head camera, ``"arm"`` wrist camera).
    rgb : ndarray of uint8, (H, W, 3)
    depth : ndarray of float32, (H, W) or None
        Metres along the optical axis; None when depth was not asked for.
    intrinsics : CameraIntrinsics
    pose : ndarray (4, 4)
        ``world_from_camera`` in OpenCV axes (x right, y down, z forward).
    time : float
        Robot clock when the frame was taken.
    """

    camera: str
    rgb: np.ndarray
    depth: np.ndarray | None
    intrinsics: CameraIntrinsics
    pose: np.ndarray
    time: float

    def point_in_world(self, u: float, v: float, depth: float) -> np.ndarray:
        """Back-project pixel ``(u, v)`` at z-depth ``depth`` into the world frame."""
        cam = backproject(u, v, depth, self.intrinsics)
        return self.pose[:3, :3] @ cam + self.pose[:3, 3]


@dataclass(frozen=True)
class JointStates:
    """Positions and velocities of named joints (radians, metres for slides)."""

    positions: dict[str, float] = field(default_factory=dict)
    velocities: dict[str, float] = field(default_factory=dict)


class Robot(abc.ABC):
    """A body the agent drives. All motions are targets: the robot's own servos
    (or the simulator's actuators) move towards them while time passes in
    :meth:`wait`."""

    #: Camera names this robot has.
    cameras: tuple[str, ...] = ()
    #: Arm joints accepted by :meth:`set_joint_targets`.
    joint_names: tuple[str, ...] = ()

    @property
    def rest_pose(self) -> dict[str, float]:
        """Arm joint set points that keep the arm out of the head camera's view
        (empty when the robot has none)."""
        return {}

    @property
    @abc.abstractmethod
    def geometry(self) -> ArmGeometry:
        """The arm's link lengths and limits (for kinematics)."""

    @property
    @abc.abstractmethod
    def time(self) -> float:
        """Robot clock, seconds since start."""

    @abc.abstractmethod
    def frame(self, camera: str, *, depth: bool = True) -> Frame:
        """Take a picture with one camera (ValueError for an unknown camera)."""

    @abc.abstractmethod
    def joint_states(self) -> JointStates:
        """Current arm joint positions and velocities, plus the two fingers."""

    @abc.abstractmethod
    def set_joint_targets(self, targets: Mapping[str, float]) -> None:
        """Servo set points for some arm joints (others keep theirs)."""

    @abc.abstractmethod
    def joint_targets(self) -> dict[str, float]:
        """Current servo set points of the arm joints."""

    @abc.abstractmethod
    def set_gripper(self, opening: float) -> None:
        """Gap between the fingers to servo to, metres (closing on an object
        squeezes it with the gripper's force limit)."""

    @abc.abstractmethod
    def gripper_opening(self) -> float:
        """Measured gap between the fingers, metres."""

    @abc.abstractmethod
    def set_wheel_velocities(self, left: float, right: float) -> None:
        """Wheel angular velocities, rad/s (positive drives forward)."""

    @abc.abstractmethod
    def base_pose(self) -> tuple[float, float, float]:
        """Odometry ``(x, y, yaw)`` of the base in the world frame."""

    @property
    @abc.abstractmethod
    def wheel_radius(self) -> float:
        """Wheel radius, metres."""

    @property
    @abc.abstractmethod
    def wheel_track(self) -> float:
        """Distance between the left and right wheels, metres."""

    @abc.abstractmethod
    def base_from_world(self) -> np.ndarray:
        """4x4 transform taking world (odometry) points into the base frame."""

    @abc.abstractmethod
    def wait(self, seconds: float) -> None:
        """Let ``seconds`` pass while the servos and wheels act."""

    @abc.abstractmethod
    def stop(self) -> None:
        """Stop the wheels and hold the arm where it is."""

    # -- optional sensors of the base (a robot without them keeps these) ----

    def range_m(self) -> float | None:
        """Range ahead of the base in metres (HC-SR04); None when there is no
        range sensor or nothing is within its reach."""
        return None

    def light(self) -> float | None:
        """Light sensor level in [0, 1]; None without a light sensor."""
        return None

    def set_lamp(self, on: bool) -> bool:
        """Switch the robot's lamp; False when it has none."""
        return False

    def drive(self, forward: float, turn: float) -> None:
        """Set the base's forward speed (m/s) and turn rate (rad/s, left positive)
        through the differential-drive wheel velocities."""
        r, b = self.wheel_radius, self.wheel_track
        self.set_wheel_velocities((forward - turn * b / 2) / r, (forward + turn * b / 2) / r)
