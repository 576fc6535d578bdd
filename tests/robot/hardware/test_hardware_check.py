"""``teachbot hardware check`` against emulated boards and an absent camera."""

from __future__ import annotations

import json

from teachbot.interfaces.cli import main
from teachbot.robot.hardware.emulator import BaseEmulator, LscEmulator


def test_check_lists_parts(capsys):
    with LscEmulator(millivolts=7600) as lsc_emu, BaseEmulator(range_cm=30, light=1023) as b:
        code = main(["hardware", "check", "--camera", "none", "--arm-port", lsc_emu.port,
                     "--base-port", b.port, "--json"])
    parts = {p["part"]: p for p in json.loads(capsys.readouterr().out)["parts"]}
    assert code == 0
    assert parts["camera"]["ok"] is None
    assert parts["arm"]["ok"] and "7.60 V" in parts["arm"]["report"]
    assert "shoulder +0.00" in parts["arm"]["report"]
    assert parts["base"]["ok"] and "range 0.30 m" in parts["base"]["report"]


def test_check_names_absent_parts(capsys):
    code = main(["hardware", "check", "--camera", "63", "--arm-port", "/dev/ttyNOPE1",
                 "--base-port", "/dev/ttyNOPE2"])
    out = capsys.readouterr().out
    assert code == 1
    assert "FAIL camera 63: camera '63' cannot be opened" in out
    assert "/dev/ttyNOPE1" in out and "/dev/ttyNOPE2" in out
