"""Automatic PID tuning: minimise ITAE of a step under actuator saturation.

The loop tuned is the one the robot runs: :class:`~teachbot.control.pid.PositionalPID`
(derivative on measurement, conditional anti-windup, output limits) at sample
time ``dt`` against the zero-order-hold sampled plant. The cost is the
integral of time-weighted absolute error (ITAE) of a unit step, plus penalties
that push overshoot and 2 % settling below the goals, so the optimum found
meets them whenever the actuator can. scipy's differential evolution searches
the gains in log space (seeded, so a tuning run is repeatable), then
Nelder-Mead polishes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy import optimize

import control as ct
from teachbot.control.pid import IncrementalPID, PositionalPID
from teachbot.control.servo import StepMetrics, discretise, simulate_loop, step_metrics

__all__ = ["TuningResult", "load_recovery", "simulate_step", "tune_pid"]


@dataclass(frozen=True)
class TuningResult:
    kp: float
    ki: float
    kd: float
    dt: float
    output_limits: tuple[float, float]
    derivative_filter_tau: float
    metrics: StepMetrics
    """Step metrics of the tuned loop over ``verify_time`` seconds."""
    itae: float
    evaluations: int
    load_step: float = 0.0
    setpoint_weight: float = 1.0
    """Set-point weight b of the P term (1 unless tuned)."""
    load_peak_error: float | None = None
    """Largest |1 - y| after the load step (None without one)."""
    load_recovery_time: float | None = None
    """Seconds from the load step until y stays within 2 % again."""

    @property
    def gains(self) -> tuple[float, float, float]:
        return self.kp, self.ki, self.kd

    def as_dict(self) -> dict[str, object]:
        return {
            "kp": self.kp,
            "ki": self.ki,
            "kd": self.kd,
            "dt": self.dt,
            "output_limits": list(self.output_limits),
            "derivative_filter_tau": self.derivative_filter_tau,
            "itae": self.itae,
            "evaluations": self.evaluations,
            "load_step": self.load_step,
            "setpoint_weight": self.setpoint_weight,
            "load_peak_error": self.load_peak_error,
            "load_recovery_time": self.load_recovery_time,
            **self.metrics.as_dict(),
        }


def simulate_step(
    gains: tuple[float, float, float],
    plant: ct.TransferFunction,
    *,
    dt: float,
    duration: float,
    output_limits: tuple[float, float] = (-10.0, 10.0),
    derivative_filter_tau: float = 0.0,
    load_step: float = 0.0,
    load_time: float = 0.0,
    setpoint_weight: float = 1.0,
    form: str = "positional",
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Unit step of the saturated sampled loop the tuner optimises: ``(t, y, u)``.

    ``load_step`` (in units of the controller output) is added to the plant
    input from ``load_time`` seconds on, like a load torque on the servo.
    ``form`` is "positional" (eq. 8, conditional anti-windup) or "incremental"
    (eq. 10).
    """
    if form not in ("positional", "incremental"):
        raise ValueError(f"form must be 'positional' or 'incremental', got {form!r}")
    controller = (PositionalPID if form == "positional" else IncrementalPID)(
        *gains,
        dt=dt,
        output_limits=output_limits,
        derivative_on_measurement=True,
        derivative_filter_tau=derivative_filter_tau,
        setpoint_weight=setpoint_weight,
    )
    plant_d = plant if plant.dt else discretise(plant, dt=dt)
    n = round(duration / dt) + 1
    disturbance = np.where(np.arange(n) * dt >= load_time - 1e-12, float(load_step), 0.0)
    return simulate_loop(controller, plant_d, n_steps=n, input_disturbance=disturbance)


def load_recovery(
    gains: tuple[float, float, float],
    plant: ct.TransferFunction,
    *,
    dt: float,
    load_step: float,
    output_limits: tuple[float, float] = (-10.0, 10.0),
    load_time: float = 0.3,
    duration: float = 3.0,
    derivative_filter_tau: float = 0.0,
    setpoint_weight: float = 1.0,
    form: str = "positional",
) -> tuple[float, float]:
    """How the step-settled loop copes with a load step at ``load_time``.

    Returns the largest ``|1 - y|`` after the load and the seconds until ``y``
    stays within 2 % of 1 again (``inf`` if it never does within ``duration``,
    e.g. without integral action).
    """
    t, y, _ = simulate_step(gains, plant, dt=dt, duration=load_time + duration,
                            output_limits=output_limits,
                            derivative_filter_tau=derivative_filter_tau,
                            load_step=load_step, load_time=load_time,
                            setpoint_weight=setpoint_weight, form=form)
    after = t >= load_time - 1e-12
    peak = float(np.abs(1.0 - y[after]).max())
    recovery = step_metrics(t[after] - load_time + dt, y[after]).settling_time
    return peak, float(recovery)


