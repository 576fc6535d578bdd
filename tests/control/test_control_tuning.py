"""Automatic PID tuning under actuator saturation."""

from __future__ import annotations

import numpy as np
import pytest

from teachbot.control.servo import servo_plant, step_metrics
from teachbot.control.tuning import simulate_step, tune_pid


def test_tuner_meets_the_overshoot_and_settling_goals():
    result = tune_pid(servo_plant(), dt=0.001, output_limits=(-10, 10), maxiter=4, seed=0)
    assert result.metrics.overshoot <= 2.0
    assert result.metrics.settling_time <= 0.08
    # The reported metrics are those of an independent, longer simulation of the same loop.
    t, y, u = simulate_step(result.gains, servo_plant(), dt=0.001, duration=3.0,
                            output_limits=(-10, 10))
    assert step_metrics(t, y).settling_time == pytest.approx(result.metrics.settling_time)
    assert np.abs(u).max() <= 10.0
    assert abs(y[-1] - 1.0) < 0.02


def test_tight_actuator_limit_makes_the_goal_unreachable_and_says_so():
    # With |u| <= 0.5 the servo's top speed is 4 units/s: a unit step takes >= 0.25 s.
    result = tune_pid(servo_plant(), dt=0.01, output_limits=(-0.5, 0.5), maxiter=3, seed=0)
    assert result.metrics.settling_time > 0.08


def test_tuner_rejects_bad_arguments():
    with pytest.raises(ValueError, match="bracket 0"):
        tune_pid(servo_plant(), output_limits=(0, 10))
    with pytest.raises(ValueError, match="bounds"):
        tune_pid(servo_plant(), bounds=((1, 0.5), (1, 2), (1, 2)))


def test_load_aware_tuning_adds_integral_action_and_recovers():
    from teachbot.control.tuning import load_recovery

    plain = tune_pid(servo_plant(), dt=0.01, maxiter=4, seed=0)
    loaded = tune_pid(servo_plant(), dt=0.01, maxiter=4, seed=0, load_step=-2.0)
    assert loaded.ki > 10 * plain.ki
    assert loaded.metrics.overshoot <= 2.0 and loaded.metrics.settling_time <= 0.08
    plain_peak, plain_recovery = load_recovery(plain.gains, servo_plant(), dt=0.01,
                                               load_step=-2.0)
    assert plain_recovery == float("inf")  # P-D keeps an offset of 2 / Kp > 2 %
    assert plain_peak == pytest.approx(2.0 / plain.kp, rel=0.05)
    assert loaded.load_peak_error < plain_peak
