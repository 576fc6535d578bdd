"""The LSC servo board driver against an emulated board on a pseudo-terminal
(the real pyserial path): byte-exact frames, misbehaving replies, the arm's
limits, speed limit and the PID loop on read-back positions."""

from __future__ import annotations

import time

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from teachbot.robot.hardware import lsc
from teachbot.robot.hardware.arm import ServoArm, joint_maps, plan_move
from teachbot.robot.hardware.emulator import LscEmulator
from teachbot.robot.hardware.errors import HardwareError
from teachbot.robot.hardware.settings import ArmSettings

# Frames worked out by hand from the protocol table (header 55 55, length =
# params + 2, command, little-endian 16-bit values).
MOVE_1 = bytes.fromhex("5555 08 03 01 e803 01 dc05")  # servo 1 -> 1500 in 1000 ms
MOVE_2 = bytes.fromhex("5555 0b 03 02 f401 01 dc05 02 d007")  # 1->1500, 2->2000 in 500 ms
BATTERY = bytes.fromhex("5555 02 0f")
READ_12 = bytes.fromhex("5555 05 15 02 01 02")
UNLOAD_123 = bytes.fromhex("5555 06 14 03 01 02 03")


def test_frames_byte_exact():
    assert lsc.move_frame({1: 1500}, 1000) == MOVE_1
    assert lsc.move_frame({1: 1500, 2: 2000}, 500) == MOVE_2
    assert lsc.frame(lsc.GET_BATTERY_VOLTAGE) == BATTERY
    assert lsc.ids_frame(lsc.MULT_SERVO_POS_READ, [1, 2]) == READ_12
    assert lsc.ids_frame(lsc.MULT_SERVO_UNLOAD, [1, 2, 3]) == UNLOAD_123


@pytest.mark.parametrize("pulses, ms, match", [
    ({}, 100, "at least one"), ({1: 2600}, 100, "500..2500"), ({40: 1500}, 100, "0..31"),
    ({1: 1500}, 40000, "0..30000"),
])
def test_bad_moves_refused(pulses, ms, match):
    with pytest.raises(ValueError, match=match):
        lsc.move_frame(pulses, ms)


def _wait_for(predicate, timeout=1.0):
    deadline = time.monotonic() + timeout
    while not predicate() and time.monotonic() < deadline:
        time.sleep(0.01)
    return predicate()


def test_board_over_pty():
    with LscEmulator(millivolts=7412) as emu:
        board = lsc.LscBoard(emu.port, timeout_s=0.5)
        try:
            board.move({1: 1500, 2: 2000}, 500)
            assert _wait_for(lambda: bytes(emu.received) == MOVE_2)
            assert board.battery_voltage() == pytest.approx(7.412)
            assert bytes(emu.received).endswith(BATTERY)
            time.sleep(0.55)
            assert board.positions([1, 2]) == {1: 1500, 2: 2000}
            assert bytes(emu.received).endswith(READ_12)
            board.unload([1, 2, 3])
            assert _wait_for(lambda: bytes(emu.received).endswith(UNLOAD_123))
        finally:
            board.close()


def test_noise_before_reply_is_skipped():
    with LscEmulator(mode="garbled", millivolts=6800) as emu:
        board = lsc.LscBoard(emu.port, timeout_s=0.5)
        assert board.battery_voltage() == pytest.approx(6.8)
        assert board.reader.skipped > 0
        board.close()


@pytest.mark.parametrize("mode", ["corrupt", "short", "silent", "delayed"])
def test_bad_replies_are_named_errors(mode):
    with LscEmulator(mode=mode, delay_s=0.4) as emu:
        board = lsc.LscBoard(emu.port, timeout_s=0.2)
        with pytest.raises(HardwareError, match=emu.port):
            board.positions([1, 2])
        if mode == "delayed":  # the late reply must not answer the next question
            time.sleep(0.5)
            emu.mode = "ok"
            emu.millivolts = 7000
            assert board.battery_voltage() == pytest.approx(7.0)
        board.close()


def test_absent_port_is_named():
    with pytest.raises(HardwareError, match="/dev/ttyNOPE9"):
        lsc.LscBoard("/dev/ttyNOPE9")


