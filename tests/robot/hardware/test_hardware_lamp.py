"""The lamp on the real base (seed 001 §IV.C) through the skills' lit_frame:
the light sensor of the base emulator switches it, a camera-only robot just
gives its picture."""

from __future__ import annotations

import time
from pathlib import Path

import cv2
import numpy as np

from teachbot.agent.skills.sensing import lit_frame
from teachbot.robot.hardware.emulator import BaseEmulator
from teachbot.robot.hardware.robot import HardwareRobot
from teachbot.robot.hardware.settings import BaseSettings, CameraSettings


def _video(path: Path, grey: int) -> Path:
    out = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"MJPG"), 20.0, (160, 120))
    for _ in range(4):
        out.write(np.full((120, 160, 3), grey, np.uint8))
    out.release()
    return path


def test_the_light_sensor_switches_the_lamp_on_and_off(tmp_path: Path):
    with BaseEmulator(light=80) as emu:  # 80 / 1023: dark
        robot = HardwareRobot.open(CameraSettings(device=str(_video(tmp_path / "v.avi", 120))),
                                   None, BaseSettings(port=emu.port))
        try:
            frame = lit_frame(robot, depth=False)
            assert frame.rgb.shape == (120, 160, 3)
            assert emu.lamp and robot.lamp_on
            emu.light = 700  # the room light is back
            lit_frame(robot, depth=False)
            assert not emu.lamp and not robot.lamp_on
        finally:
            robot.close()


def test_a_dark_picture_on_a_robot_without_a_lamp_is_just_given(tmp_path: Path):
    robot = HardwareRobot.open(CameraSettings(device=str(_video(tmp_path / "d.avi", 3))))
    try:
        t0 = time.monotonic()
        frame = lit_frame(robot, depth=False)
        assert frame.rgb.mean() < 10 and time.monotonic() - t0 < 5
        assert not robot.set_lamp(True)
    finally:
        robot.close()
