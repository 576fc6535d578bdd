"""The centring Q-policy the grip and tracking skills act with (seed 000 §2D)."""

from __future__ import annotations

import functools

from teachbot.control.qlearning import (
    QLearner,
    SeedStateModel,
    SimulatedTeacher,
    train_until_optimal,
)
from teachbot.control.tracking_env import TrackingEnv


@functools.lru_cache(maxsize=4)
def default_centring_policy(seed: int = 0, threshold: float = 0.1, alpha: float = 0.1,
                            gamma: float = 0.8) -> QLearner:
    """A Q-policy for the seed's 5 states, learnt with a simulated teacher on the
    abstract tracking env (a few milliseconds) with learning rate ``alpha`` and
    discount ``gamma``; cached per argument set.

    Raises RuntimeError if the greedy policy did not become optimal.
    """
    env = TrackingEnv(threshold=threshold)
    model = SeedStateModel(threshold=threshold)
    learner = QLearner(seed=seed, alpha=alpha, gamma=gamma)
    teacher = SimulatedTeacher(threshold=threshold, budget=200, seed=seed)
    result = train_until_optimal(env, learner, model, teacher=teacher, seed=seed)
    if not result.optimal:
        raise RuntimeError(f"centring policy not optimal after {result.episodes} episodes")
    return learner


__all__ = ["default_centring_policy"]
