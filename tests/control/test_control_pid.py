"""Discrete PID (seed 001 eq. 8 and 10), with simple-pid's own test cases ported as a peer check."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from simple_pid import PID

from teachbot.control.pid import (
    IncrementalPID,
    PositionalPID,
    from_per_sample,
    from_standard_form,
    to_per_sample,
)
from teachbot.control.servo import SEED_GAINS, servo_plant, simulate_loop

FORMS = [PositionalPID, IncrementalPID]


# --- simple-pid's tests/test_pid.py, ported to explicit dt and update(setpoint, y) ----------


@pytest.mark.parametrize("cls", FORMS)
def test_simple_pid_zero(cls):
    assert cls(1, 1, 1, dt=0.01).update(0, 0) == 0


@pytest.mark.parametrize("cls", FORMS)
def test_simple_pid_p(cls):
    pid = cls(1, 0, 0, dt=0.01)
    assert pid.update(10, 0) == 10
    assert pid.update(10, 5) == 5
    assert pid.update(10, -5) == 15


@pytest.mark.parametrize("cls", FORMS)
def test_simple_pid_p_negative_setpoint(cls):
    pid = cls(1, 0, 0, dt=0.01)
    assert pid.update(-10, 0) == -10
    assert pid.update(-10, 5) == -15
    assert pid.update(-10, -5) == -5
    assert pid.update(-10, -15) == 5


@pytest.mark.parametrize("cls", FORMS)
@pytest.mark.parametrize("setpoint", [10, -10])
def test_simple_pid_i(cls, setpoint):
    pid = cls(0, 10, 0, dt=0.1)
    assert round(pid.update(setpoint, 0)) == setpoint
    assert round(pid.update(setpoint, 0)) == 2 * setpoint


@pytest.mark.parametrize("cls", FORMS)
def test_simple_pid_d(cls):
    pid = cls(0, 0, 0.1, dt=0.1, derivative_on_measurement=True)
    # No derivative from an unknown past input.
    assert pid.update(10, 0) == 0
    assert pid.update(10, 0) == 0
    assert pid.update(10, 0) == 0
    assert round(pid.update(10, 5)) == -5
    assert round(pid.update(10, 15)) == -10


def test_simple_pid_d_negative_setpoint():
    pid = PositionalPID(0, 0, 0.1, dt=0.1, derivative_on_measurement=True)
    assert pid.update(-10, 0) == 0
    assert pid.update(-10, 0) == 0
    assert round(pid.update(-10, 5)) == -5
    assert round(pid.update(-10, -5)) == 10
    assert round(pid.update(-10, -15)) == 10


@pytest.mark.parametrize("cls", FORMS)
def test_simple_pid_desired_state(cls):
    assert cls(10, 5, 2, dt=0.01).update(10, 10) == 0


@pytest.mark.parametrize("cls", FORMS)
def test_simple_pid_output_limits(cls):
    pid = cls(100, 20, 40, dt=0.1, output_limits=(0, 100))
    assert 0 <= pid.update(10, 0) <= 100
    assert 0 <= pid.update(10, -100) <= 100


def test_simple_pid_separate_components():
    pid = PositionalPID(1, 0, 1, dt=0.1, derivative_on_measurement=True)
    assert pid.update(10, 0) == 10
    assert pid.components == (10, 0, 0)
    assert round(pid.update(10, 5)) == -45
    assert tuple(round(term) for term in pid.components) == (5, 0, -50)


@pytest.mark.parametrize("cls", FORMS)
@pytest.mark.parametrize("on_measurement", [True, False])
def test_simple_pid_converge_system(cls, on_measurement):
    # simple-pid: PID(1, 0.8, 0.04, setpoint=5, output_limits=(-5, 5)), stime.tick() = 1 s steps.
    pid = cls(1, 0.8, 0.04, dt=1.0, output_limits=(-5, 5),
              derivative_on_measurement=on_measurement)
    if cls is PositionalPID:
        pid = PositionalPID(1, 0.8, 0.04, dt=1.0, output_limits=(-5, 5), anti_windup="clamp",
                            derivative_on_measurement=on_measurement)
    pv = 0.0
    for _ in range(5):
        c = pid.update(5, pv)
        pv = pv + c * 1.0 - 1.0
    assert abs(pv - 5) < 0.1


@pytest.mark.parametrize("cls", FORMS)
def test_simple_pid_starting_output(cls):
    # simple-pid: PID(1, 0, 0, setpoint=10, starting_output=25); pid(10) == 25.
    pid = cls(1, 0, 0, dt=0.01, starting_output=25)
    assert pid.update(10, 10) == 25


@settings(max_examples=30, deadline=None)
@given(u0=st.floats(-5, 5), errors=st.lists(st.floats(-2, 2), min_size=1, max_size=20))
def test_both_forms_agree_with_a_starting_output(u0, errors):
    a = PositionalPID(2.0, 3.0, 0.01, dt=0.01, starting_output=u0)
    b = IncrementalPID(2.0, 3.0, 0.01, dt=0.01, starting_output=u0)
    for e in errors:
        assert a.update(e, 0.0) == pytest.approx(b.update(e, 0.0), abs=1e-9)


def test_standard_form_of_eq7():
    assert from_standard_form(2.0, 0.5, 0.1) == pytest.approx((2.0, 4.0, 0.2))
    assert from_standard_form(2.0, float("inf"), 0.0) == (2.0, 0.0, 0.0)
    with pytest.raises(ValueError, match="Ti"):
        from_standard_form(1.0, 0.0, 0.1)


def test_clamp_limits_with_none():
    assert PositionalPID(1, 0, 0, dt=1, output_limits=(0, None)).update(0, 100) == 0
    assert PositionalPID(1, 0, 0, dt=1, output_limits=(None, 0)).update(100, 0) == 0
    assert PositionalPID(1, 0, 0, dt=1, output_limits=(None, None)).update(-100, 0) == -100


# --- peer check: the same loop run by simple-pid and by ours ---------------------------------


def test_trajectory_equals_simple_pid_on_servo_loop():
    dt = 0.001
    kp, ki, kd = 5.8, 41.0, 0.005
    ours = PositionalPID(kp, ki, kd, dt=dt, output_limits=(-3, 3), anti_windup="clamp",
                         derivative_on_measurement=True)
    theirs = PID(kp, ki, kd, setpoint=1.0, sample_time=None, output_limits=(-3, 3))

    class SimplePidAdapter:
        def __init__(self):
            self.dt = dt

        def update(self, setpoint, y):
            return theirs(y, dt=dt)

    _, y_ours, u_ours = simulate_loop(ours, servo_plant(), n_steps=400)
    _, y_theirs, u_theirs = simulate_loop(SimplePidAdapter(), servo_plant(), n_steps=400)
    np.testing.assert_allclose(u_ours, u_theirs, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(y_ours, y_theirs, rtol=1e-9, atol=1e-12)
    assert np.abs(u_ours).max() == 3  # the test exercised saturation


# --- our own properties -----------------------------------------------------------------------


@settings(max_examples=50, deadline=None)
@given(
    kp=st.floats(0, 20), ki=st.floats(0, 50), kd=st.floats(0, 0.1),
    dt=st.sampled_from([0.001, 0.01, 0.1]),
    tau=st.sampled_from([0.0, 0.002, 0.05]),
    on_measurement=st.booleans(),
    errors=st.lists(st.tuples(st.floats(-5, 5), st.floats(-5, 5)), min_size=1, max_size=40),
)
def test_positional_and_incremental_give_the_same_trajectory(
    kp, ki, kd, dt, tau, on_measurement, errors
):
    options = dict(dt=dt, derivative_filter_tau=tau, derivative_on_measurement=on_measurement)
    a = PositionalPID(kp, ki, kd, **options)
    b = IncrementalPID(kp, ki, kd, **options)
    for sp, y in errors:
        ua, ub = a.update(sp, y), b.update(sp, y)
        assert math.isclose(ua, ub, rel_tol=1e-9, abs_tol=1e-6 * (1 + abs(ua)))


def test_incremental_form_is_seed_eq10():
    kp, ki, kd = SEED_GAINS  # per-sample coefficients as printed in the seed
    dt = 0.01
    pid = IncrementalPID(*from_per_sample(kp, ki, kd, dt=dt), dt=dt)
    e = [1.0, 0.7, 0.2, -0.1, 0.05]
    u_prev, history = 0.0, [0.0, 0.0]
    for ek in e:
        du = kp * (ek - history[-1]) + ki * ek + kd * (ek - 2 * history[-1] + history[-2])
        u_prev += du
        assert pid.update(ek, 0.0) == pytest.approx(u_prev, rel=1e-12)
        history.append(ek)


def test_positional_same_loop_as_incremental_on_servo():
    gains = from_per_sample(*SEED_GAINS, dt=0.001)
    _, y_pos, _ = simulate_loop(PositionalPID(*gains, dt=0.001), servo_plant(), n_steps=500)
    _, y_inc, _ = simulate_loop(IncrementalPID(*gains, dt=0.001), servo_plant(), n_steps=500)
    np.testing.assert_allclose(y_pos, y_inc, atol=1e-9)


def test_per_sample_conversion_round_trips():
    assert to_per_sample(*from_per_sample(5.8, 0.041, 4.98, dt=0.01), dt=0.01) == pytest.approx(
        (5.8, 0.041, 4.98)
    )


@pytest.mark.parametrize("anti_windup", ["conditional", "clamp"])
def test_anti_windup_limits_overshoot_after_long_saturation(anti_windup):
    gains = (20.0, 200.0, 0.0)
    limits = (-2.0, 2.0)
    windup = PositionalPID(*gains, dt=0.001, output_limits=limits, anti_windup="none")
    guarded = PositionalPID(*gains, dt=0.001, output_limits=limits, anti_windup=anti_windup)
    _, y_windup, _ = simulate_loop(windup, servo_plant(), n_steps=3000)
    _, y_guarded, _ = simulate_loop(guarded, servo_plant(), n_steps=3000)
    assert y_guarded.max() < y_windup.max()


def test_derivative_on_measurement_removes_setpoint_kick():
    on_error = PositionalPID(0, 0, 1.0, dt=0.01)
    on_meas = PositionalPID(0, 0, 1.0, dt=0.01, derivative_on_measurement=True)
    on_error.update(0, 0)
    on_meas.update(0, 0)
    assert on_error.update(1, 0) == pytest.approx(100.0)
    assert on_meas.update(1, 0) == 0.0


def test_derivative_filter_smooths_a_step():
    raw = PositionalPID(0, 0, 1.0, dt=0.01)
    filtered = PositionalPID(0, 0, 1.0, dt=0.01, derivative_filter_tau=0.05)
    assert abs(filtered.update(1, 0)) < abs(raw.update(1, 0))
    # The filtered term decays instead of dropping to zero at once.
    assert filtered.update(1, 0) > 0 == raw.update(1, 0)


@pytest.mark.parametrize("cls", FORMS)
def test_reset_forgets_history(cls):
    pid = cls(1.0, 5.0, 0.1, dt=0.01)
    first = pid.update(1.0, 0.0)
    pid.update(1.0, 0.3)
    pid.reset()
    assert pid.update(1.0, 0.0) == first


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        (dict(dt=0), "dt"),
        (dict(dt=0.01, output_limits=(1, -1)), "lower bound"),
        (dict(dt=0.01, output_limits=5), "pair"),
        (dict(dt=0.01, derivative_filter_tau=-1), "derivative_filter_tau"),
    ],
)
def test_bad_options_raise(kwargs, message):
    with pytest.raises(ValueError, match=message):
        PositionalPID(1, 0, 0, **kwargs)


def test_bad_gain_and_inputs_raise():
    with pytest.raises(ValueError, match="kp"):
        IncrementalPID(float("nan"), 0, 0, dt=0.01)
    with pytest.raises(ValueError, match="anti_windup"):
        PositionalPID(1, 0, 0, dt=0.01, anti_windup="bogus")
    with pytest.raises(ValueError, match="finite"):
        PositionalPID(1, 0, 0, dt=0.01).update(float("inf"), 0)


@settings(max_examples=30, deadline=None)
@given(b=st.floats(0, 1), steps=st.lists(st.tuples(st.floats(-2, 2), st.floats(-2, 2)),
                                        min_size=1, max_size=20))
def test_both_forms_agree_with_a_setpoint_weight(b, steps):
    a = PositionalPID(2.0, 3.0, 0.01, dt=0.01, setpoint_weight=b)
    c = IncrementalPID(2.0, 3.0, 0.01, dt=0.01, setpoint_weight=b)
    for sp, y in steps:
        assert a.update(sp, y) == pytest.approx(c.update(sp, y), abs=1e-9)


def test_setpoint_weight_softens_steps_but_not_load_rejection():
    gains = (15.0, 400.0, 0.15)
    step = {}
    load = {}
    for b in (1.0, 0.1):
        _, y, _ = simulate_loop(PositionalPID(*gains, dt=0.01, setpoint_weight=b,
                                              derivative_on_measurement=True),
                                servo_plant(), n_steps=200)
        step[b] = y.max()
        # A load after the step has settled (2 s): the weight only scales the set point.
        disturbance = np.where(np.arange(400) >= 200, -2.0, 0.0)
        _, y_load, _ = simulate_loop(
            PositionalPID(*gains, dt=0.01, setpoint_weight=b, derivative_on_measurement=True),
            servo_plant(), n_steps=400, input_disturbance=disturbance)
        load[b] = y_load[200:]
    assert step[0.1] < step[1.0] - 0.1
    np.testing.assert_allclose(load[0.1], load[1.0], atol=1e-6)
    assert np.abs(1 - load[1.0]).max() > 0.05  # the load did disturb the loop
    with pytest.raises(ValueError, match="setpoint_weight"):
        PositionalPID(1, 0, 0, dt=0.01, setpoint_weight=1.5)
