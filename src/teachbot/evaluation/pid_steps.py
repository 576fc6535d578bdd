"""The rows of ``evaluate pid``: seed 001's gains under each reading of eq. 8/10
and the tuner's gains, as unit-step metrics on the servo 400/(s^2+50s)."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from teachbot.control.pid import IncrementalPID, PositionalPID, from_per_sample
from teachbot.control.servo import (
    SEED_GAINS,
    closed_loop,
    discrete_pid_tf,
    discretise,
    long_time_grid,
    pid_tf,
    servo_plant,
    simulate_loop,
    step_metrics,
    step_response_continuous,
)
from teachbot.control.tuning import load_recovery, simulate_step, tune_pid
from teachbot.evaluation.pid_plot import plot_pid
from teachbot.evaluation.pid_sim import sim_step_rows
from teachbot.evaluation.progress import Progress, Steps

if TYPE_CHECKING:
    from teachbot.evaluation.pid import PidParams

SEED_FIG7 = {"overshoot": 20.0, "settling_time": 0.2}
"""Seed 001 Fig. 7: about 20 % overshoot, settled near 0.2 s."""

Curves = dict[str, tuple[np.ndarray, np.ndarray]]


def discrete_row(name: str, gains: tuple[float, float, float], dt: float, *,
                 duration: float, limits: tuple[float | None, float | None] = (None, None)
                 ) -> tuple[dict[str, Any], tuple[np.ndarray, np.ndarray]]:
    """Step metrics of ``gains`` sampled at ``dt`` (positional form; the gap to the
    incremental form beside), or a note when the sampled loop is unstable."""
    n = round(duration / dt) + 1
    row: dict[str, Any] = {"loop": name, "dt": dt, "kp": gains[0], "ki": gains[1],
                           "kd": gains[2]}
    poles = closed_loop(discrete_pid_tf(*gains, dt=dt), discretise(servo_plant(), dt=dt)).poles()
    row["max_pole_magnitude"] = float(np.abs(poles).max())
    if row["max_pole_magnitude"] >= 1.0:
        row.update(rise_time=None, overshoot=None, settling_time=None, peak_u=None,
                   positional_vs_incremental_max_gap=None,
                   note=f"unstable: closed-loop pole |z| = {row['max_pole_magnitude']:.2f}")
        return row, (np.empty(0), np.empty(0))
    t, y_pos, u_pos = simulate_loop(PositionalPID(*gains, dt=dt, output_limits=limits),
                                    servo_plant(), n_steps=n)
    _, y_inc, _ = simulate_loop(IncrementalPID(*gains, dt=dt, output_limits=limits),
                                servo_plant(), n_steps=n)
    row["positional_vs_incremental_max_gap"] = float(np.abs(y_pos - y_inc).max())
    m = step_metrics(t, y_pos)
    row.update(m.as_dict())
    row["peak_u"] = float(np.abs(u_pos).max())
    return row, (t, y_pos)


def _seed_rows(args: PidParams, rows: list[dict[str, Any]], curves: Curves,
               steps: Steps) -> None:
    """Seed 001's gains: continuous ideal, per sample (eq. 8/10 as printed), sampled."""
    kp, ki, kd = SEED_GAINS
    loop = closed_loop(pid_tf(kp, ki, kd), servo_plant())
    t = long_time_grid()
    y = step_response_continuous(loop, t)
    m = step_metrics(t, y)
    rows.append({"loop": "seed gains, continuous ideal PID", "dt": 0.0, "kp": kp, "ki": ki,
                 "kd": kd, **m.as_dict(), "peak_u": None,
                 "slow_pole": float(max(loop.poles().real))})
    curves["seed, continuous ideal"] = (t, y)
    steps.update()
    for dt in (0.001, 0.01):
        gains = from_per_sample(kp, ki, kd, dt=dt)
        row, curve = discrete_row(f"seed gains per sample (eq. 8/10 as printed), dt={dt*1e3:g} ms",
                                  gains, dt, duration=args.duration)
        rows.append(row)
        curves[f"seed per sample, {dt*1e3:g} ms"] = curve
        steps.update()
    for dt in (0.001, 0.01):
        row, curve = discrete_row(f"seed gains in continuous units, sampled at {dt*1e3:g} ms",
                                  (kp, ki, kd), dt, duration=args.duration)
        rows.append(row)
        if curve[0].size:
            curves[f"seed continuous units, {dt*1e3:g} ms"] = curve
        steps.update()


def _tuned_rows(args: PidParams, rows: list[dict[str, Any]], curves: Curves,
                steps: Steps) -> None:
    """The tuner's gains per sample time: ITAE, ITAE + load step, and with a setpoint weight."""
    load = -abs(args.load)
    for dt in (0.001, 0.01):
        for load_aware, two_dof in ((False, False), (True, False), (True, True)):
            tuned = tune_pid(servo_plant(), dt=dt, output_limits=(-args.u_max, args.u_max),
                             maxiter=args.tune_iterations, seed=0,
                             load_step=load if load_aware else 0.0,
                             tune_setpoint_weight=two_dof)
            b = tuned.setpoint_weight
            tt, yy, uu = simulate_step(tuned.gains, servo_plant(), dt=dt,
                                       duration=args.duration,
                                       output_limits=tuned.output_limits, setpoint_weight=b)
            peak, recovery = load_recovery(tuned.gains, servo_plant(), dt=dt, load_step=load,
                                           output_limits=tuned.output_limits,
                                           setpoint_weight=b)
            kind = "ITAE" if not load_aware else f"ITAE + load {load:g}"
            if two_dof:
                kind += f", b={b:.2f}"
            row = {"loop": f"tuned ({kind}, |u| <= {args.u_max:g}), dt={dt*1e3:g} ms",
                   "dt": dt, "kp": tuned.kp, "ki": tuned.ki, "kd": tuned.kd,
                   **step_metrics(tt, yy).as_dict(), "peak_u": float(np.abs(uu).max()),
                   "itae": tuned.itae, "evaluations": tuned.evaluations,
                   "load_step": load, "load_peak_error": peak, "load_recovery_time": recovery,
                   "setpoint_weight": b,
                   "goal_met": bool(tuned.metrics.overshoot <= 2.0
                                    and tuned.metrics.settling_time <= 0.08)}
            rows.append(row)
            curves[f"tuned ({kind}), {dt*1e3:g} ms"] = (tt, yy)
            steps.update()


def run_pid(args: PidParams, progress: Progress | None = None) -> dict[str, Any]:
    """The figures of ``evaluate pid`` keyed as :class:`~teachbot.evaluation.pid.PidReport`.

    Parameters
    ----------
    args : PidParams
    progress : callable, optional
        ``progress("pid", done, 11)``.

    Returns
    -------
    dict
        ``plant``, ``seed_fig7``, ``rows``, ``sim_rows`` (with ``args.sim``) and ``plot``.
    """
    rows: list[dict[str, Any]] = []
    curves: Curves = {}
    steps = Steps("pid", 11, progress)
    _seed_rows(args, rows, curves, steps)
    _tuned_rows(args, rows, curves, steps)
    sim_rows = sim_step_rows(curves) if args.sim else []
    plot = None
    if args.plot is not None:
        plot = plot_pid(curves, Path(args.plot))
    return {"plant": "400/(s^2+50s)", "seed_fig7": SEED_FIG7, "rows": rows,
            "sim_rows": sim_rows, "plot": None if plot is None else str(plot)}
