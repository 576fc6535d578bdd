"""The servo plant of seed 001 (eq. 26), its discretisation and step metrics.

The arm's servo is modelled, as in seed 001 §V.A, by the position transfer
function ``G(s) = 400 / (s^2 + 50 s)``: an integrator (position from velocity)
behind a first-order velocity lag of time constant 20 ms and gain 8.

Closed loops built from the seed's gains ``Kp=5.8, Ki=0.041, Kd=4.98`` in
continuous time have a slow pole near ``s = -0.007`` (almost cancelled by a
zero), so step metrics need time vectors that run for hundreds of seconds:
:func:`step_response_continuous` evaluates the response on any (non-uniform)
time grid for that reason.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

import control as ct

SEED_PLANT_NUM: tuple[float, ...] = (400.0,)
SEED_PLANT_DEN: tuple[float, ...] = (1.0, 50.0, 0.0)
SEED_GAINS: tuple[float, float, float] = (5.8, 0.041, 4.98)
"""Seed 001 §V.A gains (Kp, Ki, Kd)."""

__all__ = [
    "SEED_GAINS",
    "StepMetrics",
    "closed_loop",
    "discrete_pid_tf",
    "discretise",
    "long_time_grid",
    "pid_tf",
    "servo_open_loop_response",
    "servo_plant",
    "simulate_loop",
    "step_metrics",
    "step_response_continuous",
    "step_response_discrete",
]


def servo_plant(*, gain: float = 400.0, pole: float = 50.0) -> ct.TransferFunction:
    """Return the servo plant ``gain / (s^2 + pole s)`` (seed 001 eq. 26 by default).

    Parameters
    ----------
    gain : float, keyword-only
        Numerator gain (400 in the seed).
    pole : float, keyword-only
        The velocity-lag pole (50 rad/s in the seed); must be positive.
    """
    if not (np.isfinite(gain) and gain > 0):
        raise ValueError(f"plant gain must be a positive finite number, got {gain!r}")
    if not (np.isfinite(pole) and pole > 0):
        raise ValueError(f"plant pole must be a positive finite number, got {pole!r}")
    return ct.tf([gain], [1.0, pole, 0.0])


def servo_open_loop_response(
    t: ArrayLike, *, u: float = 1.0, gain: float = 400.0, pole: float = 50.0
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Position and velocity of the plant ``gain / (s^2 + pole s)`` under a constant input.

    Exact: ``v(t) = (gain/pole) u (1 - e^{-pole t})`` and
    ``y(t) = (gain/pole) u (t - (1 - e^{-pole t}) / pole)``, from rest at 0.
    A simulated joint driven by a constant actuator signal should follow
    these (the simulator matches its actuators to them).
    """
    servo_plant(gain=gain, pole=pole)  # validates
    t = np.asarray(t, dtype=float)
    if np.any(t < 0) or not np.all(np.isfinite(t)):
        raise ValueError("t must be finite and >= 0")
    k = gain / pole
    decay = np.exp(-pole * t)
    return k * u * (t - (1.0 - decay) / pole), k * u * (1.0 - decay)


def discretise(
    plant: ct.TransferFunction, *, dt: float, method: str = "zoh"
) -> ct.TransferFunction:
    """Sample ``plant`` with period ``dt`` (zero-order hold by default).

    The zero-order hold matches a controller that holds its output between
    samples, which is what :mod:`teachbot.control.pid` does.
    """
    _check_dt(dt)
    return ct.sample_system(plant, dt, method=method)


def pid_tf(kp: float, ki: float, kd: float) -> ct.TransferFunction:
    """Ideal continuous PID ``Kp + Ki/s + Kd s`` as a transfer function."""
    return ct.tf([kd, kp, ki], [1.0, 0.0])


def discrete_pid_tf(kp: float, ki: float, kd: float, *, dt: float) -> ct.TransferFunction:
    """The z-domain transfer function of :class:`~teachbot.control.pid.PositionalPID`.

    ``u_k = Kp e_k + Ki dt sum(e_0..e_k) + Kd/dt (e_k - e_{k-1})`` gives
    ``C(z) = Kp + Ki dt z/(z-1) + (Kd/dt)(z-1)/z`` (gains in continuous units;
    seed 001 eq. 8 with ``Ki_seed = Ki dt`` and ``Kd_seed = Kd/dt``).
    """
    _check_dt(dt)
    ki_s, kd_s = ki * dt, kd / dt
    # Common denominator z (z - 1).
    num = np.polyadd(
        np.polyadd(kp * np.array([1.0, -1.0, 0.0]), ki_s * np.array([1.0, 0.0, 0.0])),
        kd_s * np.array([1.0, -2.0, 1.0]),
    )
    return ct.tf(num, [1.0, -1.0, 0.0], dt)


