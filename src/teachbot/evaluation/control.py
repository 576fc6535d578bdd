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

import dataclasses
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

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
from teachbot.evaluation.progress import Progress, Steps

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


def run_pid(args: PidParams, progress: Progress | None = None) -> dict[str, Any]:
    kp, ki, kd = SEED_GAINS
    rows: list[dict[str, Any]] = []
    curves: dict[str, tuple[np.ndarray, np.ndarray]] = {}
    steps = Steps("pid", 11, progress)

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
    sim_rows = _sim_step_rows(curves) if args.sim else []
    plot = None
    if args.plot is not None:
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


# --- qlearning ---------------------------------------------------------------------------------


def _summary(values: list[float]) -> dict[str, float]:
    a = np.asarray(values, dtype=float)
    return {"mean": float(a.mean()), "std": float(a.std(ddof=1)) if a.size > 1 else 0.0,
            "median": float(np.median(a)), "min": float(a.min()), "max": float(a.max())}


def run_qlearning(args: QlearningParams, progress: Progress | None = None) -> dict[str, Any]:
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
    bar = Steps("qlearning", (len(variants) + 2 * len(sweep_alphas)) * args.seeds, progress)
    for name, spec in variants.items():
        results[name] = _run_variant(args, model, spec, alpha=args.alpha, bar=bar,
                                     tables=tables, name=name)
    sweep = []
    for alpha in sweep_alphas:
        for guided in (False, True):
            spec = {"guided": guided, "budget": args.budget}
            r = _run_variant(args, model, spec, alpha=alpha, bar=bar)
            sweep.append({"alpha": alpha, "guided": guided, **r})
    unguided = results["unguided (seed step 10: Q-weighted random)"]
    guided = results[f"guided, teacher budget {args.budget}"]
    ratio = {key: guided[key]["mean"] / unguided[key]["mean"]
             for key in ("episodes", "settled", "steps")}
    models = _compare_state_models(args, progress)
    return {"seeds": args.seeds, "threshold": args.threshold, "alpha": args.alpha,
            "gamma": 0.8, "budget": args.budget, "variants": results,
            "horizon": args.horizon, "guided_over_unguided": ratio, "goal_ratio": 1 / 3,
            "alpha_sweep": sweep,
            "q_tables_seed0": tables,
            "seed_q_tables": {k: v.tolist() for k, v in SEED_TRAINER_Q.items()},
            "state_models": models}


