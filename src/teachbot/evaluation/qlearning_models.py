"""``evaluate qlearning``'s state models: the seed's five states against finer
offset (and distance) bins, by greedy tracking after N training episodes."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from teachbot.control.qlearning import (
    FineStateModel,
    QLearner,
    SeedStateModel,
    SimulatedTeacher,
    evaluate_policy,
    run_episode,
)
from teachbot.evaluation.control_common import nanmean, summary
from teachbot.evaluation.progress import Progress, Steps
from teachbot.evaluation.qlearning_env import CATCH_5, tracking_env

if TYPE_CHECKING:
    from teachbot.evaluation.qlearning import QlearningParams


def compare_state_models(args: QlearningParams,
                         progress: Progress | None = None) -> list[dict[str, Any]]:
    """Greedy tracking after a fixed number of training episodes, per state model.

    Parameters
    ----------
    args : QlearningParams
        With ``seeds`` set; ``train_episodes`` and ``test_episodes`` are read.
    progress : callable, optional
        ``progress("state models", done, total)``.

    Returns
    -------
    list of dict
        Per model, condition, guided and training length: the success-rate summary
        and the mean steps to a catch.
    """
    models = {"seed 5 states": SeedStateModel(threshold=args.threshold),
              "fine 5x5 offset bins (25)": FineStateModel(
                  threshold=args.threshold, bins=5, distance_bins=1),
              "fine 5x5 offset bins x 2 distance bins (50)": FineStateModel(
                  threshold=args.threshold, bins=5, distance_bins=2)}
    conditions = {"still object": {},
                  "still, catch reward 5": CATCH_5,
                  "drift 0.02 + noise 0.02": {"drift": 0.02, "observation_noise": 0.02}}
    assert args.seeds is not None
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
                    env = tracking_env(args, **cond)
                    done = 0
                    for n in sorted(args.train_episodes):
                        while done < n:
                            done += 1
                            run_episode(env, learner, model, teacher=teacher,
                                        seed=seed * 100_003 + done)
                        scores[n].append(evaluate_policy(tracking_env(args, **cond), learner,
                                                         model, episodes=args.test_episodes))
                    bar.update()
                for n in sorted(args.train_episodes):
                    rows.append({
                        "model": model_name, "condition": cond_name, "guided": guided,
                        "train_episodes": n,
                        "success_rate": summary([s["success_rate"] for s in scores[n]]),
                        "mean_steps": nanmean([s["mean_steps"] for s in scores[n]]),
                    })
    return rows
