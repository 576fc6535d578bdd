"""A person's words guide and reward the tracking Q-learning (seed 000 §2D).

While the robot centres an object in its arm camera, the person says:

- a direction, ``"left"``, ``"right"``, ``"up"``, ``"down"`` (or ``"catch"``),
  and Arabic ``يسار يمين فوق تحت`` (``امسك``): *guidance*, the learner
  picks that action (seed step 8). The words name the arm's motions as the
  seed's actions do (:class:`~teachbot.control.qlearning.Action`: LEFT turns
  the arm to the robot's left, UP reaches out);
- ``"good"`` / ``"bad"`` (``جيد`` / ``سيء``): the *reward* of the last action,
  +1 / -1 (silence is 0);
- ``"stop"`` (``توقف``): the person ends the session.

Why the words and not the seed's reward table: the table rewards action k in
state k, so whatever Q-learning learns from it is the diagonal, the same as the
fixed rule ``Action(state)``; it can never learn how this robot's camera is
mounted. A person judging what *happened* ("good": the object moved towards
the centre) rewards the move that works for this mounting, so the table learns
the mapping from image state to arm motion; it is the diagonal only when the
camera is mounted so that it is (:func:`optimal_actions`).

Everything here is pure: the environment is duck-typed (``reset``/``step``
like gymnasium, plus ``true_offset()`` and ``action_effects()`` for the
scripted teacher, who knows the truth as a person watching the robot would).
"""

from __future__ import annotations

import re
import unicodedata
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from teachbot.control.qlearning import Action, QLearner, StateModel, offset_state

__all__ = [
    "WORDS",
    "Guidance",
    "GuidedLog",
    "MountedStateModel",
    "WordTeacher",
    "interpret",
    "optimal_actions",
    "run_guided_episode",
]

Language = Literal["en", "ar"]

#: Every accepted word, normalised, with what it means.
WORDS: dict[str, tuple[str, Any]] = {
    "left": ("action", Action.LEFT), "right": ("action", Action.RIGHT),
    "up": ("action", Action.UP), "down": ("action", Action.DOWN),
    "catch": ("action", Action.CATCH), "grab": ("action", Action.CATCH),
    "good": ("reward", 1.0), "bad": ("reward", -1.0),
    "stop": ("stop", True),
    "يسار": ("action", Action.LEFT), "يمين": ("action", Action.RIGHT),
    "فوق": ("action", Action.UP), "تحت": ("action", Action.DOWN),
    "امسك": ("action", Action.CATCH),
    "جيد": ("reward", 1.0), "سيء": ("reward", -1.0),
    "توقف": ("stop", True),
}

#: What the scripted teacher says, per language (keys: actions, "good", "bad", "stop").
SAY: dict[str, dict[Any, str]] = {
    "en": {Action.LEFT: "left", Action.RIGHT: "right", Action.UP: "up", Action.DOWN: "down",
           Action.CATCH: "catch", "good": "good", "bad": "bad", "stop": "stop"},
    "ar": {Action.LEFT: "يسار", Action.RIGHT: "يمين", Action.UP: "فوق", Action.DOWN: "تحت",
           Action.CATCH: "امسك", "good": "جيد", "bad": "سيء", "stop": "توقف"},
}

_DIACRITICS = re.compile("[\u064b-\u0652\u0670\u0640]")  # harakat, dagger alef, tatweel


def _normalise(token: str) -> str:
    token = unicodedata.normalize("NFC", token).lower()
    token = _DIACRITICS.sub("", token)
    folds: dict[str, str | int | None] = {"أ": "ا", "إ": "ا", "آ": "ا", "ى": "ي", "ئ": "ء"}
    token = token.translate(str.maketrans(folds))
    for prefix in ("لل", "ال"):  # "لليسار", "اليسار" -> "يسار"
        if token.startswith(prefix) and token[len(prefix):] in WORDS:
            return token[len(prefix):]
    if token.endswith("ا") and token[:-1] in WORDS:  # adverbial "يسارا"
        return token[:-1]
    return token


@dataclass(frozen=True)
class Guidance:
    """What one utterance said: a suggested action, a reward, and/or stop."""

    action: Action | None = None
    reward: float | None = None
    stop: bool = False


