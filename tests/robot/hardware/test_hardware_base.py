"""The base line protocol against an emulated microcontroller on a
pseudo-terminal (the real pyserial path): exact lines, misbehaving replies,
the watchdog, and the lamp's hysteresis."""

from __future__ import annotations

import time
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from teachbot.robot.hardware.base_link import BaseLink, lamp_decision
from teachbot.robot.hardware.emulator import BaseEmulator
from teachbot.robot.hardware.errors import HardwareError

SKETCH = Path(__file__).resolve().parents[3] / "firmware" / "teachbot_base" / "teachbot_base.ino"


def test_commands_and_replies():
    with BaseEmulator(range_cm=42.0, light=512) as emu:
        link = BaseLink(emu.port, timeout_s=0.5)
        assert link.ping() == "teachbot_base 1"
        assert link.motors(300, -40) == (255, -40)  # clamped before sending
        assert emu.pwm == (255, -40)
        assert link.range_m() == pytest.approx(0.42)
        assert link.light() == pytest.approx(512 / 1023)
        link.lamp(True)
        assert emu.lamp
        assert link.watchdog(50) == 100
        link.stop()
        assert emu.pwm == (0, 0)
        assert emu.lines == ["PING", "M 255 -40", "R", "L", "LED 1", "W 50", "S"]
        emu.range_cm = -1.0
        assert link.range_m() is None  # no echo: nothing in range
        with pytest.raises(HardwareError, match="refused 'X 1'"):
            link.ask("X 1")
        link.close()


def test_watchdog_stops_motors_when_commands_stop():
    with BaseEmulator(watchdog_ms=200) as emu:
        link = BaseLink(emu.port, timeout_s=0.5)
        link.motors(100, 100)
        for _ in range(5):  # a host that keeps driving keeps them on
            time.sleep(0.08)
            link.motors(100, 100)
        assert emu.pwm == (100, 100) and emu.watchdog_trips == 0
        time.sleep(0.4)  # the host goes quiet
        assert emu.pwm == (0, 0) and emu.watchdog_trips == 1
        link.close()


def test_noise_lines_are_skipped():
    with BaseEmulator(mode="garbled") as emu:
        link = BaseLink(emu.port, timeout_s=0.5)
        assert link.range_m() == pytest.approx(0.42)
        assert link.noise_lines >= 1
        link.close()


@pytest.mark.parametrize("mode", ["corrupt", "short", "silent", "delayed"])
def test_bad_replies_are_named_errors(mode):
    with BaseEmulator(mode=mode, delay_s=0.4) as emu:
        link = BaseLink(emu.port, timeout_s=0.2)
        with pytest.raises(HardwareError, match=emu.port):
            link.range_m()
        if mode == "delayed":  # the late reply must not answer the next question
            time.sleep(0.5)
            emu.mode, emu.light = "ok", 1023
            assert link.light() == 1.0
        link.close()


def test_absent_port_is_named():
    with pytest.raises(HardwareError, match="/dev/ttyNOPE7"):
        BaseLink("/dev/ttyNOPE7")


@given(levels=st.lists(st.floats(0.0, 1.0), min_size=1, max_size=40))
def test_lamp_hysteresis(levels):
    on = False
    for level in levels:
        new = lamp_decision(level, on)
        if level < 0.25:
            assert new
        elif level > 0.40:
            assert not new
        else:
            assert new == on  # between the thresholds it never flickers
        on = new


def test_firmware_speaks_the_same_protocol():
    """The sketch answers every command the host sends, with the watchdog."""
    text = SKETCH.read_text(encoding="utf-8")
    for token in ('"PING"', '"M"', '"S"', '"R"', '"L"', '"LED"', '"W"', "OK PING teachbot_base",
                  "ERR R no_echo", "bad_command", "watchdogMs", "BAUD = 115200"):
        assert token in text, token
