"""Guided Q-learning in the simulator (issue 10 §7, seed 000 §2D).

The robot centres an object in its simulated arm camera
(:class:`~teachbot.robot.sim.tracking_env.SimTrackingEnv`) while a scripted
person (:class:`~teachbot.control.guidance.WordTeacher`) says where to move
("left", "يمين" ...) and whether the move was good ("good" / "سيء"): the
words are the guidance and the reward (:func:`~teachbot.control.guidance.run_guided_episode`).

:func:`train_guided` trains one learner until its greedy policy is optimal
for the camera as mounted (the truth: :func:`~teachbot.control.guidance.optimal_actions`
of the measured move effects); :func:`greedy_catch_rate` runs a learned (or
fixed) policy without learning on other scenes.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from teachbot.control.guidance import (
    MountedStateModel,
    WordTeacher,
    run_guided_episode,
)
from teachbot.control.qlearning import Action, QLearner, greedy_is_optimal, run_episode
from teachbot.robot.sim.tracking_env import SimTrackingEnv

__all__ = ["GuidedRun", "GuidedSimConfig", "greedy_catch_rate", "make_env", "train_guided"]


@dataclass(frozen=True)
class GuidedSimConfig:
    """One guided-learning set-up in the simulator.

    Attributes
    ----------
    camera_roll : float
        Degrees the arm camera is turned from its default mounting.
    budget : int or None
        Direction words the teacher may say over the run (0: rewards only,
        i.e. unguided; None: unlimited).
    language : {"en", "ar"}
        The teacher's language.
    max_episodes : int
        Training episodes before giving up.
    threshold : float
        Dead band of state 5.
    alpha, gamma : float
        Q-learning rates.
    arm_size : (int, int)
        Arm camera resolution (small is fast).
    max_steps : int
        Steps per episode.
    """

    camera_roll: float = 0.0
    budget: int | None = 20
    language: str = "en"
    max_episodes: int = 40
    threshold: float = 0.1
    alpha: float = 0.1
    gamma: float = 0.8
    arm_size: tuple[int, int] = (96, 72)
    max_steps: int = 30
    world_options: dict[str, Any] = field(default_factory=dict)


@dataclass
class GuidedRun:
    """The outcome of :func:`train_guided`."""

    episodes: int
    """Episodes until the greedy policy was optimal (``max_episodes`` if never)."""
    optimal: bool
    steps: int
    """Actions made, i.e. judgements the person gave."""
    guidance: int
    """Direction words the learner followed."""
    learner: QLearner
    right_action: dict[int, Action]
    words: list[str]
    history: list[dict[str, Any]] = field(default_factory=list)
    """Per episode: ``episode``, ``steps``, ``reward`` (sum of the person's +1/-1),
    ``guided`` (direction words followed), ``outcome``, ``optimal`` (greedy policy
    optimal after it): the learning curve."""


def make_env(config: GuidedSimConfig) -> SimTrackingEnv:
    """The MuJoCo tracking env of ``config`` (close it when done)."""
    options = {**config.world_options, "arm_camera_roll": config.camera_roll}
    return SimTrackingEnv(threshold=config.threshold, max_steps=config.max_steps,
                          arm_size=config.arm_size, world_options=options)


def train_guided(config: GuidedSimConfig, seed: int, *, env: SimTrackingEnv | None = None,
                 learner: QLearner | None = None) -> GuidedRun:
    """Train a learner with the scripted teacher until its greedy policy is optimal.

    Episode ``k`` uses scene seed ``seed * 100_003 + k`` (repeatable); the
    optimum is judged against the mounting's right actions, measured in the
    first episode's scene.
    """
    own = env is None
    env = env or make_env(config)
    try:
        learner = learner or QLearner(alpha=config.alpha, gamma=config.gamma, seed=seed)
        teacher = WordTeacher(threshold=config.threshold, budget=config.budget,
                              language=config.language, seed=10_000 + seed)
        # the states do not depend on the mounting; the right actions do (first episode's)
        model = MountedStateModel(config.threshold, {k: Action(k) for k in range(1, 6)})
        steps = guidance = 0
        history: list[dict[str, Any]] = []
        for episode in range(1, config.max_episodes + 1):
            log = run_guided_episode(env, learner, model, teacher,
                                     seed=seed * 100_003 + episode)
            if episode == 1:
                model = MountedStateModel(config.threshold, log.right_action)
            steps += log.steps
            guidance += log.guided_steps
            optimal = greedy_is_optimal(learner, model)
            history.append({"episode": episode, "steps": log.steps, "reward": log.total_reward,
                            "guided": log.guided_steps, "outcome": log.outcome,
                            "optimal": optimal})
            if optimal:
                return GuidedRun(episode, True, steps, guidance, learner,
                                 dict(model.right_action), teacher.said, history)
        return GuidedRun(config.max_episodes, False, steps, guidance, learner,
                         dict(model.right_action), teacher.said, history)
    finally:
        if own:
            env.close()


class _Rule:
    """A fixed policy ``state -> action`` behind the learner's ``greedy`` interface."""

    def __init__(self, table: dict[int, Action]) -> None:
        self.table = table

    def greedy(self, state: int) -> Action:
        return self.table[state]


def greedy_catch_rate(policy: QLearner | dict[int, Action], config: GuidedSimConfig,
                      seeds: list[int], *, env: SimTrackingEnv | None = None) -> dict[str, float]:
    """Run ``policy`` greedily (no learning) on the scenes of ``seeds``: catch rate and steps.

    ``policy`` is a learner or a fixed table ``{state: action}`` (e.g. the
    seed's diagonal ``{k: Action(k)}``).
    """
    own = env is None
    env = env or make_env(config)
    actor = _Rule(policy) if isinstance(policy, dict) else policy
    model = MountedStateModel(config.threshold, {k: Action(k) for k in range(1, 6)})
    outcomes: dict[str, int] = {}
    steps = []
    try:
        for s in seeds:
            log = run_episode(env, actor, model, learn=False, greedy=True, seed=s)
            outcomes[log.outcome] = outcomes.get(log.outcome, 0) + 1
            if log.outcome == "caught":
                steps.append(log.steps)
    finally:
        if own:
            env.close()
    n = max(len(seeds), 1)
    return {"catch_rate": outcomes.get("caught", 0) / n,
            "mean_steps": float(np.mean(steps)) if steps else float("nan"),
            **{f"outcome_{k}": v / n for k, v in sorted(outcomes.items())}}