def interpret(text: str) -> Guidance:
    """The guidance in ``text`` (English or Arabic, any case, punctuation ignored).

    Raises
    ------
    ValueError
        No guidance word in ``text``, or two that disagree (``"left right"``,
        ``"good bad"``); the message lists the accepted words.
    """
    if not isinstance(text, str):
        raise ValueError(f"guidance must be text, got {type(text).__name__}")
    tokens = [_normalise(t) for t in re.split(r"[\s,.;:!?،؛؟]+", text) if t]
    found: dict[str, set[Any]] = {"action": set(), "reward": set(), "stop": set()}
    for token in tokens:
        if token in WORDS:
            kind, value = WORDS[token]
            found[kind].add(value)
    accepted = ", ".join(WORDS)
    if not any(found.values()):
        raise ValueError(f"no guidance word in {text!r}; accepted words: {accepted}")
    for kind in ("action", "reward"):
        if len(found[kind]) > 1:
            raise ValueError(f"{text!r} says two different {kind}s; say one of: {accepted}")
    return Guidance(action=next(iter(found["action"]), None),
                    reward=next(iter(found["reward"]), None), stop=bool(found["stop"]))


# --- the truth a teacher judges by --------------------------------------------------------------


def optimal_actions(effects: Mapping[Action, tuple[float, float]]) -> dict[int, Action]:
    """The right action of each seed state, given each move's effect on ``(ex, ey)``.

    ``effects[a]`` is the change of the object's image offset when move ``a``
    is made (its direction is what counts). State 1 (object right, ``ex > th``)
    needs the move that lowers ``ex`` most, 2 the one that raises it, 3 / 4 the
    same for ``ey``; state 5 needs CATCH. With the default arm camera this is
    ``{1: LEFT, 2: RIGHT, 3: UP, 4: DOWN, 5: CATCH}``, the seed's diagonal.
    """
    moves = [a for a in (Action.LEFT, Action.RIGHT, Action.UP, Action.DOWN) if a in effects]
    if len(moves) < 4:
        raise ValueError(f"need the effect of all four moves, got {sorted(effects)}")

    def best(axis: int, sign: float) -> Action:
        return max(moves, key=lambda a: sign * float(effects[a][axis]))

    return {1: best(0, -1.0), 2: best(0, 1.0), 3: best(1, -1.0), 4: best(1, 1.0), 5: Action.CATCH}


@dataclass(frozen=True)
class MountedStateModel:
    """The seed's five states, with the right action per state from the camera
    mounting (:func:`optimal_actions`) rather than the diagonal: for judging
    whether a learned greedy policy is optimal
    (:func:`~teachbot.control.qlearning.greedy_is_optimal`).
    """

    threshold: float
    right_action: Mapping[int, Action]
    n_states: int = 5

    def __call__(self, observation: Any) -> int:
        ex, ey, *_ = observation
        return offset_state(ex, ey, threshold=self.threshold)

    def acceptable_actions(self, state: int) -> frozenset[Action]:
        return frozenset({self.right_action[state]})