def _run_variant(args: QlearningParams, model: SeedStateModel, spec: dict[str, Any], *,
                 alpha: float, bar: Steps, tables: dict[str, Any] | None = None,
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


def _env(args: QlearningParams, **overrides: Any) -> TrackingEnv:
    options = {"threshold": args.threshold, "max_steps": args.max_steps, **overrides}
    return TrackingEnv(**options)


def _compare_state_models(args: QlearningParams,
                          progress: Progress | None = None) -> list[dict[str, Any]]:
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
    bar = Steps("state models", len(models) * len(conditions) * 2 * args.seeds, progress)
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
    return rows


def _nanmean(values: list[float]) -> float:
    finite = [v for v in values if np.isfinite(v)]
    return float(np.mean(finite)) if finite else float("nan")


# --- qlearning --sim -----------------------------------------------------------------------------

HELD_OUT_LEARNER_SEEDS = 100
"""Learner (and training-scene) seeds from here on are held out: never run while building."""
HELD_OUT_SCENES = 900_000
"""Greedy test scenes: seeds never trained on."""


def run_sim_qlearning(args: QlearningParams,
                      progress: Progress | None = None) -> dict[str, Any]:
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
    bar = Steps("qlearning --sim", total, progress)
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
    return {"sim": True, "threshold": args.threshold, "alpha": args.alpha, "gamma": 0.8,
            "budget": args.budget, "max_episodes": args.max_episodes,
            "test_scenes": tests, "diagonal_rule": rules, "rows": rows}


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


# --- parameters and reports (issue 11 §1: teachbot.interfaces.evaluate.pid / .qlearning
# parse the options and print) ---------------------------------------------------------------

__all__ = ["SEED_FIG7", "Action", "PidParams", "PidReport", "QlearningParams",
           "QlearningReport", "evaluate_pid", "evaluate_qlearning", "strict_json"]


def _check_positive(owner: object, *names: str) -> None:
    for name in names:
        value = getattr(owner, name)
        values = value if isinstance(value, tuple) else (value,)
        if not values or any(isinstance(v, bool) or not isinstance(v, int) or v < 1
                             for v in values):
            raise ValueError(f"{name} must be a positive whole number, got {value!r}")


@dataclass(frozen=True)
class PidParams:
    """What ``evaluate pid`` measures.

    Parameters
    ----------
    duration : float
        Seconds simulated for the sampled loops.
    u_max : float
        Actuator limit |u| of the tuned loops.
    load : float
        Size of the load step applied after the step settles (plant input units).
    tune_iterations : int
        Differential-evolution generations of the tuner (>= 1).
    plot : Path or None
        Where to write the step plot; None: no plot.
    sim : bool
        Also step each arm joint in MuJoCo under the PID servo loop.
    """

    duration: float = 5.0
    u_max: float = 10.0
    load: float = 2.0
    tune_iterations: int = 40
    plot: Path | None = DEFAULT_PLOT
    sim: bool = False

    def __post_init__(self) -> None:
        _check_positive(self, "tune_iterations")
        for name in ("duration", "u_max", "load"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int | float):
                raise ValueError(f"{name} must be a number, got {value!r}")
        if not np.isfinite(self.duration) or self.duration <= 0:
            raise ValueError(f"duration must be a positive number of seconds, "
                             f"got {self.duration!r}")
        if not np.isfinite(self.u_max) or self.u_max <= 0:
            raise ValueError(f"u_max must be a positive number, got {self.u_max!r}")
        if not np.isfinite(self.load):
            raise ValueError(f"load must be a finite number, got {self.load!r}")


@dataclass(frozen=True)
class PidReport:
    """Step metrics per loop (``rows``), the MuJoCo joint steps (``sim_rows``) and the
    plot written."""

    plant: str
    seed_fig7: dict[str, float]
    rows: list[dict[str, Any]]
    sim_rows: list[dict[str, Any]] = field(default_factory=list)
    plot: str | None = None

    def to_dict(self) -> dict[str, Any]:
        """The ``--json`` object (strict JSON: inf and nan as None)."""
        return strict_json(dataclasses.asdict(self))


def evaluate_pid(params: PidParams, settings: Settings | None = None, *,
                 progress: Progress | None = None) -> PidReport:
    """The servo PID table of docs/EVALUATION.md (see the module's docstring).

    Parameters
    ----------
    params : PidParams
    settings : Settings, optional
        Not read; taken like every area's.
    progress : callable, optional
        ``progress(stage, done, total)``, stage ``"pid"``.

    Returns
    -------
    PidReport
    """
    return PidReport(**run_pid(params, progress))


@dataclass(frozen=True)
class QlearningParams:
    """What ``evaluate qlearning`` measures (the ``sim`` ones only with ``sim``).

    Parameters
    ----------
    seeds : int or None
        Random seeds; None: 20, or with ``sim`` 5 dev and 5 held-out learners.
    sim : bool
        In the MuJoCo simulator with a scripted person's words (slow: minutes).
    rolls : tuple of float
        ``sim``: arm camera mountings, degrees about its axis.
    max_episodes : int
        ``sim``: training episodes per learner before giving up.
    test_scenes : int
        ``sim``: held-out scenes each learned policy is tested on.
    budget : int
        Teacher's suggestions per training run.
    alpha : float
        Learning rate.
    threshold : float
        Dead band, fraction of the half image.
    max_steps : int
        Steps per episode before it is cut.
    horizon : int
        Training episodes per run.
    train_episodes : tuple of int
        Training lengths for the state-model comparison.
    test_episodes : int
        Greedy test episodes per learner.
    """

    seeds: int | None = None
    sim: bool = False
    rolls: tuple[float, ...] = (0.0, 90.0)
    max_episodes: int = 40
    test_scenes: int = 4
    budget: int = 20
    alpha: float = 0.1
    threshold: float = 0.1
    max_steps: int = 50
    horizon: int = 100
    train_episodes: tuple[int, ...] = (5, 20, 50, 100)
    test_episodes: int = 100

    def __post_init__(self) -> None:
        _check_positive(self, "max_episodes", "test_scenes", "max_steps", "horizon",
                        "train_episodes", "test_episodes")
        if self.seeds is not None:
            _check_positive(self, "seeds")
        if not self.rolls:
            raise ValueError("rolls must name at least one camera mounting")


@dataclass(frozen=True)
class QlearningReport:
    """The figures of ``evaluate qlearning`` (``sim`` False: variants, alpha sweep,
    Q tables, state models; ``sim`` True: rows per mounting, variant and seed block)."""

    sim: bool
    figures: dict[str, Any]

    def to_dict(self) -> dict[str, Any]:
        """The ``--json`` object (strict JSON: inf and nan as None)."""
        return strict_json(self.figures)


def evaluate_qlearning(params: QlearningParams, settings: Settings | None = None, *,
                       progress: Progress | None = None) -> QlearningReport:
    """Episodes to an optimal tracking policy, guided vs unguided (seed 000 §2D).

    Parameters
    ----------
    params : QlearningParams
    settings : Settings, optional
        Not read; taken like every area's.
    progress : callable, optional
        ``progress(stage, done, total)``: stages ``"qlearning"`` and ``"state models"``,
        or ``"qlearning --sim"``.

    Returns
    -------
    QlearningReport
    """
    if params.sim:
        return QlearningReport(True, run_sim_qlearning(params, progress))
    if params.seeds is None:
        params = dataclasses.replace(params, seeds=20)
    return QlearningReport(False, run_qlearning(params, progress))