def closed_loop(controller: ct.TransferFunction, plant: ct.TransferFunction) -> ct.TransferFunction:
    """Unity-feedback loop from reference to output, ``C G / (1 + C G)``."""
    return ct.feedback(controller * plant, 1)


@dataclass(frozen=True)
class StepMetrics:
    """Metrics of a unit step response (times in seconds, overshoot in percent)."""

    rise_time: float
    """10 % to 90 % of the final value."""
    overshoot: float
    """Peak above the final value, percent of the final value (0 if none)."""
    settling_time: float
    """Last time the response is outside the settling band (``inf`` if never inside)."""
    peak: float
    peak_time: float
    final_value: float

    def as_dict(self) -> dict[str, float]:
        return {
            "rise_time": self.rise_time,
            "overshoot": self.overshoot,
            "settling_time": self.settling_time,
            "peak": self.peak,
            "peak_time": self.peak_time,
            "final_value": self.final_value,
        }


def step_metrics(
    t: ArrayLike,
    y: ArrayLike,
    *,
    final_value: float | None = 1.0,
    settling_band: float = 0.02,
    rise_limits: tuple[float, float] = (0.1, 0.9),
) -> StepMetrics:
    """Rise time, overshoot and settling time of a step response.

    Parameters
    ----------
    t, y : array_like, 1-D, same length
        Times (increasing, any spacing) and response values.
    final_value : float or None, keyword-only
        The value the response settles to. The default 1.0 is right for a
        unity-feedback loop with integral action; ``None`` takes ``y[-1]``
        (then ``t`` must be long enough for the slowest pole).
    settling_band : float, keyword-only
        Relative band for the settling time (0.02 = 2 %).
    rise_limits : (float, float), keyword-only
        Fractions of the final value between which the rise time is measured.

    Notes
    -----
    Times are interpolated linearly between samples, so a coarse tail grid
    does not bias the rise time of a fine head grid.
    """
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    if t.ndim != 1 or y.shape != t.shape or t.size < 2:
        raise ValueError(
            f"t and y must be 1-D arrays of the same length >= 2, "
            f"got shapes {t.shape} and {y.shape}"
        )
    if not np.all(np.isfinite(y)) or not np.all(np.diff(t) > 0):
        raise ValueError("y must be finite and t strictly increasing")
    if not 0 < settling_band < 1:
        raise ValueError(f"settling_band must be in (0, 1), got {settling_band!r}")
    lo, hi = rise_limits
    if not 0 <= lo < hi <= 1:
        raise ValueError(f"rise_limits must satisfy 0 <= lo < hi <= 1, got {rise_limits!r}")
    yf = float(y[-1]) if final_value is None else float(final_value)
    if yf == 0:
        raise ValueError("final value is 0: metrics relative to it are undefined")
    # Work on the normalised response so a negative final value works too.
    r = y / yf
    peak_index = int(np.argmax(r))
    overshoot = max(0.0, (float(r[peak_index]) - 1.0) * 100.0)

    def first_crossing(level: float) -> float:
        above = np.nonzero(r >= level)[0]
        if above.size == 0:
            return np.inf
        k = int(above[0])
        if k == 0:
            return float(t[0])
        return float(np.interp(level, [r[k - 1], r[k]], [t[k - 1], t[k]]))

    rise_time = first_crossing(hi) - first_crossing(lo)
    outside = np.nonzero(np.abs(r - 1.0) > settling_band)[0]
    if outside.size == 0:
        settling_time = float(t[0])
    elif outside[-1] == r.size - 1:
        settling_time = np.inf
    else:
        k = int(outside[-1])
        # Interpolate where |r - 1| re-enters the band between samples k and k+1.
        d_out, d_in = abs(r[k] - 1.0), abs(r[k + 1] - 1.0)
        frac = (d_out - settling_band) / (d_out - d_in) if d_out > d_in else 1.0
        settling_time = float(t[k] + frac * (t[k + 1] - t[k]))
    return StepMetrics(
        rise_time=float(rise_time),
        overshoot=overshoot,
        settling_time=settling_time,
        peak=float(y[peak_index]),
        peak_time=float(t[peak_index]),
        final_value=yf,
    )


def long_time_grid(
    *,
    fine_until: float = 1.0,
    fine_dt: float = 1e-4,
    until: float = 2000.0,
    coarse_points: int = 4000,
) -> NDArray[np.float64]:
    """A time grid fine at the start (for rise and overshoot) and long (for slow poles)."""
    head = np.arange(0.0, fine_until, fine_dt)
    tail = np.geomspace(fine_until, until, coarse_points)
    return np.concatenate([head, tail])


