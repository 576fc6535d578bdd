"""``teachbot evaluate pid``: options -> :class:`PidParams` -> the report, printed."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from teachbot.config import Settings
from teachbot.evaluation.pid import DEFAULT_PLOT, SEED_FIG7, PidParams, PidReport, evaluate_pid
from teachbot.interfaces.evaluate.options import add_output_options, positive_int, run_quiet


def register(subparsers: argparse._SubParsersAction) -> None:
    pid = subparsers.add_parser(
        "pid",
        help="servo PID: step metrics of seed 001's gains per discretisation, and tuned gains",
        description="Step metrics (10-90 % rise, overshoot, 2 % settling) of the servo "
        "400/(s^2+50s) under seed 001's gains Kp=5.8, Ki=0.041, Kd=4.98 read as a continuous "
        "ideal PID, as per-sample coefficients of eq. 8/10 at 1 ms and 10 ms, and as continuous "
        "gains sampled; positional against incremental form; and gains tuned by minimising "
        "ITAE under actuator saturation. Writes a step plot.",
    )
    pid.add_argument("--duration", type=float, default=5.0, metavar="S",
                     help="seconds simulated for sampled loops (default 5)")
    pid.add_argument("--u-max", type=float, default=10.0, metavar="U",
                     help="actuator limit |u| for the tuned loops (default 10)")
    pid.add_argument("--load", type=float, default=2.0, metavar="U",
                     help="size of the load step (plant input units) applied after the step "
                     "settles, for the load-aware tuning and the load columns (default 2)")
    pid.add_argument("--tune-iterations", type=positive_int, default=40, metavar="N",
                     help="differential-evolution generations of the tuner (default 40)")
    pid.add_argument("--plot", default=str(DEFAULT_PLOT), metavar="PNG",
                     help=f"where to write the plot (default {DEFAULT_PLOT}; 'none' skips)")
    pid.add_argument("--sim", action="store_true",
                     help="also step each arm joint in MuJoCo under the PID servo loop "
                     "(both forms) and compare with the sampled-plant figure")
    add_output_options(pid)
    pid.set_defaults(func=run)


def params_from(args: argparse.Namespace) -> PidParams:
    """The parameters the options ask for (``--plot none``: no plot)."""
    return PidParams(duration=args.duration, u_max=args.u_max, load=args.load,
                     tune_iterations=args.tune_iterations,
                     plot=None if args.plot == "none" else Path(args.plot), sim=args.sim)


def run(args: argparse.Namespace, settings: Settings) -> int:
    return run_quiet(args, settings, params_from=params_from, evaluate=evaluate_pid,
                     show=print_table)


def print_table(report: PidReport) -> None:
    # the raw rows, not to_dict(): an infinite settling time prints as "inf"
    _print_pid({"plant": report.plant, "seed_fig7": report.seed_fig7, "rows": report.rows,
                "sim_rows": report.sim_rows, "plot": report.plot})


def _print_pid(result: dict[str, Any]) -> None:
    print(f"plant {result['plant']}; seed 001 Fig. 7: about {SEED_FIG7['overshoot']:g} % "
          f"overshoot, settled near {SEED_FIG7['settling_time']:g} s")
    print(f"{'loop':62} {'Kp':>8} {'Ki':>9} {'Kd':>8} {'rise ms':>8} {'OS %':>7} "
          f"{'settle ms':>9} {'peak|u|':>8} {'pos-inc':>8} {'load err':>8} {'recover ms':>10}")
    for r in result["rows"]:
        if r.get("overshoot") is None:
            print(f"{r['loop']:62} {r['kp']:8.3g} {r['ki']:9.4g} {r['kd']:8.3g}  {r['note']}")
            continue

        def ms(v: float) -> str:
            return "inf" if v == float("inf") else f"{v * 1e3:.1f}"

        peak_u = "-" if r.get("peak_u") is None else f"{r['peak_u']:.3g}"
        gap = r.get("positional_vs_incremental_max_gap")
        gap_s = "-" if gap is None else f"{gap:.1e}"
        load_err = "-" if r.get("load_peak_error") is None else f"{r['load_peak_error']:.3f}"
        recover = "-" if r.get("load_recovery_time") is None else ms(r["load_recovery_time"])
        print(f"{r['loop']:62} {r['kp']:8.3g} {r['ki']:9.4g} {r['kd']:8.3g} "
              f"{ms(r['rise_time']):>8} {r['overshoot']:7.2f} {ms(r['settling_time']):>9} "
              f"{peak_u:>8} {gap_s:>8} {load_err:>8} {recover:>10}")
    if result.get("sim_rows"):
        print("\nMuJoCo arm joints, unit step under the PID servo loop (1 kHz, the tuner's "
              "load-aware gains per form); gap = largest |q - y| to the sampled-plant loop")
        print(f"{'joint':36} {'form':12} {'Kp':>6} {'Ki':>6} {'Kd':>6} {'rise ms':>8} "
              f"{'OS %':>6} {'settle ms':>9} {'gap':>7}")
        for r in result["sim_rows"]:
            print(f"{r['joint']:36} {r['form']:12} {r['kp']:6.1f} {r['ki']:6.0f} "
                  f"{r['kd']:6.3f} {r['rise_time'] * 1e3:8.1f} {r['overshoot']:6.2f} "
                  f"{r['settling_time'] * 1e3:9.1f} {r['max_gap_to_sampled_plant']:7.4f}")
    if result["plot"]:
        print(f"plot: {result['plot']}")
