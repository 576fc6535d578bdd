"""Interactive Q-learning of the tracking skill (seed 000 §2D): the work behind
``teachbot train-tracking``.

:func:`train_tracking` trains on the abstract tracking environment (a person
or a simulated teacher suggests moves) or, with ``sim``, in the MuJoCo
simulator where the teacher's *words* are guidance and reward
(:mod:`teachbot.control.guidance`); then it measures the greedy policy on
unseen episodes. :func:`keep_learner` writes the table to a file and/or the
knowledge store. The command parses, asks the person and prints.
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Literal, TextIO

import numpy as np
from tqdm import tqdm

from teachbot.control.qlearning import (
    Action,
    FineStateModel,
    PromptTeacher,
    QLearner,
    SeedStateModel,
    SimulatedTeacher,
    evaluate_policy,
    greedy_is_optimal,
    run_episode,
)
from teachbot.control.tracking_env import TrackingEnv

__all__ = [
    "QLearner",
    "TrackingTraining",
    "TrainingRun",
    "check_guidance",
    "keep_learner",
    "new_learner",
    "train_tracking",
]

TEACHERS = ("prompt", "simulated", "none")
STATE_MODELS = ("seed", "fine")


@dataclass(frozen=True)
class TrackingTraining:
    """Options of one training run (the defaults are the command's).

    ``budget`` None is unlimited suggestions; ``test_episodes`` None is 100 on the
    abstract environment and 3 scenes in the simulator.
    """

    teacher: str = "simulated"
    episodes: int = 30
    budget: int | None = 20
    probability: float = 1.0
    states: str = "seed"
    alpha: float = 0.1
    threshold: float = 0.1
    max_steps: int = 50
    test_episodes: int | None = None
    sim: bool = False
    camera_roll: float = 0.0
    language: Literal["en", "ar"] = "en"
    seed: int = 0

    def __post_init__(self) -> None:
        if self.episodes < 1 or (self.test_episodes or 1) < 1 or self.max_steps < 1:
            raise ValueError("--episodes, --test-episodes and --max-steps must be positive")
        if self.teacher not in TEACHERS:
            raise ValueError(f"teacher {self.teacher!r}: one of {', '.join(TEACHERS)} is accepted")
        if self.states not in STATE_MODELS:
            raise ValueError(f"states {self.states!r}: one of {', '.join(STATE_MODELS)} "
                             "is accepted")
        if self.language not in ("en", "ar"):
            raise ValueError(f"language {self.language!r}: en or ar is accepted")
        if self.sim and self.states != "seed":
            raise ValueError("--sim learns the seed's 5 states only")

    @property
    def n_states(self) -> int:
        """States of the chosen model (the seed's 5, or the fine 5x5x2)."""
        return 5 if self.sim or self.states == "seed" else FineStateModel(self.threshold).n_states


@dataclass
class TrainingRun:
    """The trained learner and the result the command prints (``result`` is JSON-able)."""

    learner: QLearner
    result: dict[str, Any] = field(default_factory=dict)


def new_learner(config: TrackingTraining) -> QLearner:
    """An untrained learner for ``config``'s state model."""
    if config.sim:  # the simulator's discount, as the guided runs use
        from teachbot.robot.sim.guided import GuidedSimConfig

        return QLearner(config.n_states, alpha=config.alpha, gamma=GuidedSimConfig().gamma,
                        seed=config.seed)
    return QLearner(config.n_states, alpha=config.alpha, seed=config.seed)


def check_guidance(text: str) -> None:
    """Raise ValueError (saying the accepted words) unless ``text`` is guidance."""
    from teachbot.control.guidance import interpret

    interpret(text)


def train_tracking(config: TrackingTraining, learner: QLearner | None = None, *,
                   ask: Callable[[str], str] | None = None,
                   hear: Callable[[str, dict[str, Any]], str | None] | None = None,
                   output: TextIO | None = None, quiet: bool = False) -> TrainingRun:
    """Train ``learner`` (a new one when None) as ``config`` says and test it.

    Parameters
    ----------
    ask
        The person at the prompt on the abstract environment: shown the arm
        camera's view and a question, returns their line (raise EOFError to stop).
    hear
        The person at the prompt in the simulator: ``hear(kind, context)`` returns
        their words (``kind`` "suggest" or "judge"), or None for no guidance.
    output
        Where the prompt teacher writes (default stderr).
    """
    learner = learner if learner is not None else new_learner(config)
    if config.sim:
        return _train_sim(config, learner, hear, quiet)
    return _train_abstract(config, learner, ask, output or sys.stderr, quiet)


def _train_abstract(config: TrackingTraining, learner: QLearner,
                    ask: Callable[[str], str] | None, output: TextIO, quiet: bool) -> TrainingRun:
    prompt = config.teacher == "prompt"
    tests = config.test_episodes or 100
    model = (SeedStateModel(threshold=config.threshold) if config.states == "seed"
             else FineStateModel(threshold=config.threshold))
    env = TrackingEnv(threshold=config.threshold, max_steps=config.max_steps,
                      render_mode="ansi" if prompt else None)
    teacher: PromptTeacher | SimulatedTeacher | None = None
    if prompt:
        if ask is None:
            raise ValueError("the prompt teacher needs a person: give ask")
        person = ask

        def shown(question: str) -> str:  # the arm camera's view before each question
            return person(str(env.render()) + question)

        teacher = PromptTeacher(input_fn=shown, output=output, budget=config.budget)
    elif config.teacher == "simulated":
        teacher = SimulatedTeacher(threshold=config.threshold, budget=config.budget,
                                   probability=config.probability, seed=config.seed + 1)
    outcomes: dict[str, int] = {}
    first_optimal = None
    for episode in tqdm(range(1, config.episodes + 1), desc="training", file=sys.stderr,
                        disable=quiet or prompt):
        if prompt:
            print(f"--- episode {episode} ---", file=output)
        log = run_episode(env, learner, model, teacher=teacher,
                          seed=config.seed * 100_003 + episode)
        outcomes[log.outcome] = outcomes.get(log.outcome, 0) + 1
        if prompt:
            print(f"episode {episode}: {log.outcome} after {log.steps} steps", file=output)
        if first_optimal is None and greedy_is_optimal(learner, model):
            first_optimal = episode
        if isinstance(teacher, PromptTeacher) and teacher.stopped:
            break
    scores = evaluate_policy(TrackingEnv(threshold=config.threshold, max_steps=config.max_steps),
                             learner, model, episodes=tests)
    result = {
        "states": config.states, "teacher": config.teacher,
        "episodes": sum(outcomes.values()), "training_outcomes": outcomes,
        "guidance_given": getattr(teacher, "given", 0),
        "first_optimal_episode": first_optimal,
        "greedy_optimal": greedy_is_optimal(learner, model),
        "test_episodes": tests,
        "test": scores, "q": np.round(learner.q, 3).tolist(),
    }
    return TrainingRun(learner, result)


def _train_sim(config: TrackingTraining, learner: QLearner,
               hear: Callable[[str, dict[str, Any]], str | None] | None,
               quiet: bool) -> TrainingRun:
    from teachbot.control.guidance import MountedStateModel, WordTeacher, run_guided_episode
    from teachbot.robot.sim.guided import GuidedSimConfig, greedy_catch_rate, make_env

    sim = GuidedSimConfig(camera_roll=config.camera_roll, budget=config.budget,
                          language=config.language, threshold=config.threshold,
                          alpha=config.alpha, max_steps=config.max_steps)
    teacher = (WordTeacher(threshold=config.threshold, budget=config.budget,
                           language=config.language, seed=config.seed + 1)
               if config.teacher != "none" else WordTeacher(threshold=config.threshold, budget=0,
                                                            language=config.language))
    if config.teacher != "prompt":
        hear = None
    env = make_env(sim)
    model = MountedStateModel(config.threshold, {k: Action(k) for k in range(1, 6)})
    outcomes: dict[str, int] = {}
    first_optimal, words = None, 0
    try:
        for episode in tqdm(range(1, config.episodes + 1), desc="training", file=sys.stderr,
                            disable=quiet or config.teacher == "prompt"):
            log = run_guided_episode(env, learner, model, teacher, hear=hear,
                                     seed=config.seed * 100_003 + episode)
            model = MountedStateModel(config.threshold, log.right_action)
            outcomes[log.outcome] = outcomes.get(log.outcome, 0) + 1
            words += len(log.words)
            if first_optimal is None and greedy_is_optimal(learner, model):
                first_optimal = episode
            if log.stopped:
                break
        tests = list(range(900_000, 900_000 + (config.test_episodes or 3)))
        scores = greedy_catch_rate(learner, sim, tests, env=env)
    finally:
        env.close()
    result = {"sim": True, "camera_roll": config.camera_roll, "teacher": config.teacher,
              "language": config.language, "episodes": sum(outcomes.values()),
              "training_outcomes": outcomes, "words_heard": words,
              "first_optimal_episode": first_optimal,
              "greedy_optimal": greedy_is_optimal(learner, model),
              "right_action": {k: v.name for k, v in model.right_action.items()},
              "test_scenes": len(tests),
              "test": scores, "q": np.round(learner.q, 3).tolist()}
    return TrainingRun(learner, result)


def keep_learner(learner: QLearner, *, out: str | None = None, memory: str | None = None,
                 db_url: str | None = None, meta: dict[str, Any] | None = None) -> list[str]:
    """Write the table to ``out`` (.json/.npz) and/or the store at ``db_url`` as ``memory``.

    Returns the places written. Raises ValueError naming the place that failed.
    """
    places = []
    if out:
        try:
            learner.save(out)
        except (OSError, ValueError) as exc:
            raise ValueError(f"cannot save {out}: {exc}") from exc
        places.append(out)
    if memory:
        from teachbot.knowledge.store import KnowledgeStore

        if not db_url:
            raise ValueError(f"keeping the table as {memory!r} needs the memory's URL")
        try:
            with KnowledgeStore(db_url) as store:
                store.save_policy(memory, learner.to_table(), {**learner.options(), **(meta or {})})
        except Exception as exc:  # the store names what was wrong
            raise ValueError(f"cannot keep the table in {db_url}: {exc}") from exc
        places.append(f"{db_url} policy {memory!r}")
    return places
