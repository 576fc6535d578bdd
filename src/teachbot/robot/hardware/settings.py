"""Settings of the hardware drivers: one frozen dataclass per part.

The lead composes them into :class:`teachbot.config.Settings` as sections
``[camera]``, ``[arm]`` and ``[base]``; every field has a default that fits
the seed 001 robot (USB camera 0, LSC-32 board on ``/dev/ttyUSB0``, an Arduino
UNO on ``/dev/ttyACM0``).
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class CameraSettings:
    """A camera opened with ``cv2.VideoCapture``.

    Attributes
    ----------
    device : str
        Device index (``"0"``), a video file path or a stream URL.
    width, height : int
        Resolution asked of the device (0: the device's own).
    fps : float
        Frame rate asked of the device (0: the device's own).
    calibration : str
        Path of a calibration JSON written by ``calibrate_chessboard`` ("" for
        none: the focal length is then estimated from ``fov_deg``).
    fov_deg : float
        Horizontal field of view assumed without a calibration.
    reconnect_s : float
        Pause between attempts to reopen a device that dropped.
    stale_s : float
        How long the last frame stands for the view after the camera stops
        giving frames (then nothing is in view, and the scene says why).
    """

    device: str = "0"
    width: int = 640
    height: int = 480
    fps: float = 30.0
    calibration: str = ""
    fov_deg: float = 60.0
    reconnect_s: float = 1.0
    stale_s: float = 2.0


@dataclass(frozen=True)
class ArmSettings:
    """An arm of serial servos on an LSC-series controller.

    Attributes
    ----------
    port : str
        Serial port of the LSC board ("" for no arm).
    baud : int
        The LSC boards talk at 9600 baud.
    joints : tuple of str
        Joint names in the order of ``servo_ids``.
    servo_ids : tuple of int
        Servo channel of each joint on the board.
    centre_pulse : tuple of int
        Pulse (500..2500 us) of each joint at angle 0.
    pulse_per_rad : tuple of float
        Pulse change per radian of each joint (negative for a reversed servo);
        a 180-degree LD-1501MG sweeps 2000 us over pi rad.
    limits : tuple of (str, float, float)
        ``joint -> (low, high)`` radians, checked before anything is sent.
    max_speed : float
        Largest joint speed asked of any servo, rad/s: a move's time is
        stretched until every joint keeps under it.
    gripper_id : int
        Servo channel of the gripper (-1 for none).
    gripper_pulse_closed, gripper_pulse_open : int
        Gripper pulses at gap 0 and at ``max_opening``.
    max_opening : float
        Widest gap between the fingers, metres.
    upper_arm, forearm, tool : float
        Link lengths, metres (shoulder-elbow, elbow-wrist, wrist-grasp point).
    shoulder_height : float
        Shoulder axis above the base top, metres.
    timeout_s : float
        Longest wait for a reply from the board.
    """

    port: str = ""
    baud: int = 9600
    joints: tuple[str, ...] = ("yaw", "shoulder", "elbow", "wrist", "roll")
    servo_ids: tuple[int, ...] = (1, 2, 3, 4, 5)
    centre_pulse: tuple[int, ...] = (1500, 1500, 1500, 1500, 1500)
    pulse_per_rad: tuple[float, ...] = (636.62, 636.62, 636.62, 636.62, 636.62)
    limits: tuple[tuple[str, float, float], ...] = (
        ("yaw", -1.5, 1.5),
        ("shoulder", -0.6, 1.5),
        ("elbow", -1.5, 1.5),
        ("wrist", -1.5, 1.5),
        ("roll", -1.5, 1.5),
    )
    max_speed: float = 1.0
    gripper_id: int = 6
    gripper_pulse_closed: int = 1500
    gripper_pulse_open: int = 2300
    max_opening: float = 0.06
    upper_arm: float = 0.105
    forearm: float = 0.09
    tool: float = 0.11
    shoulder_height: float = 0.07
    timeout_s: float = 0.3

    def __post_init__(self) -> None:
        # a TOML file gives lists; keep the settings hashable and immutable
        for name in ("joints", "servo_ids", "centre_pulse", "pulse_per_rad"):
            object.__setattr__(self, name, tuple(getattr(self, name)))
        object.__setattr__(self, "limits", tuple(tuple(x) for x in self.limits))


@dataclass(frozen=True)
class BaseSettings:
    """A wheeled base and its sensors behind a microcontroller (``firmware/teachbot_base``).

    Attributes
    ----------
    port : str
        Serial port of the microcontroller ("" for no base).
    baud : int
        Must match ``BAUD`` in the sketch.
    timeout_s : float
        Longest wait for a reply line.
    wheel_radius, wheel_track : float
        Metres, for odometry from commanded speeds.
    max_wheel_speed : float
        Wheel speed (rad/s) at full PWM (255).
    """

    port: str = ""
    baud: int = 115200
    timeout_s: float = 0.3
    wheel_radius: float = 0.033
    wheel_track: float = 0.16
    max_wheel_speed: float = 20.0
