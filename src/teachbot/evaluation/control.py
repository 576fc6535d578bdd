"""``teachbot evaluate pid`` and ``teachbot evaluate qlearning``: the Control tables.

``pid``: step metrics of seed 001's gains under each reading of eq. 8/10
(continuous ideal, gains per sample at 1 ms and 10 ms, gains in continuous
units sampled), positional vs incremental, and the project's tuned gains;
writes the step plot (default ``docs/images/pid_step.png``).

``qlearning``: episodes until the greedy policy is optimal, guided vs
unguided, over many seeds (seed 000 §2D), the learned Q tables next to the
seed's, and the seed's 5-state model against a finer one. ``qlearning --sim``:
the same in the MuJoCo simulator with a scripted person's words (English or
Arabic) as guidance and reward, per arm camera mounting, dev and held-out
seeds, tested on scenes never trained on.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

import numpy as np
from tqdm import tqdm

from teachbot.config import Settings
from teachbot.control.pid import IncrementalPID, PositionalPID, from_per_sample
from teachbot.control.qlearning import (
    SEED_REWARD,
    SEED_TRAINER_Q,
    Action,
    FineStateModel,
    QLearner,
    SeedStateModel,
    SimulatedTeacher,
    evaluate_policy,
    optimality_trace,
    run_episode,
)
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
from teachbot.control.tracking_env import TrackingEnv
from teachbot.control.tuning import load_recovery, simulate_step, tune_pid

SEED_FIG7 = {"overshoot": 20.0, "settling_time": 0.2}
DEFAULT_PLOT = Path("docs/images/pid_step.png")
_CATCH_5_TABLE = SEED_REWARD.astype(float)
_CATCH_5_TABLE[4, 4] = 5.0
# 5 = 1 / (1 - gamma): a catch is then worth at least as much as any run of +1 steps.
CATCH_5 = {"reward_table": _CATCH_5_TABLE}


# --- pid ---------------------------------------------------------------------------------------


def _discrete_row(name: str, gains: tuple[float, float, float], dt: float, *,
                  duration: float, limits: tuple[float | None, float | None] = (None, None)
                  ) -> tuple[dict[str, Any], tuple[np.ndarray, np.ndarray]]:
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


def run_pid(args: argparse.Namespace) -> dict[str, Any]:
    kp, ki, kd = SEED_GAINS
    rows: list[dict[str, Any]] = []
    curves: dict[str, tuple[np.ndarray, np.ndarray]] = {}
    steps = tqdm(total=11, desc="pid", file=sys.stderr, disable=args.quiet)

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
        row, curve = _discrete_row(f"seed gains per sample (eq. 8/10 as printed), dt={dt*1e3:g} ms",
                                   gains, dt, duration=args.duration)
        rows.append(row)
        curves[f"seed per sample, {dt*1e3:g} ms"] = curve
        steps.update()
    for dt in (0.001, 0.01):
        row, curve = _discrete_row(f"seed gains in continuous units, sampled at {dt*1e3:g} ms",
                                   (kp, ki, kd), dt, duration=args.duration)
        rows.append(row)
        if curve[0].size:
            curves[f"seed continuous units, {dt*1e3:g} ms"] = curve
        steps.update()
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
    steps.close()
    sim_rows = _sim_step_rows(curves) if args.sim else []
    plot = None
    if args.plot != "none":
        plot = _plot_pid(curves, Path(args.plot))
    return {"plant": "400/(s^2+50s)", "seed_fig7": SEED_FIG7, "rows": rows,
            "sim_rows": sim_rows, "plot": None if plot is None else str(plot)}


def _sim_step_rows(curves: dict[str, tuple[np.ndarray, np.ndarray]]) -> list[dict[str, Any]]:
    """Unit steps of each arm joint in MuJoCo under the PID servo loop (both forms),
    beside the sampled-plant figure of the same gains (``simulate_step``)."""
    from teachbot.control.servo_loop import ServoLoopConfig
    from teachbot.robot.sim.world import ServoParams, SimWorld

    pose = {"yaw": 0.0, "shoulder": 0.8, "elbow": -1.0, "wrist": -0.5, "roll": 0.0}
    rows = []
    for form in ("positional", "incremental"):
        config = ServoLoopConfig.tuned(form)
        t_ref, y_ref, _ = simulate_step((config.kp, config.ki, config.kd), servo_plant(),
                                        dt=config.dt, duration=1.0,
                                        output_limits=(-config.u_limit, config.u_limit),
                                        form=form)
        reference = step_metrics(t_ref, y_ref)
        rows.append({"joint": "sampled plant (evaluate pid figure)", "form": form,
                     "kp": config.kp, "ki": config.ki, "kd": config.kd,
                     **reference.as_dict(), "max_gap_to_sampled_plant": 0.0})
        for joint in pose:
            with SimWorld(scene_size=(32, 24), arm_size=(32, 24),
                          servo=ServoParams(loop=config)) as w:
                w.set_arm_pose(pose)
                q0 = w.joint_states().positions[joint]
                w.set_joint_targets({joint: q0 + 1.0})
                t, q = [0.0], [0.0]
                for _ in range(1000):
                    w.step(1)
                    t.append(len(t) * w.timestep)
                    q.append(w.joint_states().positions[joint] - q0)
            t_a, q_a = np.array(t), np.array(q)
            row = {"joint": joint, "form": form, "kp": config.kp, "ki": config.ki,
                   "kd": config.kd, **step_metrics(t_a, q_a).as_dict(),
                   "max_gap_to_sampled_plant": float(np.abs(q_a - y_ref[: q_a.size]).max())}
            rows.append(row)
            if joint == "elbow":
                curves[f"tuned in MuJoCo ({form}), elbow"] = (t_a, q_a)
    return rows


def _plot_pid(curves: dict[str, tuple[np.ndarray, np.ndarray]], path: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), dpi=110, sharey=True)
    panels = {axes[0]: ("seed 001 gains Kp=5.8, Ki=0.041, Kd=4.98", "seed"),
              axes[1]: ("tuned by ITAE under |u| <= limit", "tuned")}
    for ax, (title, prefix) in panels.items():
        for label, (t, y) in curves.items():
            # The continuous-units loops ring near Nyquist and would hide the rest.
            if not label.startswith(prefix) or "continuous units" in label:
                continue
            keep = t <= 0.4
            ax.plot(t[keep], y[keep], label=label,
                    drawstyle="default" if "ideal" in label else "steps-post")
        ax.axhspan(0.98, 1.02, color="green", alpha=0.12, lw=0)
        ax.axvline(0.08, color="grey", lw=0.8, ls="--")
        ax.set_xlabel("time (s)")
        ax.set_title(title, fontsize=10)
        ax.legend(fontsize=8, loc="lower right")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("servo position, unit step on 400/(s²+50s)")
    axes[0].set_ylim(0, 1.4)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    plt.close(fig)
    return path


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


def handle_pid(args: argparse.Namespace, settings: Settings) -> int:
    result = run_pid(args)
    if args.json:
        json.dump(strict_json(result), sys.stdout, indent=1, allow_nan=False)
        print()
    else:
        _print_pid(result)
    return 0


# --- qlearning ---------------------------------------------------------------------------------


def _summary(values: list[float]) -> dict[str, float]:
    a = np.asarray(values, dtype=float)
    return {"mean": float(a.mean()), "std": float(a.std(ddof=1)) if a.size > 1 else 0.0,
            "median": float(np.median(a)), "min": float(a.min()), "max": float(a.max())}


def run_qlearning(args: argparse.Namespace) -> dict[str, Any]:
    model = SeedStateModel(threshold=args.threshold)
    variants: dict[str, dict[str, Any]] = {
        "unguided (seed step 10: Q-weighted random)": {"guided": False, "selection": "q_weighted"},
        "unguided, epsilon-greedy (plain Q-learning)": {"guided": False,
                                                        "selection": "epsilon_greedy"},
        f"guided, teacher budget {args.budget}": {"guided": True, "budget": args.budget},
        f"guided, budget {args.budget}, teacher answers 50 % of steps":
            {"guided": True, "budget": args.budget, "probability": 0.5},
        f"guided, budget {args.budget}, teacher 80 % right":
            {"guided": True, "budget": args.budget, "accuracy": 0.8},
        "guided, unlimited budget": {"guided": True, "budget": None},
        "unguided, catch reward 5 instead of 1": {"guided": False, "env": CATCH_5},
        f"guided, budget {args.budget}, catch reward 5 instead of 1":
            {"guided": True, "budget": args.budget, "env": CATCH_5},
    }
    results: dict[str, Any] = {}
    tables: dict[str, list[list[float]]] = {}
    sweep_alphas = [a for a in (0.5, 0.3, 0.1) if a != args.alpha]
    bar = tqdm(total=(len(variants) + 2 * len(sweep_alphas)) * args.seeds, desc="qlearning",
               file=sys.stderr, disable=args.quiet)
    for name, spec in variants.items():
        results[name] = _run_variant(args, model, spec, alpha=args.alpha, bar=bar,
                                     tables=tables, name=name)
    sweep = []
    for alpha in sweep_alphas:
        for guided in (False, True):
            spec = {"guided": guided, "budget": args.budget}
            r = _run_variant(args, model, spec, alpha=alpha, bar=bar)
            sweep.append({"alpha": alpha, "guided": guided, **r})
    bar.close()
    unguided = results["unguided (seed step 10: Q-weighted random)"]
    guided = results[f"guided, teacher budget {args.budget}"]
    ratio = {key: guided[key]["mean"] / unguided[key]["mean"]
             for key in ("episodes", "settled", "steps")}
    models = _compare_state_models(args)
    return {"seeds": args.seeds, "threshold": args.threshold, "alpha": args.alpha,
            "gamma": 0.8, "budget": args.budget, "variants": results,
            "horizon": args.horizon, "guided_over_unguided": ratio, "goal_ratio": 1 / 3,
            "alpha_sweep": sweep,
            "q_tables_seed0": tables,
            "seed_q_tables": {k: v.tolist() for k, v in SEED_TRAINER_Q.items()},
            "state_models": models}


def _run_variant(args: argparse.Namespace, model: SeedStateModel, spec: dict[str, Any], *,
                 alpha: float, bar: tqdm, tables: dict[str, Any] | None = None,
                 name: str = "") -> dict[str, Any]:
    episodes, settled, steps, guidance, optimal = [], [], [], [], 0
    for seed in range(args.seeds):
        learner = QLearner(model.n_states, alpha=alpha,
                           selection=spec.get("selection", "q_weighted"), seed=seed)
        teacher = (SimulatedTeacher(threshold=args.threshold, budget=spec["budget"],
                                    probability=spec.get("probability", 1.0),
                                    accuracy=spec.get("accuracy", 1.0), seed=10_000 + seed)
                   if spec["guided"] else None)
        trace, n_steps, n_guidance = optimality_trace(_env(args, **spec.get("env", {})),
                                                      learner, model,
                                                      episodes=args.horizon, teacher=teacher,
                                                      seed=seed)
        # A run never optimal counts as the horizon (a lower bound on the true figure).
        first = trace.index(True) + 1 if any(trace) else args.horizon
        last_bad = max((k + 1 for k, ok in enumerate(trace) if not ok), default=0)
        episodes.append(first)
        settled.append(min(last_bad + 1, args.horizon))
        steps.append(n_steps)
        guidance.append(n_guidance)
        optimal += bool(trace[-1])
        if tables is not None and seed == 0:
            tables[name] = np.round(learner.q, 2).tolist()
        bar.update()
    return {"episodes": _summary(episodes), "settled": _summary(settled),
            "steps": _summary(steps), "guidance": _summary(guidance),
            "optimal_at_horizon": optimal}


def _env(args: argparse.Namespace, **overrides: Any) -> TrackingEnv:
    options = {"threshold": args.threshold, "max_steps": args.max_steps, **overrides}
    return TrackingEnv(**options)


def _compare_state_models(args: argparse.Namespace) -> list[dict[str, Any]]:
    """Greedy tracking after a fixed number of training episodes, per state model."""
    models = {"seed 5 states": SeedStateModel(threshold=args.threshold),
              "fine 5x5 offset bins (25)": FineStateModel(
                  threshold=args.threshold, bins=5, distance_bins=1),
              "fine 5x5 offset bins x 2 distance bins (50)": FineStateModel(
                  threshold=args.threshold, bins=5, distance_bins=2)}
    conditions = {"still object": {},
                  "still, catch reward 5": CATCH_5,
                  "drift 0.02 + noise 0.02": {"drift": 0.02, "observation_noise": 0.02}}
    rows = []
    bar = tqdm(total=len(models) * len(conditions) * 2 * args.seeds, desc="state models",
               file=sys.stderr, disable=args.quiet)
    for model_name, model in models.items():
        for cond_name, cond in conditions.items():
            for guided in (False, True):
                scores: dict[int, list[dict[str, float]]] = {n: [] for n in args.train_episodes}
                for seed in range(args.seeds):
                    learner = QLearner(model.n_states, alpha=args.alpha, seed=seed)
                    teacher = (SimulatedTeacher(threshold=args.threshold, budget=args.budget,
                                                seed=10_000 + seed) if guided else None)
                    env = _env(args, **cond)
                    done = 0
                    for n in sorted(args.train_episodes):
                        while done < n:
                            done += 1
                            run_episode(env, learner, model, teacher=teacher,
                                        seed=seed * 100_003 + done)
                        scores[n].append(evaluate_policy(_env(args, **cond), learner, model,
                                                         episodes=args.test_episodes))
                    bar.update()
                for n in sorted(args.train_episodes):
                    rows.append({
                        "model": model_name, "condition": cond_name, "guided": guided,
                        "train_episodes": n,
                        "success_rate": _summary([s["success_rate"] for s in scores[n]]),
                        "mean_steps": _nanmean([s["mean_steps"] for s in scores[n]]),
                    })
    bar.close()
    return rows


def _nanmean(values: list[float]) -> float:
    finite = [v for v in values if np.isfinite(v)]
    return float(np.mean(finite)) if finite else float("nan")


def _print_qlearning(result: dict[str, Any]) -> None:
    print(f"episodes until the greedy policy is optimal in all 5 states (first time, and for "
          f"good within {result['horizon']} episodes), {result['seeds']} seeds, alpha "
          f"{result['alpha']}, gamma {result['gamma']}, threshold {result['threshold']}")
    print(f"{'variant':58} {'first: mean±sd (min-max)':>25} {'for good: mean±sd':>18} "
          f"{'steps(horizon)':>14} {'guidance':>8} {'optimal@end':>11}")
    for name, r in result["variants"].items():
        print(f"{name:58} {_fmt(r['episodes'], True):>25} {_fmt(r['settled']):>18} "
              f"{r['steps']['mean']:14.0f} {r['guidance']['mean']:8.1f} "
              f"{r['optimal_at_horizon']:>6}/{result['seeds']}")
    ratio = result["guided_over_unguided"]
    print(f"guided / unguided (budget {result['budget']}): first optimal {ratio['episodes']:.2f}, "
          f"optimal for good {ratio['settled']:.2f} (goal <= {result['goal_ratio']:.2f})")
    print("\nlearning rate: episodes to first optimal (and for good), guided vs unguided")
    for r in result["alpha_sweep"]:
        kind = f"guided, budget {result['budget']}" if r["guided"] else "unguided"
        print(f"  alpha {r['alpha']:<4} {kind:20} first {_fmt(r['episodes']):>14}   "
              f"for good {_fmt(r['settled']):>14}")
    print("\nlearned Q tables (seed 0; rows states 1-5, columns L R U D C):")
    named = dict(result["q_tables_seed0"])
    named.update({f"seed 000 {k}": v for k, v in result["seed_q_tables"].items()})
    for name, table in named.items():
        print(f"  {name}")
        for s, row in enumerate(table, start=1):
            best = Action(int(np.argmax(row)) + 1).name
            print(f"    S{s} " + " ".join(f"{v:6.2f}" for v in row) + f"   greedy {best}")
    print("\nstate models: greedy tracking after N training episodes "
          "(success rate mean±sd, mean steps to catch)")
    print(f"{'model':44} {'condition':24} {'guided':>6} {'N':>4} {'success':>14} {'steps':>6}")
    for r in result["state_models"]:
        s = r["success_rate"]
        print(f"{r['model']:44} {r['condition']:24} {('yes' if r['guided'] else 'no'):>6} "
              f"{r['train_episodes']:>4} {s['mean']:7.3f}±{s['std']:5.3f} {r['mean_steps']:6.1f}")


def _fmt(summary: dict[str, float], with_range: bool = False) -> str:
    text = f"{summary['mean']:.2f} ± {summary['std']:.2f}"
    if with_range:
        text += f" ({summary['min']:.0f}-{summary['max']:.0f})"
    return text


def handle_qlearning(args: argparse.Namespace, settings: Settings) -> int:
    if args.sim:
        result = run_sim_qlearning(args)
    else:
        if args.seeds is None:
            args.seeds = 20
        result = run_qlearning(args)
    if args.json:
        json.dump(strict_json(result), sys.stdout, indent=1, allow_nan=False)
        print()
    elif args.sim:
        _print_sim_qlearning(result)
    else:
        _print_qlearning(result)
    return 0


# --- qlearning --sim -----------------------------------------------------------------------------

HELD_OUT_LEARNER_SEEDS = 100
"""Learner (and training-scene) seeds from here on are held out: never run while building."""
HELD_OUT_SCENES = 900_000
"""Greedy test scenes: seeds never trained on."""


def run_sim_qlearning(args: argparse.Namespace) -> dict[str, Any]:
    """Seed 000 §2D in the simulator with a scripted person's words (issue 10 §7).

    For each camera mounting and each variant (unguided: the person only says
    good / bad; guided: also directions, within a budget), learners of the dev
    seeds 0..S-1 and of the held-out seeds 100..100+S-1 train until their
    greedy policy is optimal for that mounting; each learned policy then runs
    greedily on ``--test-scenes`` scenes never trained on. The seed's diagonal
    rule runs on the same scenes for comparison.
    """
    from teachbot.robot.sim.guided import (
        GuidedSimConfig,
        greedy_catch_rate,
        make_env,
        train_guided,
    )

    n = args.seeds or 5
    blocks = {"dev": list(range(n)),
              "held_out": list(range(HELD_OUT_LEARNER_SEEDS, HELD_OUT_LEARNER_SEEDS + n))}
    variants = {"unguided (good/bad only)": {"budget": 0},
                f"guided, {args.budget} direction words": {"budget": args.budget}}
    tests = list(range(HELD_OUT_SCENES, HELD_OUT_SCENES + args.test_scenes))
    total = len(args.rolls) * (len(variants) * 2 * n + 1) + n
    bar = tqdm(total=total, desc="qlearning --sim", file=sys.stderr, disable=args.quiet)
    rows: list[dict[str, Any]] = []
    rules: dict[str, Any] = {}
    for roll in args.rolls:
        base = GuidedSimConfig(camera_roll=roll, threshold=args.threshold, alpha=args.alpha,
                               max_episodes=args.max_episodes)
        env = make_env(base)
        rules[str(roll)] = greedy_catch_rate({k: Action(k) for k in range(1, 6)}, base, tests,
                                             env=env)
        bar.update()
        todo = [(name, spec, block) for name, spec in variants.items() for block in blocks]
        if roll == args.rolls[-1]:
            todo.append((f"guided, {args.budget} direction words in Arabic",
                         {"budget": args.budget, "language": "ar"}, "dev"))
        for name, spec, block in todo:
            config = GuidedSimConfig(**{**base.__dict__, **spec})
            runs = []
            for seed in blocks[block]:
                run = train_guided(config, seed, env=env)
                score = greedy_catch_rate(run.learner, config, tests, env=env)
                runs.append((run, score))
                bar.update()
            first = runs[0][0]
            rows.append({
                "camera_roll": roll, "variant": name, "seeds": block,
                "learner_seeds": blocks[block],
                "episodes": _summary([r.episodes for r, _ in runs]),
                "optimal": sum(r.optimal for r, _ in runs), "runs": len(runs),
                "steps": _summary([r.steps for r, _ in runs]),
                "guidance": _summary([r.guidance for r, _ in runs]),
                "test_catch_rate": _summary([s["catch_rate"] for _, s in runs]),
                "right_action": {k: v.name for k, v in first.right_action.items()},
                "q_table_first_seed": np.round(first.learner.q, 2).tolist(),
                "greedy_first_seed": [first.learner.greedy(k).name for k in range(1, 6)],
                "words_first_seed": first.words[:12],
            })
        env.close()
    bar.close()
    return {"sim": True, "threshold": args.threshold, "alpha": args.alpha, "gamma": 0.8,
            "budget": args.budget, "max_episodes": args.max_episodes,
            "test_scenes": tests, "diagonal_rule": rules, "rows": rows}


def _print_sim_qlearning(result: dict[str, Any]) -> None:
    print(f"guided Q-learning in the simulator (seed 000 §2D): episodes until the greedy "
          f"policy is optimal for the camera as mounted (cap {result['max_episodes']}), and the "
          f"learned policy's catch rate on {len(result['test_scenes'])} scenes never trained on")
    print(f"{'roll':>4} {'variant':44} {'seeds':9} {'episodes mean±sd (min-max)':>27} "
          f"{'optimal':>7} {'steps':>6} {'words':>6} {'test catch':>10}")
    for r in result["rows"]:
        print(f"{r['camera_roll']:>4g} {r['variant']:44} {r['seeds']:9} "
              f"{_fmt(r['episodes'], True):>27} {r['optimal']:>3}/{r['runs']:<3} "
              f"{r['steps']['mean']:6.1f} {r['guidance']['mean']:6.1f} "
              f"{r['test_catch_rate']['mean']:10.2f}")
    print("\nthe seed's diagonal rule (state k -> action k) on the same test scenes:")
    for roll, score in result["diagonal_rule"].items():
        print(f"  camera roll {roll:>4} deg: catch rate {score['catch_rate']:.2f}")
    print("\nlearned greedy policy (first seed) per mounting:")
    seen = set()
    for r in result["rows"]:
        if r["camera_roll"] in seen:
            continue
        seen.add(r["camera_roll"])
        print(f"  roll {r['camera_roll']:>4g}: right {list(r['right_action'].values())}, "
              f"learned {r['greedy_first_seed']}")


def strict_json(value: Any) -> Any:
    """``value`` with numpy scalars as Python numbers and inf / nan as None (strict JSON)."""
    if isinstance(value, dict):
        return {str(k): strict_json(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [strict_json(v) for v in value]
    if isinstance(value, np.ndarray):
        return strict_json(value.tolist())
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not np.isfinite(value):
        return None
    return value


def _positive_int(text: str) -> int:
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {text!r}")
    return value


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
    pid.add_argument("--tune-iterations", type=_positive_int, default=40, metavar="N",
                     help="differential-evolution generations of the tuner (default 40)")
    pid.add_argument("--plot", default=str(DEFAULT_PLOT), metavar="PNG",
                     help=f"where to write the plot (default {DEFAULT_PLOT}; 'none' skips)")
    pid.add_argument("--sim", action="store_true",
                     help="also step each arm joint in MuJoCo under the PID servo loop "
                     "(both forms) and compare with the sampled-plant figure")
    pid.add_argument("--json", action="store_true", help="print the results as JSON")
    pid.add_argument("--quiet", action="store_true", help="no progress bar")
    pid.set_defaults(func=handle_pid)

    q = subparsers.add_parser(
        "qlearning",
        help="interactive Q-learning: episodes to an optimal policy, guided vs unguided",
        description="Seed 000 §2D on the abstract tracking environment: episodes (and steps, "
        "i.e. rewards a trainer gives) until the greedy policy is optimal in all five states, "
        "guided by a simulated teacher with a budget against unguided Q-learning, over many "
        "seeds; the learned Q tables beside the seed's; and the seed's five-state model "
        "against a finer one (offset bins and distance).",
    )
    q.add_argument("--seeds", type=_positive_int, default=None,
                   help="random seeds (default 20; with --sim 5 dev + 5 held-out learners)")
    q.add_argument("--sim", action="store_true",
                   help="in the MuJoCo simulator, with a scripted person's words as guidance "
                   "and reward, per camera mounting (slow: minutes)")
    q.add_argument("--rolls", type=float, nargs="+", default=[0.0, 90.0], metavar="DEG",
                   help="--sim: arm camera mountings, degrees about its axis (default 0 90)")
    q.add_argument("--max-episodes", type=_positive_int, default=40,
                   help="--sim: training episodes per learner before giving up (default 40)")
    q.add_argument("--test-scenes", type=_positive_int, default=4,
                   help="--sim: held-out scenes each learned policy is tested on (default 4)")
    q.add_argument("--budget", type=int, default=20,
                   help="teacher's suggestions per training run (default 20)")
    q.add_argument("--alpha", type=float, default=0.1, help="learning rate (default 0.1)")
    q.add_argument("--threshold", type=float, default=0.1,
                   help="dead band, fraction of the half image (default 0.1)")
    q.add_argument("--max-steps", type=_positive_int, default=50,
                   help="steps per episode before it is cut (default 50)")
    q.add_argument("--horizon", type=_positive_int, default=100,
                   help="training episodes per run; first/for-good optimal are measured "
                   "within it (default 100)")
    q.add_argument("--train-episodes", type=_positive_int, nargs="+", default=[5, 20, 50, 100],
                   metavar="N", help="training lengths for the state-model comparison")
    q.add_argument("--test-episodes", type=_positive_int, default=100,
                   help="greedy test episodes per learner (default 100)")
    q.add_argument("--json", action="store_true", help="print the results as JSON")
    q.add_argument("--quiet", action="store_true", help="no progress bar")
    q.set_defaults(func=handle_qlearning)
