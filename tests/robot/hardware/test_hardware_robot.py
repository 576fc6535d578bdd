"""HardwareRobot behind the Robot interface, over emulated boards on
pseudo-terminals and a generated video as the camera."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
import pytest

from teachbot.robot.hardware.calibration import (
    calibrate_chessboard,
    load_calibration,
    save_calibration,
)
from teachbot.robot.hardware.emulator import BaseEmulator, LscEmulator
from teachbot.robot.hardware.errors import HardwareError
from teachbot.robot.hardware.robot import HardwareRobot
from teachbot.robot.hardware.settings import ArmSettings, BaseSettings, CameraSettings


def test_arm_and_base_through_the_interface(tmp_path: Path):
    video = tmp_path / "v.avi"
    out = cv2.VideoWriter(str(video), cv2.VideoWriter_fourcc(*"MJPG"), 20.0, (160, 120))
    for _ in range(4):
        out.write(np.full((120, 160, 3), 90, np.uint8))
    out.release()
    with LscEmulator() as lsc_emu, BaseEmulator(watchdog_ms=300, range_cm=55) as base_emu:
        robot = HardwareRobot.open(
            CameraSettings(device=str(video)),
            ArmSettings(port=lsc_emu.port, max_speed=10.0),
            BaseSettings(port=base_emu.port))
        try:
            assert robot.frame("scene").rgb.shape == (120, 160, 3)
            assert robot.frame("scene").depth is None  # no depth sensor: not faked
            robot.set_joint_targets({"shoulder": 0.4, "elbow": -0.2})
            robot.wait(0.15)
            joints = robot.joint_states().positions
            assert joints["shoulder"] == pytest.approx(0.4, abs=0.01)
            assert joints["elbow"] == pytest.approx(-0.2, abs=0.01)
            robot.set_gripper(0.03)
            robot.wait(0.35)
            assert robot.gripper_opening() == pytest.approx(0.03, abs=0.002)
            robot.drive(0.1, 0.0)
            robot.wait(0.8)  # longer than the watchdog: wait keeps the motors on
            assert base_emu.pwm[0] > 0 and base_emu.pwm == (base_emu.pwm[0],) * 2
            assert base_emu.watchdog_trips == 0
            x, y, yaw = robot.base_pose()
            assert x == pytest.approx(0.08, abs=0.02) and abs(y) < 1e-6 and yaw == 0.0
            assert robot.range_m() == pytest.approx(0.55)
            robot.stop()
            assert base_emu.pwm == (0, 0)
            with pytest.raises(ValueError, match="unknown camera"):
                robot.frame("arm")
        finally:
            robot.close()


def test_absent_parts_say_which_setting():
    robot = HardwareRobot()
    with pytest.raises(HardwareError, match=r"\[arm\] port"):
        robot.set_joint_targets({"yaw": 0.0})
    with pytest.raises(HardwareError, match=r"\[base\] port"):
        robot.drive(0.1, 0.0)
    with pytest.raises(HardwareError, match=r"\[camera\] device"):
        robot.frame("scene")
    with pytest.raises(HardwareError, match="/dev/ttyNOPE3"):
        HardwareRobot.open(arm=ArmSettings(port="/dev/ttyNOPE3"))


def _chessboard_views(k: np.ndarray, size=(640, 480), pattern=(9, 6), square=0.025):
    """Views of a flat chessboard through a pinhole camera ``k`` (no distortion)."""
    cols, rows = pattern[0] + 1, pattern[1] + 1
    px = 40  # texture pixels per square
    tex = np.kron((np.indices((rows, cols)).sum(0) % 2) * 255, np.ones((px, px))).astype(np.uint8)
    tex = cv2.copyMakeBorder(tex, px, px, px, px, cv2.BORDER_CONSTANT, value=255)
    metres_from_tex = np.array([[square / px, 0, -square], [0, square / px, -square], [0, 0, 1]])
    views = []
    for rx, ry, tz in [(0.0, 0.0, 0.5), (0.4, 0.0, 0.55), (0.0, 0.45, 0.5), (-0.35, 0.3, 0.6),
                       (0.3, -0.4, 0.55), (-0.2, -0.2, 0.45)]:
        r, _ = cv2.Rodrigues(np.array([rx, ry, 0.1]))
        t = np.array([-0.1, -0.07, tz])
        h = k @ np.column_stack([r[:, 0], r[:, 1], t]) @ metres_from_tex
        img = cv2.warpPerspective(tex, h, size, borderValue=128)
        views.append(cv2.cvtColor(img, cv2.COLOR_GRAY2RGB))
    return views


def test_chessboard_calibration_recovers_focal_length(tmp_path: Path):
    k = np.array([[520.0, 0, 320.0], [0, 520.0, 240.0], [0, 0, 1]])
    views = _chessboard_views(k)
    cal = calibrate_chessboard(views[:5])
    assert cal.views >= 4 and cal.rms < 1.0
    assert cal.fx == pytest.approx(520.0, rel=0.03) and cal.fy == pytest.approx(520.0, rel=0.03)
    path = tmp_path / "cal.json"
    save_calibration(cal, path)
    back = load_calibration(path)
    assert back == cal
    half = back.intrinsics(320, 240)  # the geometry step at a smaller frame
    assert half.fx == pytest.approx(cal.fx / 2) and half.width == 320
    # seed 001's metric size: 0.05 m at 0.5 m spans f * 0.1 pixels
    assert 0.05 * half.fx / 0.5 == pytest.approx(26.0, rel=0.05)
    with pytest.raises(ValueError, match="found in 0 frame"):
        calibrate_chessboard([np.full((480, 640, 3), 128, np.uint8)] * 3)
    (tmp_path / "bad.json").write_text("{}")
    with pytest.raises(ValueError, match="wrong fields"):
        load_calibration(tmp_path / "bad.json")