def test_limits_and_speed_limit_before_sending():
    arm = ArmSettings()
    joints = joint_maps(arm)
    plan = plan_move(joints, {"yaw": 3.0, "elbow": -0.5}, {"yaw": 0.0, "elbow": 0.0},
                     max_speed=1.0)
    assert plan.clamped == ("yaw",) and plan.angles["yaw"] == 1.5
    assert plan.time_ms == 1500  # 1.5 rad at 1 rad/s
    assert plan.pulses[1] == round(1500 + 636.62 * 1.5)
    with pytest.raises(ValueError, match="unknown arm joint"):
        plan_move(joints, {"knee": 0.1}, {}, max_speed=1.0)
    with pytest.raises(ValueError, match="finite"):
        plan_move(joints, {"yaw": float("nan")}, {}, max_speed=1.0)


@settings(max_examples=60, deadline=None)
@given(targets=st.dictionaries(st.sampled_from(ArmSettings().joints),
                               st.floats(-1e6, 1e6, allow_nan=False), min_size=1),
       current=st.dictionaries(st.sampled_from(ArmSettings().joints), st.floats(-1.5, 1.5)),
       speed=st.floats(0.05, 10.0))
def test_plans_never_leave_pulse_range_or_speed(targets, current, speed):
    joints = joint_maps(ArmSettings())
    plan = plan_move(joints, targets, current, max_speed=speed)
    assert all(500 <= p <= 2500 for p in plan.pulses.values())
    lsc.move_frame(plan.pulses, plan.time_ms)  # always a sendable frame
    for name, angle in plan.angles.items():
        moved = abs(angle - current.get(name, angle))
        assert moved <= speed * max(plan.time_ms, 1) / 1000.0 + 1e-3 or plan.time_ms == 30000


@pytest.mark.parametrize("change, match", [
    ({"servo_ids": (1, 2)}, "one entry per joint"),
    ({"servo_ids": (1, 1, 2, 3, 4)}, "repeat"),
    ({"limits": (("yaw", -1.0, 1.0),)}, "no limits"),
    ({"limits": (("yaw", -3.0, 3.0), ("shoulder", 0, 1), ("elbow", 0, 1), ("wrist", 0, 1),
                 ("roll", 0, 1))}, "outside 500..2500"),
])
def test_bad_arm_settings(change, match):
    from dataclasses import replace

    with pytest.raises(ValueError, match=match):
        joint_maps(replace(ArmSettings(), **change))


def test_pid_closes_loop_on_sagging_servos():
    with LscEmulator(sag=25) as emu:  # every servo 25 pulses (~0.04 rad) short under load
        board = lsc.LscBoard(emu.port, timeout_s=0.5)
        arm = ServoArm(board, ArmSettings(max_speed=5.0))
        target = {"shoulder": 0.5, "elbow": -0.3}
        arm.move(target, current={"shoulder": 0.0, "elbow": 0.0})
        time.sleep(0.15)
        open_loop = max(abs(target[n] - a) for n, a in arm.read().items() if n in target)
        errors = arm.settle(target, cycles=25, dt=0.05, tolerance=0.005)
        closed = max(abs(e) for e in errors.values())
        assert open_loop > 0.03 and closed <= 0.005, (open_loop, closed)
        board.close()


@settings(max_examples=80, deadline=None)
@given(noise=st.binary(max_size=60), params=st.binary(max_size=20))
def test_reader_finds_a_frame_after_any_noise(noise, params):
    reply = lsc.frame(lsc.MULT_SERVO_POS_READ, params)
    stream = iter(bytes(noise + reply))

    def read(n):
        return bytes(b for _, b in zip(range(n), stream, strict=False))

    reader = lsc.FrameReader(read)
    got = []
    # a generous deadline: on a loaded machine 2 ms could pass before the bytes are read
    while (frame := reader.next(time.monotonic() + 0.05)) is not None and len(got) < 30:
        got.append(frame)  # an exhausted stream gives None at the deadline
    # whatever the noise made of the stream, reading never crashes and the real
    # frame is found unless the noise itself ended in a header that swallowed it
    assert all(isinstance(g, tuple) and len(g) == 2 for g in got)
    if lsc.HEADER[:1] not in noise:
        assert (lsc.MULT_SERVO_POS_READ, params) in got


def test_arm_settings_from_toml_lists():
    arm = ArmSettings(joints=["a", "b"], servo_ids=[1, 2], centre_pulse=[1500, 1500],
                      pulse_per_rad=[600.0, -600.0], limits=[["a", -1, 1], ["b", -1, 1]])
    assert arm.joints == ("a", "b") and arm.limits == (("a", -1, 1), ("b", -1, 1))
    assert [j.pulse(1.0) for j in joint_maps(arm)] == [2100, 900]