def tune_pid(
    plant: ct.TransferFunction,
    *,
    dt: float = 0.001,
    output_limits: tuple[float, float] = (-10.0, 10.0),
    max_overshoot: float = 2.0,
    max_settling_time: float = 0.08,
    horizon: float = 0.3,
    verify_time: float = 3.0,
    derivative_filter_tau: float = 0.0,
    bounds: tuple[tuple[float, float], ...] = ((0.1, 100.0), (0.01, 1000.0), (1e-4, 1.0)),
    load_step: float = 0.0,
    tune_setpoint_weight: bool = False,
    maxiter: int = 60,
    seed: int = 0,
    form: str = "positional",
) -> TuningResult:
    """Tune ``(kp, ki, kd)`` for the smallest ITAE that keeps overshoot and settling in bounds.

    Parameters
    ----------
    plant : TransferFunction
        Continuous plant (sampled here with a zero-order hold at ``dt``).
    dt : float, keyword-only
        Controller sample time in seconds.
    output_limits : (float, float), keyword-only
        Actuator saturation for a unit step.
    max_overshoot : float, keyword-only
        Percent; the penalty starts at 90 % of it, to leave a margin.
    max_settling_time : float, keyword-only
        Seconds to reach the 2 % band for good; penalty starts at 90 % of it.
    horizon : float, keyword-only
        Seconds simulated per cost evaluation.
    verify_time : float, keyword-only
        Seconds of the final simulation the reported metrics come from (long,
        so a slow integral creep would show).
    bounds : three (lo, hi) pairs, keyword-only
        Search ranges of kp, ki (1/s), kd (s); searched in log space.
    load_step : float, keyword-only
        If non-zero, each evaluation also applies this step load at the plant
        input at ``t = horizon`` and adds the ITAE of the recovery (time from
        the load step) to the cost, so the integral term has work to do.
    tune_setpoint_weight : bool, keyword-only
        Also tune the set-point weight b in [0.05, 1] of the P term (a 2-DOF
        PID), which lets a strong integral term coexist with a step without
        overshoot.
    maxiter : int, keyword-only
        Differential-evolution generations.
    seed : int, keyword-only
    form : {"positional", "incremental"}, keyword-only
        The controller form tuned (seed 001 eq. 8 or eq. 10).
    """
    lo, hi = output_limits
    if not lo < 0 < hi:
        raise ValueError(f"output_limits must bracket 0 as (lo < 0 < hi), got {output_limits!r}")
    if max_overshoot < 0 or max_settling_time <= 0 or horizon <= max_settling_time:
        raise ValueError(
            "need max_overshoot >= 0, max_settling_time > 0 and "
            f"horizon > max_settling_time, got {max_overshoot!r}, "
            f"{max_settling_time!r}, {horizon!r}"
        )
    if len(bounds) != 3 or any(not 0 < b0 < b1 for b0, b1 in bounds):
        raise ValueError(f"bounds must be three (lo, hi) pairs with 0 < lo < hi, got {bounds!r}")
    plant_d = plant if plant.dt else discretise(plant, dt=dt)
    evaluations = 0

    loaded = load_step != 0.0
    duration = 2 * horizon if loaded else horizon

    def cost(log_gains: NDArray[np.float64]) -> float:
        nonlocal evaluations
        evaluations += 1
        values = np.exp(log_gains)
        gains = (float(values[0]), float(values[1]), float(values[2]))
        weight = float(values[3]) if tune_setpoint_weight else 1.0
        t, y, _ = simulate_step(gains, plant_d, dt=dt, duration=duration,
                                output_limits=output_limits,
                                derivative_filter_tau=derivative_filter_tau,
                                load_step=load_step, load_time=horizon if loaded else np.inf,
                                setpoint_weight=weight, form=form)
        if not np.all(np.isfinite(y)) or np.abs(y).max() > 1e3:
            return 1e6
        error = np.abs(1.0 - y)
        head = t < horizon
        itae = float(np.sum(t[head] * error[head]) * dt)
        if loaded:
            itae += float(np.sum((t[~head] - horizon) * error[~head]) * dt)
        m = step_metrics(t[head], y[head], final_value=1.0)
        settling = m.settling_time if np.isfinite(m.settling_time) else 10 * horizon
        # Penalties dwarf any ITAE (about 1e-3 here): the goals act as constraints.
        penalty = (max(0.0, m.overshoot - 0.9 * max_overshoot) * 1.0
                   + max(0.0, settling - 0.9 * max_settling_time) * 100.0
                   # A tail still off at the end would settle later (or never, under load).
                   + abs(1.0 - float(y[head][-1])) * 10.0 + abs(1.0 - float(y[-1])) * 10.0)
        return itae + penalty

    log_bounds = [(np.log(b0), np.log(b1)) for b0, b1 in bounds]
    if tune_setpoint_weight:
        log_bounds.append((np.log(0.05), 0.0))
    found = optimize.differential_evolution(
        cost, log_bounds, maxiter=maxiter, seed=seed, tol=1e-8, polish=False, popsize=12
    )
    polished = optimize.minimize(
        cost,
        found.x,
        method="Nelder-Mead",
        bounds=log_bounds,
        options={"xatol": 1e-4, "fatol": 1e-9, "maxiter": 400},
    )
    best = polished.x if polished.fun < found.fun else found.x
    values = np.exp(best)
    kp, ki, kd = (float(g) for g in values[:3])
    weight = float(values[3]) if tune_setpoint_weight else 1.0
    t, y, _ = simulate_step((kp, ki, kd), plant_d, dt=dt, duration=verify_time,
                            output_limits=output_limits,
                            derivative_filter_tau=derivative_filter_tau,
                            setpoint_weight=weight, form=form)
    horizon_mask = t <= horizon
    itae = float(np.sum(t[horizon_mask] * np.abs(1 - y[horizon_mask])) * dt)
    peak = recovery = None
    if loaded:
        peak, recovery = load_recovery((kp, ki, kd), plant_d, dt=dt, load_step=load_step,
                                       output_limits=output_limits, load_time=horizon,
                                       duration=verify_time,
                                       derivative_filter_tau=derivative_filter_tau,
                                       setpoint_weight=weight, form=form)
    return TuningResult(kp=kp, ki=ki, kd=kd, dt=dt, output_limits=(float(lo), float(hi)),
                        derivative_filter_tau=derivative_filter_tau,
                        metrics=step_metrics(t, y, final_value=1.0), itae=itae,
                        evaluations=evaluations, load_step=float(load_step),
                        setpoint_weight=weight,
                        load_peak_error=peak, load_recovery_time=recovery)