def step_response_continuous(sys: ct.TransferFunction, t: ArrayLike) -> NDArray[np.float64]:
    """Unit step response of a stable continuous system at arbitrary times ``t``.

    Uses the eigen-decomposition of the state matrix, ``y(t) = D + C V
    diag((e^{λt} - 1)/λ) V^{-1} B``, which is exact for any spacing of ``t``
    (python-control's simulator needs equal spacing, which for a pole near
    -0.007 means millions of points).
    """
    if sys.dt not in (0, None):
        raise ValueError(f"expected a continuous-time system, got dt={sys.dt!r}")
    t = np.asarray(t, dtype=float)
    ss = ct.ss(sys)
    a, b, c, d = (np.asarray(m, dtype=float) for m in (ss.A, ss.B, ss.C, ss.D))
    if a.size == 0:
        return np.full(t.shape, float(d[0, 0]))
    lam, v = np.linalg.eig(a)
    if np.any(lam.real >= 0):
        raise ValueError(
            f"system is not asymptotically stable (poles {lam}); its step response diverges"
        )
    w = np.linalg.solve(v, b[:, 0].astype(complex))
    cv = c[0].astype(complex) @ v
    factor = (np.exp(np.outer(t, lam)) - 1.0) / lam
    return cast("NDArray[np.float64]", (factor @ (cv * w)).real + float(d[0, 0]))


def step_response_discrete(
    sys: ct.TransferFunction, n_steps: int
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Unit step response of a discrete system over ``n_steps`` samples: ``(t, y)``."""
    if not sys.dt:
        raise ValueError("expected a discrete-time system")
    t = np.arange(n_steps) * float(sys.dt)
    response = ct.step_response(sys, t)
    return cast("NDArray[np.float64]", t), np.asarray(response.outputs, dtype=float).reshape(-1)


class Controller(Protocol):
    """Anything with ``update(setpoint, measurement) -> float`` (the PIDs of this package)."""

    def update(self, setpoint: float, measurement: float) -> float: ...


def simulate_loop(
    controller: Controller,
    plant: ct.TransferFunction,
    *,
    n_steps: int,
    setpoint: float = 1.0,
    initial_output: float = 0.0,
    input_disturbance: ArrayLike | None = None,
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Run ``controller`` against a sampled ``plant`` for ``n_steps`` samples.

    The plant is discretised with a zero-order hold at the controller's own
    ``dt`` (it must have one), so this is the loop a servo sees when its
    controller holds each output for one sample. ``initial_output`` starts
    the plant at rest at that output; ``input_disturbance`` (one value per
    sample) is added to the controller output before the plant, like a load
    torque on the servo.

    Returns
    -------
    t, y, u : ndarray
        Sample times, plant outputs (measured before each update) and outputs.
    """
    dt_attr = getattr(controller, "dt", None)
    _check_dt(dt_attr)
    dt = cast(float, dt_attr)  # _check_dt raised unless it is a positive number
    if isinstance(n_steps, bool) or not isinstance(n_steps, int | np.integer) or n_steps < 1:
        raise ValueError(f"n_steps must be a positive integer, got {n_steps!r}")
    plant_d = plant if plant.dt else discretise(plant, dt=dt)
    if not np.isclose(float(plant_d.dt), dt):
        raise ValueError(f"plant sampled at {plant_d.dt} s but controller runs at {dt} s")
    a, b, c, d = _ss_matrices(plant_d)
    if abs(d) > 0:
        raise ValueError("plant must be strictly proper for a sampled loop (no feedthrough)")
    if input_disturbance is None:
        disturbance = np.zeros(n_steps)
    else:
        disturbance = np.asarray(input_disturbance, dtype=float)
        if disturbance.shape != (n_steps,) or not np.all(np.isfinite(disturbance)):
            raise ValueError(f"input_disturbance must be {n_steps} finite values, got shape "
                             f"{disturbance.shape}")
    x = np.zeros(a.shape[0])
    if initial_output:
        # Start at rest at the given output: for a type-1 plant an integrator
        # state carries it; find the state with C x = y0 and A x = x.
        null = np.linalg.svd(a - np.eye(a.shape[0]))[2][-1]
        x = null * (initial_output / float(c @ null))
    y_out = np.empty(n_steps)
    u_out = np.empty(n_steps)
    for k in range(n_steps):
        y = float(c @ x)
        u = controller.update(setpoint, y)
        x = a @ x + b * (u + disturbance[k])
        y_out[k] = y
        u_out[k] = u
    return cast("NDArray[np.float64]", np.arange(n_steps) * dt), y_out, u_out


def _ss_matrices(sys: ct.TransferFunction) -> tuple[
    NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], float
]:
    ss = ct.ss(sys)
    return (
        np.asarray(ss.A, dtype=float),
        np.asarray(ss.B, dtype=float)[:, 0],
        np.asarray(ss.C, dtype=float)[0],
        float(np.asarray(ss.D)[0, 0]),
    )


def _check_dt(dt: object) -> None:
    if not (isinstance(dt, int | float) and np.isfinite(dt) and dt > 0):
        raise ValueError(f"dt must be a positive number of seconds, got {dt!r}")
