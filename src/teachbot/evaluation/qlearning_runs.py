"""``evaluate qlearning`` on the abstract tracking environment (seed 000 §2D):
episodes until the greedy policy is optimal, per variant (guided, unguided,
teacher budget, reward) and learning rate, over many seeds."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from teachbot.control.qlearning import (
    SEED_TRAINER_Q,
    QLearner,
    SeedStateModel,
    SimulatedTeacher,
    optimality_trace,
)
from teachbot.evaluation.control_common import summary
from teachbot.evaluation.progress import Progress, Steps
from teachbot.evaluation.qlearning_env import CATCH_5, tracking_env
from teachbot.evaluation.qlearning_models import compare_state_models

if TYPE_CHECKING:
    from teachbot.evaluation.qlearning import QlearningParams


def _variants(budget: int) -> dict[str, dict[str, Any]]:
    """Name -> how the learner trains (guided, selection, teacher, environment)."""
    return {
        "unguided (seed step 10: Q-weighted random)": {"guided": False, "selection": "q_weighted"},
        "unguided, epsilon-greedy (plain Q-learning)": {"guided": False,
                                                        "selection": "epsilon_greedy"},
        f"guided, teacher budget {budget}": {"guided": True, "budget": budget},
        f"guided, budget {budget}, teacher answers 50 % of steps":
            {"guided": True, "budget": budget, "probability": 0.5},
        f"guided, budget {budget}, teacher 80 % right":
            {"guided": True, "budget": budget, "accuracy": 0.8},
        "guided, unlimited budget": {"guided": True, "budget": None},
        "unguided, catch reward 5 instead of 1": {"guided": False, "env": CATCH_5},
        f"guided, budget {budget}, catch reward 5 instead of 1":
            {"guided": True, "budget": budget, "env": CATCH_5},
    }


def run_qlearning(args: QlearningParams, progress: Progress | None = None) -> dict[str, Any]:
    """The figures of ``evaluate qlearning`` (without ``sim``).

    Parameters
    ----------
    args : QlearningParams
        With ``seeds`` set.
    progress : callable, optional
        ``progress(stage, done, total)``: ``"qlearning"``, then ``"state models"``.

    Returns
    -------
    dict
        Variants, the guided / unguided ratio, the alpha sweep, seed 0's Q tables
        beside the seed's, and the state-model comparison.
    """
    model = SeedStateModel(threshold=args.threshold)
    variants = _variants(args.budget)
    results: dict[str, Any] = {}
    tables: dict[str, list[list[float]]] = {}
    sweep_alphas = [a for a in (0.5, 0.3, 0.1) if a != args.alpha]
    bar = Steps("qlearning", (len(variants) + 2 * len(sweep_alphas)) * args.seeds, progress)
    for name, spec in variants.items():
        results[name] = run_variant(args, model, spec, alpha=args.alpha, bar=bar,
                                    tables=tables, name=name)
    sweep = []
    for alpha in sweep_alphas:
        for guided in (False, True):
            spec = {"guided": guided, "budget": args.budget}
            r = run_variant(args, model, spec, alpha=alpha, bar=bar)
            sweep.append({"alpha": alpha, "guided": guided, **r})
    unguided = results["unguided (seed step 10: Q-weighted random)"]
    guided = results[f"guided, teacher budget {args.budget}"]
    ratio = {key: guided[key]["mean"] / unguided[key]["mean"]
             for key in ("episodes", "settled", "steps")}
    models = compare_state_models(args, progress)
    return {"seeds": args.seeds, "threshold": args.threshold, "alpha": args.alpha,
            "gamma": 0.8, "budget": args.budget, "variants": results,
            "horizon": args.horizon, "guided_over_unguided": ratio, "goal_ratio": 1 / 3,
            "alpha_sweep": sweep,
            "q_tables_seed0": tables,
            "seed_q_tables": {k: v.tolist() for k, v in SEED_TRAINER_Q.items()},
            "state_models": models}


def run_variant(args: QlearningParams, model: SeedStateModel, spec: dict[str, Any], *,
                alpha: float, bar: Steps, tables: dict[str, Any] | None = None,
                name: str = "") -> dict[str, Any]:
    """One variant over ``args.seeds`` learners: summaries of the episodes to first
    optimal and to optimal for good, steps, guidance, and the runs optimal at the end.
    Seed 0's Q table goes to ``tables[name]`` when ``tables`` is given."""
    episodes, settled, steps, guidance, optimal = [], [], [], [], 0
    assert args.seeds is not None
    for seed in range(args.seeds):
        learner = QLearner(model.n_states, alpha=alpha,
                           selection=spec.get("selection", "q_weighted"), seed=seed)
        teacher = (SimulatedTeacher(threshold=args.threshold, budget=spec["budget"],
                                    probability=spec.get("probability", 1.0),
                                    accuracy=spec.get("accuracy", 1.0), seed=10_000 + seed)
                   if spec["guided"] else None)
        trace, n_steps, n_guidance = optimality_trace(tracking_env(args, **spec.get("env", {})),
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
    return {"episodes": summary(episodes), "settled": summary(settled),
            "steps": summary(steps), "guidance": summary(guidance),
            "optimal_at_horizon": optimal}
