"""The joint servo loop (pure): one PID per joint, the tuner's gains."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from teachbot.control.pid import IncrementalPID, PositionalPID
from teachbot.control.servo_loop import (
    TUNED_INCREMENTAL_GAINS,
    TUNED_SERVO_GAINS,
    JointServoLoop,
    ServoLoopConfig,
    retune,
)


@pytest.mark.parametrize("form, gains", [("positional", TUNED_SERVO_GAINS),
                                         ("incremental", TUNED_INCREMENTAL_GAINS)])
def test_the_stored_gains_are_what_the_tuner_finds(form, gains):
    assert retune(form=form) == pytest.approx(gains, rel=1e-6)
    assert ServoLoopConfig.tuned(form).make_pid().kp == gains[0]


def test_each_joint_runs_its_own_pid_of_the_chosen_form():
    for form, cls in (("positional", PositionalPID), ("incremental", IncrementalPID)):
        loop = JointServoLoop(("a", "b"), ServoLoopConfig(form=form))
        reference = ServoLoopConfig(form=form).make_pid()
        assert isinstance(reference, cls)
        loop.setpoints[:] = (0.01, 0.0)
        for y in (0.0, 0.002, 0.004):
            u = loop.update([y, 0.0])
            assert u[0] == pytest.approx(reference.update(0.01, y))
            assert u[1] == 0.0


def test_output_is_clamped_and_reset_forgets_one_joint():
    loop = JointServoLoop(("a", "b"))
    loop.setpoints[:] = (1.0, -1.0)
    u = loop.update([0.0, 0.0]).copy()
    assert u.tolist() == [10.0, -10.0]
    loop.reset("a")
    assert loop.output[0] == 0.0 and loop.output[1] == -10.0
    with pytest.raises(ValueError, match="unknown joint"):
        loop.index("c")
    with pytest.raises(ValueError, match="positions"):
        loop.update([0.0])


@settings(max_examples=50, deadline=None)
@given(st.lists(st.floats(-1e6, 1e6), min_size=3, max_size=3),
       st.lists(st.floats(-1e6, 1e6), min_size=3, max_size=3))
def test_any_finite_input_gives_a_bounded_output(setpoints, positions):
    loop = JointServoLoop(("a", "b", "c"), ServoLoopConfig(form="incremental"))
    loop.setpoints[:] = setpoints
    u = loop.update(positions)
    assert np.all(np.abs(u) <= 10.0)
