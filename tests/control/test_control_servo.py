"""Servo plant, discretisation and step metrics (seed 001 eq. 26, §V.A)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import control as ct
from teachbot.control.pid import IncrementalPID, PositionalPID, from_per_sample
from teachbot.control.servo import (
    SEED_GAINS,
    closed_loop,
    discrete_pid_tf,
    discretise,
    long_time_grid,
    pid_tf,
    servo_open_loop_response,
    servo_plant,
    simulate_loop,
    step_metrics,
    step_response_continuous,
    step_response_discrete,
)


def test_plant_is_seed_eq26():
    plant = servo_plant()
    num, den = (np.asarray(v).ravel() for v in ct.tfdata(plant))
    np.testing.assert_allclose(num, [400.0])
    np.testing.assert_allclose(den, [1.0, 50.0, 0.0])
    # Velocity gain 400/50 = 8 and one pole at the origin.
    assert np.sort(plant.poles().real).tolist() == pytest.approx([-50.0, 0.0])


def test_seed_gains_have_slow_closed_loop_pole():
    loop = closed_loop(pid_tf(*SEED_GAINS), servo_plant())
    slow = max(loop.poles().real)
    assert -0.0075 < slow < -0.0067


def test_continuous_step_response_matches_python_control_on_uniform_grid():
    loop = closed_loop(pid_tf(10.0, 5.0, 0.05), servo_plant())
    t = np.linspace(0, 0.5, 2001)
    ours = step_response_continuous(loop, t)
    reference = np.asarray(ct.step_response(loop, t).outputs).ravel()
    np.testing.assert_allclose(ours, reference, atol=1e-6)


def test_step_metrics_agree_with_python_control_step_info():
    loop = closed_loop(pid_tf(*SEED_GAINS), servo_plant())
    t = long_time_grid()
    ours = step_metrics(t, step_response_continuous(loop, t))
    info = ct.step_info(loop, T=np.linspace(0, 400, 400_001))
    assert ours.settling_time == pytest.approx(info["SettlingTime"], abs=2e-3)
    assert ours.overshoot == pytest.approx(info["Overshoot"], abs=1e-3)
    assert ours.rise_time == pytest.approx(info["RiseTime"], abs=1.5e-3)


def test_step_metrics_of_second_order_system_match_theory():
    zeta, wn = 0.5, 10.0
    sys = ct.tf([wn**2], [1, 2 * zeta * wn, wn**2])
    t = np.linspace(0, 5, 50001)
    m = step_metrics(t, step_response_continuous(sys, t))
    expected_overshoot = 100 * np.exp(-zeta * np.pi / np.sqrt(1 - zeta**2))
    assert m.overshoot == pytest.approx(expected_overshoot, rel=1e-3)
    assert m.peak_time == pytest.approx(np.pi / (wn * np.sqrt(1 - zeta**2)), abs=1e-3)


def test_step_metrics_rejects_bad_input():
    with pytest.raises(ValueError, match="same length"):
        step_metrics([0, 1, 2], [0, 1])
    with pytest.raises(ValueError, match="increasing"):
        step_metrics([0, 0, 1], [0, 1, 1])
    with pytest.raises(ValueError, match="final value"):
        step_metrics([0, 1], [0, 0], final_value=0)


def test_never_settled_response_has_infinite_settling_time():
    t = np.linspace(0, 1, 101)
    assert step_metrics(t, 0.5 * t).settling_time == np.inf


@pytest.mark.parametrize("dt", [0.001, 0.01])
def test_simulated_pid_loop_equals_z_domain_closed_loop(dt):
    gains = from_per_sample(*SEED_GAINS, dt=dt)
    loop = closed_loop(discrete_pid_tf(*gains, dt=dt), discretise(servo_plant(), dt=dt))
    n = int(0.5 / dt)
    _, y_tf = step_response_discrete(loop, n)
    for cls in (PositionalPID, IncrementalPID):
        _, y_sim, _ = simulate_loop(cls(*gains, dt=dt), servo_plant(), n_steps=n)
        np.testing.assert_allclose(y_sim, y_tf, atol=1e-9)


def test_seed_gains_in_continuous_units_diverge_at_10ms():
    # Kd = 4.98 s read as continuous gives 498 per sample at 10 ms: the loop diverges.
    loop = closed_loop(discrete_pid_tf(*SEED_GAINS, dt=0.01), discretise(servo_plant(), dt=0.01))
    assert np.max(np.abs(loop.poles())) > 1.0


def test_bad_arguments_raise_clear_errors():
    with pytest.raises(ValueError, match="positive"):
        servo_plant(gain=-1)
    with pytest.raises(ValueError, match="dt"):
        discretise(servo_plant(), dt=0)
    with pytest.raises(ValueError, match="stable"):
        step_response_continuous(servo_plant(), [0.0, 1.0])
    with pytest.raises(ValueError, match="n_steps"):
        simulate_loop(PositionalPID(1, 0, 0, dt=0.01), servo_plant(), n_steps=0)


def test_loop_starts_at_rest_at_the_initial_output():
    pid = PositionalPID(5.0, 0.0, 0.0, dt=0.01)
    _, y, u = simulate_loop(pid, servo_plant(), n_steps=50, setpoint=0.7, initial_output=0.7)
    np.testing.assert_allclose(y, 0.7, atol=1e-12)
    np.testing.assert_allclose(u, 0.0, atol=1e-12)


def test_load_disturbance_needs_integral_action():
    load = np.full(3000, -1.0)
    _, y_p, _ = simulate_loop(PositionalPID(5.0, 0.0, 0.05, dt=0.001), servo_plant(),
                              n_steps=3000, input_disturbance=load)
    _, y_pi, _ = simulate_loop(PositionalPID(5.0, 20.0, 0.05, dt=0.001), servo_plant(),
                               n_steps=3000, input_disturbance=load)
    # P-D alone keeps an offset of load / Kp = 0.2; the integral removes it.
    assert y_p[-1] == pytest.approx(0.8, abs=1e-3)
    assert abs(y_pi[-1] - 1.0) < 0.01
    with pytest.raises(ValueError, match="input_disturbance"):
        simulate_loop(PositionalPID(1, 0, 0, dt=0.01), servo_plant(), n_steps=3,
                      input_disturbance=[0.0])


@settings(max_examples=50, deadline=None)
@given(values=st.lists(st.floats(-1e3, 1e3), min_size=2, max_size=200),
       band=st.floats(0.001, 0.5))
def test_step_metrics_never_crash_on_finite_responses(values, band):
    t = np.arange(len(values), dtype=float) * 0.01
    m = step_metrics(t, values, settling_band=band)
    assert m.overshoot >= 0
    assert m.settling_time == np.inf or 0 <= m.settling_time <= t[-1]


def test_open_loop_response_matches_python_control():
    t = np.linspace(0, 0.2, 2001)
    position, velocity = servo_open_loop_response(t, u=0.5)
    reference = ct.forced_response(servo_plant(), t, np.full(t.shape, 0.5))
    np.testing.assert_allclose(position, np.asarray(reference.outputs).ravel(), atol=1e-6)
    assert velocity[-1] == pytest.approx(4.0, rel=1e-3)  # 400/50 * 0.5
    np.testing.assert_allclose(np.gradient(position, t)[1:], velocity[1:], atol=5e-3)