@dataclass
class WordTeacher:
    """A scripted person who watches the robot and speaks guidance words.

    Suggests the right move (by the truth: :func:`optimal_actions` of the
    env's ``action_effects()``) while ``budget`` lasts, with chance
    ``probability`` per step and ``accuracy``; judges every action ``"good"`` when it
    moved the object towards the centre along its worst axis (or caught it in
    the dead band), else ``"bad"``.

    Parameters
    ----------
    threshold : float
        The dead band the teacher judges by.
    budget : int or None
        Most suggestions over the teacher's life (None: unlimited; 0: judge only).
    probability, accuracy : float
    language : {"en", "ar"}
    seed : int
    """

    threshold: float = 0.1
    budget: int | None = 20
    probability: float = 1.0
    accuracy: float = 1.0
    language: Language = "en"
    seed: int = 0
    said: list[str] = field(default_factory=list)
    given: int = 0

    def __post_init__(self) -> None:
        if self.language not in SAY:
            raise ValueError(f"language must be 'en' or 'ar', got {self.language!r}")
        if self.budget is not None and self.budget < 0:
            raise ValueError(f"budget must be >= 0 or None, got {self.budget!r}")
        self._rng = np.random.default_rng(self.seed)

    def _say(self, key: Any) -> str:
        word = SAY[self.language][key]
        self.said.append(word)
        return word

    def suggest(self, offset: tuple[float, float], right: Mapping[int, Action]) -> str | None:
        """A direction word for the true ``offset``, or None (silent / budget spent)."""
        if self.budget is not None and self.given >= self.budget:
            return None
        if self._rng.random() >= self.probability:
            return None
        action = right[offset_state(*offset, threshold=self.threshold)]
        if self._rng.random() >= self.accuracy:
            others = [a for a in Action if a != action]
            action = others[int(self._rng.integers(len(others)))]
        self.given += 1
        return self._say(action)

    def judge(self, before: tuple[float, float], after: tuple[float, float], action: Action,
              outcome: str) -> str:
        """"good" or "bad" for ``action``, seen as the object's true offset before and after."""
        state = offset_state(*before, threshold=self.threshold)
        if action is Action.CATCH or state == 5:
            return self._say("good" if (action is Action.CATCH and outcome == "caught")
                             else "bad")
        axis = 0 if state in (1, 2) else 1
        better = abs(after[axis]) < abs(before[axis]) - 1e-4 and outcome != "lost"
        return self._say("good" if better else "bad")


@dataclass
class GuidedLog:
    steps: int = 0
    total_reward: float = 0.0
    guided_steps: int = 0
    outcome: str = "truncated"
    stopped: bool = False
    words: list[str] = field(default_factory=list)
    right_action: dict[int, Action] = field(default_factory=dict)
    """The mounting's right action per state this episode (the truth the teacher used)."""


def run_guided_episode(
    env: Any,
    learner: QLearner,
    model: StateModel,
    teacher: WordTeacher | None = None,
    *,
    hear: Any = None,
    learn: bool = True,
    seed: int | None = None,
) -> GuidedLog:
    """One episode of seed 000 steps 2-14 with the reward and guidance in words.

    Each step: the teacher may say a direction (the learner then takes it,
    step 8; else it picks by Q, step 10); the action is made; the teacher says
    "good" or "bad", which is the reward of step 14 (the env's own reward is
    not used). ``hear(kind, context)`` may replace the scripted teacher (a
    person at a prompt or a microphone): it is called with ``kind`` "suggest"
    (context: the true offset) before each action and "judge" (context: offsets
    before and after, the action, the outcome) after it, and returns an
    utterance or None. Every utterance goes through :func:`interpret`, so
    "stop" / "توقف" ends the episode at once (outcome ``"stopped"``).
    """
    observation, _ = env.reset(seed=seed)
    right = optimal_actions(env.action_effects())
    log = GuidedLog(right_action=right)
    state = model(observation)
    while True:
        offset = env.true_offset()
        said = (hear("suggest", {"offset": offset}) if hear is not None
                else teacher.suggest(offset, right) if teacher is not None else None)
        guidance = _hear(said, log)
        if guidance is not None and guidance.stop:
            log.stopped, log.outcome = True, "stopped"
            return log
        suggested = guidance.action if guidance is not None else None
        log.guided_steps += suggested is not None
        action = learner.select(state, suggested)
        observation, _, terminated, truncated, info = env.step(int(action))
        after = env.true_offset()
        said = (hear("judge", {"before": offset, "after": after, "action": action,
                               "outcome": info["outcome"]}) if hear is not None
                else teacher.judge(offset, after, action, info["outcome"])
                if teacher is not None else None)
        judgement = _hear(said, log)
        reward = judgement.reward if judgement is not None and judgement.reward else 0.0
        next_state = model(observation)
        if learn:
            learner.update(state, action, reward, next_state, terminal=terminated)
        log.steps += 1
        log.total_reward += reward
        state = next_state
        if judgement is not None and judgement.stop:
            log.stopped, log.outcome = True, "stopped"
            return log
        if terminated or truncated:
            log.outcome = str(info.get("outcome", "terminated" if terminated else "truncated"))
            return log


def _hear(said: str | None, log: GuidedLog) -> Guidance | None:
    if said is None:
        return None
    log.words.append(said)
    return interpret(said)
