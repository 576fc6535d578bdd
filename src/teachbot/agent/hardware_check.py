"""What each real part reports when it is asked: the work behind ``teachbot hardware check``.

Each check opens one part with its settings section, asks it for something it
can only know when it is connected, closes it and returns a record
``{"part", "where", "ok", "report"}`` (``report`` says what was read or why not).
"""

from __future__ import annotations

from typing import Any

from teachbot.config import ArmSettings, BaseSettings, CameraSettings


def check_camera(cam: CameraSettings) -> dict[str, Any]:
    """Open the camera, take a frame, report its size and rate."""
    from teachbot.robot.hardware.camera import Camera, CameraError

    try:
        with Camera(cam) as camera:
            frame = camera.latest(timeout=3.0)
            h, w = frame.rgb.shape[:2]
            return {"part": "camera", "where": cam.device, "ok": True,
                    "report": f"{w}x{h} at {camera.frame_rate:g} fps ({camera.kind})"}
    except CameraError as exc:
        return {"part": "camera", "where": cam.device, "ok": False, "report": str(exc)}


def check_arm(arm: ArmSettings) -> dict[str, Any]:
    """Battery voltage and the joint angles the servos report."""
    from teachbot.robot.hardware.arm import ServoArm
    from teachbot.robot.hardware.errors import HardwareError
    from teachbot.robot.hardware.lsc import LscBoard

    try:
        board = LscBoard(arm.port, baud=arm.baud, timeout_s=arm.timeout_s)
    except HardwareError as exc:
        return {"part": "arm", "where": arm.port, "ok": False, "report": str(exc)}
    try:
        volts = board.battery_voltage()
        angles = ServoArm(board, arm).read()
        joints = ", ".join(f"{n} {a:+.2f}" for n, a in angles.items())
        return {"part": "arm", "where": arm.port, "ok": True,
                "report": f"LSC board, battery {volts:.2f} V; joints (rad): {joints}"}
    except (HardwareError, ValueError) as exc:
        return {"part": "arm", "where": arm.port, "ok": False, "report": str(exc)}
    finally:
        board.close()


def check_base(base: BaseSettings) -> dict[str, Any]:
    """Firmware version, range and light level."""
    from teachbot.robot.hardware.base_link import BaseLink
    from teachbot.robot.hardware.errors import HardwareError

    try:
        link = BaseLink(base.port, baud=base.baud, timeout_s=base.timeout_s)
    except HardwareError as exc:
        return {"part": "base", "where": base.port, "ok": False, "report": str(exc)}
    try:
        version = link.ping()
        link.stop()
        rng = link.range_m()
        light = link.light()
        ahead = "no echo" if rng is None else f"{rng:.2f} m"
        return {"part": "base", "where": base.port, "ok": True,
                "report": f"{version}; range {ahead}; light {light:.2f}"}
    except HardwareError as exc:
        return {"part": "base", "where": base.port, "ok": False, "report": str(exc)}
    finally:
        link.close()
