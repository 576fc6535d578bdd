"""Interactive Q-learning with human guidance (seed 000 §2D, steps 1-15).

States come from the object's offset ``(ex, ey)`` from the arm camera's
centre, actions move the arm, and a teacher may *guide* a step by suggesting
an action: the learner then picks at random among the actions that contain
the suggestion (step 8); without guidance it picks at random weighted by its
Q values (step 10). Every step updates

    Q[s, a] <- Q[s, a] + alpha (r + gamma max_a' Q[s', a'] - Q[s, a])

with ``gamma = 0.8`` as in the seed.

Offsets and their sign convention
---------------------------------
``ex`` and ``ey`` are the object's centre minus the image centre, divided by
half the image width and height (so both lie in [-1, 1] while the object is
in view); ``+x`` is image right, ``+y`` image down. Action names are the
seed's; what they *do* follows its reward table: action 1 (LEFT) is the right
move in state 1 (``ex > threshold``), so LEFT reduces ``ex``, RIGHT increases
it, UP reduces ``ey``, DOWN increases it. A robot maps them to joint motions
with whatever sign its camera mounting needs.

The seed's overlapping states
-----------------------------
The seed lists state 1 ``ex > th``, 2 ``ex < th``, 3 ``ey > th``, 4 ``ey < th``,
5 ``ex = th and ey = th``. Read literally they overlap (every offset satisfies
1 or 2) and state 5 is a measure-zero line. :func:`offset_state` resolves it:

- state 5 when the object is inside the dead band, ``|ex| <= th`` and
  ``|ey| <= th`` (the seed's "= threshold" read as "within threshold");
- otherwise the axis with the larger ``|offset|`` decides (ties go to x), and
  its sign picks 1/2 (``ex > 0`` / ``ex < 0``) or 3/4 (``ey > 0`` / ``ey < 0``),
  i.e. "2: ex < -th", "4: ey < -th".

Correcting the dominant axis first also moves the object toward the centre
fastest with unit steps.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from enum import IntEnum
from pathlib import Path
from typing import Any, Literal, Protocol, TextIO

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "SEED_REWARD",
    "SEED_TRAINER_Q",
    "Action",
    "EpisodeLog",
    "FineStateModel",
    "PromptTeacher",
    "QLearner",
    "SeedStateModel",
    "SimulatedTeacher",
    "correct_action",
    "evaluate_policy",
    "greedy_is_optimal",
    "offset_state",
    "optimality_trace",
    "run_episode",
    "train_until_optimal",
]


class Action(IntEnum):
    """The seed's five arm actions (numbered as in seed 000 §2D)."""

    LEFT = 1
    RIGHT = 2
    UP = 3
    DOWN = 4
    CATCH = 5


SEED_REWARD: NDArray[np.int_] = np.array(
    [
        [1, -1, -1, -1, 0],
        [-1, 1, -1, -1, 0],
        [-1, -1, 1, -1, 0],
        [-1, -1, -1, 1, 0],
        [-1, -1, -1, -1, 1],
    ]
)
"""Seed 000 reward table ``R[state - 1, action - 1]``."""
SEED_REWARD.setflags(write=False)

SEED_TRAINER_Q: dict[str, NDArray[np.float64]] = {
    "trainer 1": np.array(
        [[2, 0, -1, 0, 0], [0, 3, 0, 0, 0], [2, 0, 3, 2, 2], [0, 0, 0, 1, 0], [0, 0, 0, 0, 4]],
        dtype=float,
    ),
    # The text lost the first column of trainer 2's table; every printed row has four
    # values, and a stray "12" fits the first row's diagonal, so that column is 12, 0, 0, 0, 0.
    "trainer 2": np.array(
        [[12, 0, 1, 0, -1], [0, 12, 0, 0, 0], [0, 0, 10, 0, -1], [0, 0, 0, 8, 0], [0, 0, 0, 0, 11]],
        dtype=float,
    ),
}
"""Seed 000's Q tables after training by two trainers (``q[state - 1, action - 1]``)."""

GAMMA = 0.8


def offset_state(ex: float, ey: float, *, threshold: float) -> int:
    """The seed's state 1-5 of an object offset (see the module notes for overlaps).

    Parameters
    ----------
    ex, ey : float
        Object centre minus image centre, any consistent unit.
    threshold : float, keyword-only
        Dead-band half width in the same unit (positive).
    """
    ex, ey, threshold = _finite("ex", ex), _finite("ey", ey), _finite("threshold", threshold)
    if threshold <= 0:
        raise ValueError(f"threshold must be positive, got {threshold!r}")
    if abs(ex) <= threshold and abs(ey) <= threshold:
        return 5
    if abs(ex) >= abs(ey):
        return 1 if ex > 0 else 2
    return 3 if ey > 0 else 4


def correct_action(ex: float, ey: float, *, threshold: float) -> Action:
    """The action the seed's reward table rewards for this offset (what a good teacher says)."""
    return Action(offset_state(ex, ey, threshold=threshold))


def _finite(name: str, value: Any) -> float:
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(number):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return number


# --- state models ----------------------------------------------------------------------------


class StateModel(Protocol):
    """Maps an observation ``(ex, ey, distance)`` to a state number 1..n_states."""

    @property
    def n_states(self) -> int: ...

    def __call__(self, observation: Iterable[float]) -> int: ...

    def acceptable_actions(self, state: int) -> frozenset[Action]: ...


@dataclass(frozen=True)
class SeedStateModel:
    """The seed's five states (:func:`offset_state`); distance is ignored."""

    threshold: float = 0.1
    n_states: int = 5

    def __call__(self, observation: Iterable[float]) -> int:
        ex, ey, *_ = observation
        return offset_state(ex, ey, threshold=self.threshold)

    def acceptable_actions(self, state: int) -> frozenset[Action]:
        """Actions an optimal greedy policy may take in ``state`` (the reward table's +1)."""
        return frozenset({Action(state)})


@dataclass(frozen=True)
class FineStateModel:
    """A finer state model: ``bins`` offset bins per axis times ``distance_bins``.

    The centre bin of each axis is the dead band ``[-threshold, threshold]``;
    the rest of ``[-1, 1]`` is split evenly on each side. Distance in [0, 1] is
    split evenly into ``distance_bins``. States are numbered from 1.
    """

    threshold: float = 0.1
    bins: int = 5
    distance_bins: int = 2
    n_states: int = field(init=False)

    def __post_init__(self) -> None:
        if self.bins < 3 or self.bins % 2 == 0:
            raise ValueError(f"bins must be an odd number >= 3, got {self.bins!r}")
        if self.distance_bins < 1:
            raise ValueError(f"distance_bins must be >= 1, got {self.distance_bins!r}")
        if not 0 < self.threshold < 1:
            raise ValueError(f"threshold must be in (0, 1), got {self.threshold!r}")
        object.__setattr__(self, "n_states", self.bins * self.bins * self.distance_bins)

    def _axis_bin(self, e: float) -> int:
        side = self.bins // 2
        if abs(e) <= self.threshold:
            return side
        width = (1.0 - self.threshold) / side
        k = min(side - 1, int((abs(e) - self.threshold) / width))
        return side + 1 + k if e > 0 else side - 1 - k

    def __call__(self, observation: Iterable[float]) -> int:
        ex, ey, distance, *_ = observation
        bx, by = self._axis_bin(float(ex)), self._axis_bin(float(ey))
        bd = min(self.distance_bins - 1, max(0, int(float(distance) * self.distance_bins)))
        return 1 + (bd * self.bins + by) * self.bins + bx

    def acceptable_actions(self, state: int) -> frozenset[Action]:
        """Any move that reduces a non-centred axis; CATCH only in the centre cell."""
        index = state - 1
        bx = index % self.bins
        by = (index // self.bins) % self.bins
        side = self.bins // 2
        moves = set()
        if bx > side:
            moves.add(Action.LEFT)
        if bx < side:
            moves.add(Action.RIGHT)
        if by > side:
            moves.add(Action.UP)
        if by < side:
            moves.add(Action.DOWN)
        return frozenset(moves or {Action.CATCH})


# --- the learner -----------------------------------------------------------------------------

Selection = Literal["q_weighted", "epsilon_greedy"]


class QLearner:
    """Tabular Q-learning with the seed's guided action selection.

    Parameters
    ----------
    n_states : int, default 5
    n_actions : int, default 5
    alpha : float, keyword-only
        Learning rate in (0, 1]. The seed gives none; 0.1 by default because
        the seed's states alias near and far offsets (not Markov), and larger
        rates let the last few returns flip the greedy action (measured in
        docs/EVALUATION.md, Control).
    gamma : float, keyword-only
        Discount, 0.8 in the seed.
    selection : {"q_weighted", "epsilon_greedy"}, keyword-only
        Unguided choice: ``"q_weighted"`` is the seed's "random selection
        weighted by Q" as a Boltzmann (softmax) draw at ``temperature``;
        ``"epsilon_greedy"`` is the stated variant (random with probability
        ``epsilon``, else greedy with random tie-breaks).
    temperature, epsilon : float, keyword-only
    seed : int or numpy Generator, keyword-only

    Attributes
    ----------
    q : ndarray, shape (n_states, n_actions)
        ``q[state - 1, action - 1]``, zeros at the start as in the seed.
    """

    def __init__(
        self,
        n_states: int = 5,
        n_actions: int = 5,
        *,
        alpha: float = 0.1,
        gamma: float = GAMMA,
        selection: Selection = "q_weighted",
        temperature: float = 0.5,
        epsilon: float = 0.2,
        seed: int | np.random.Generator | None = None,
    ) -> None:
        if n_states < 1 or n_actions < 1:
            raise ValueError(f"need >= 1 state and action, got {n_states}, {n_actions}")
        if not 0 < alpha <= 1:
            raise ValueError(f"alpha must be in (0, 1], got {alpha!r}")
        if not 0 <= gamma < 1:
            raise ValueError(f"gamma must be in [0, 1), got {gamma!r}")
        if selection not in ("q_weighted", "epsilon_greedy"):
            raise ValueError(
                f"selection must be 'q_weighted' or 'epsilon_greedy', got {selection!r}"
            )
        if temperature <= 0 or not 0 <= epsilon <= 1:
            raise ValueError(
                f"need temperature > 0 and epsilon in [0, 1], got {temperature!r}, {epsilon!r}"
            )
        self.alpha, self.gamma = float(alpha), float(gamma)
        self.selection: Selection = selection
        self.temperature, self.epsilon = float(temperature), float(epsilon)
        self.rng = seed if isinstance(seed, np.random.Generator) else np.random.default_rng(seed)
        self.q = np.zeros((n_states, n_actions))

    @property
    def n_states(self) -> int:
        return self.q.shape[0]

    def _row(self, state: int) -> int:
        if isinstance(state, bool) or not isinstance(state, int | np.integer):
            raise ValueError(f"state must be an integer 1..{self.n_states}, got {state!r}")
        if not 1 <= state <= self.n_states:
            raise ValueError(f"state must be in 1..{self.n_states}, got {state!r}")
        return int(state) - 1

    def greedy(self, state: int) -> Action:
        """The action of largest Q in ``state`` (lowest number on ties)."""
        return Action(int(np.argmax(self.q[self._row(state)])) + 1)

    def select(self, state: int, guidance: Action | Iterable[Action] | None = None) -> Action:
        """Choose an action: among ``guidance`` if given (step 8), else by Q (step 10)."""
        row = self.q[self._row(state)]
        if guidance is not None:
            options = [guidance] if isinstance(guidance, int) else sorted(set(guidance))
            if not options:
                raise ValueError("guidance must name at least one action")
            return Action(int(options[int(self.rng.integers(len(options)))]))
        if self.selection == "epsilon_greedy":
            if self.rng.random() < self.epsilon:
                return Action(int(self.rng.integers(row.size)) + 1)
            best = np.flatnonzero(row == row.max())
            return Action(int(self.rng.choice(best)) + 1)
        logits = (row - row.max()) / self.temperature
        weights = np.exp(logits)
        return Action(int(self.rng.choice(row.size, p=weights / weights.sum())) + 1)

    def update(
        self, state: int, action: int, reward: float, next_state: int, *, terminal: bool
    ) -> float:
        """Seed step 14; returns the TD error. A terminal step does not bootstrap."""
        i, j = self._row(state), int(action) - 1
        bootstrap = 0.0 if terminal else self.gamma * self.q[self._row(next_state)].max()
        target = float(reward) + bootstrap
        td = target - self.q[i, j]
        self.q[i, j] += self.alpha * td
        return float(td)

    # --- persistence (the caller chooses where; nothing is written implicitly) ---

    def to_dict(self) -> dict[str, Any]:
        return {
            "q": self.q.tolist(),
            "alpha": self.alpha,
            "gamma": self.gamma,
            "selection": self.selection,
            "temperature": self.temperature,
            "epsilon": self.epsilon,
        }

    def to_table(self) -> list[list[float]]:
        """The Q table as plain lists, ``table[state - 1][action - 1]`` (for a memory store)."""
        return [[float(v) for v in row] for row in self.q]

    def options(self) -> dict[str, Any]:
        """The learner's options as plain data (what :meth:`from_table` takes back)."""
        return {k: v for k, v in self.to_dict().items() if k != "q"}

    @classmethod
    def from_table(cls, table: Any, options: dict[str, Any] | None = None, *,
                   seed: int | np.random.Generator | None = None) -> QLearner:
        """A learner holding ``table`` (rows of finite numbers), e.g. one a memory kept.

        Raises ValueError for a table that is not a non-empty rectangle of finite
        numbers, or for unknown options.
        """
        try:
            q = np.array(table, dtype=float)
        except (TypeError, ValueError):
            raise ValueError("a Q table must be rows of numbers, got "
                             f"{type(table).__name__}") from None
        if q.ndim != 2 or q.size == 0 or not np.all(np.isfinite(q)):
            raise ValueError(f"a Q table must be a non-empty 2-D array of finite numbers, "
                             f"got shape {q.shape}")
        known = {"alpha", "gamma", "selection", "temperature", "epsilon"}
        options = dict(options or {})
        unknown = set(options) - known
        if unknown:
            raise ValueError(f"unknown Q-learner option(s) {sorted(unknown)}; known: "
                             f"{sorted(known)}")
        learner = cls(q.shape[0], q.shape[1], seed=seed, **options)
        learner.q = q
        return learner

    def save(self, path: str | Path) -> None:
        """Write the Q table and options to ``.json`` or ``.npz`` (by suffix)."""
        path = Path(path)
        if path.suffix == ".json":
            path.write_text(json.dumps(self.to_dict(), indent=1), encoding="utf-8")
        elif path.suffix == ".npz":
            options = {k: v for k, v in self.to_dict().items() if k != "q"}
            np.savez(path, q=self.q, options=json.dumps(options))
        else:
            raise ValueError(f"save path must end in .json or .npz, got {str(path)!r}")

    @classmethod
    def load(cls, path: str | Path, *, seed: int | None = None) -> QLearner:
        """Read a learner written by :meth:`save`."""
        path = Path(path)
        if path.suffix == ".json":
            data = json.loads(path.read_text(encoding="utf-8"))
            q = np.asarray(data.pop("q"), dtype=float)
        elif path.suffix == ".npz":
            with np.load(path) as archive:
                q = np.asarray(archive["q"], dtype=float)
                data = json.loads(str(archive["options"]))
        else:
            raise ValueError(f"load path must end in .json or .npz, got {str(path)!r}")
        if q.ndim != 2:
            raise ValueError(f"{path}: Q table must be 2-D, got shape {q.shape}")
        learner = cls(q.shape[0], q.shape[1], seed=seed, **data)
        learner.q = q
        return learner


def greedy_is_optimal(
    learner: QLearner, model: StateModel, states: Iterable[int] | None = None
) -> bool:
    """True when the greedy action of every state (or of ``states``) is acceptable.

    A state whose row is still all equal (never tried) does not count as learned.
    """
    for state in states if states is not None else range(1, model.n_states + 1):
        row = learner.q[state - 1]
        if np.all(row == row[0]):
            return False
        if learner.greedy(state) not in model.acceptable_actions(state):
            return False
    return True


# --- teachers --------------------------------------------------------------------------------


class Teacher(Protocol):
    def suggest(self, observation: NDArray[np.float64], state: int) -> frozenset[Action] | None: ...


class SimulatedTeacher:
    """A teacher who knows the right move and guides within a budget.

    Parameters
    ----------
    threshold : float, keyword-only
        The dead band the teacher judges by (:func:`correct_action`).
    budget : int or None, keyword-only
        Most suggestions over the teacher's life (``None``: unlimited).
    probability : float, keyword-only
        Chance of offering a suggestion at a step.
    accuracy : float, keyword-only
        Chance that a suggestion is right (otherwise a random other action).
    seed : int or Generator, keyword-only
    """

    def __init__(
        self,
        *,
        threshold: float = 0.1,
        budget: int | None = 20,
        probability: float = 1.0,
        accuracy: float = 1.0,
        seed: int | np.random.Generator | None = None,
    ) -> None:
        if budget is not None and budget < 0:
            raise ValueError(f"budget must be >= 0 or None, got {budget!r}")
        if not (0 <= probability <= 1 and 0 <= accuracy <= 1):
            raise ValueError(
                f"probability and accuracy must be in [0, 1], got {probability!r}, {accuracy!r}"
            )
        self.threshold = threshold
        self.remaining = budget
        self.probability = probability
        self.accuracy = accuracy
        self.rng = seed if isinstance(seed, np.random.Generator) else np.random.default_rng(seed)
        self.given = 0

    def suggest(self, observation: NDArray[np.float64], state: int) -> frozenset[Action] | None:
        if self.remaining is not None and self.remaining <= 0:
            return None
        if self.rng.random() >= self.probability:
            return None
        right = correct_action(observation[0], observation[1], threshold=self.threshold)
        if self.rng.random() >= self.accuracy:
            others = [a for a in Action if a != right]
            right = others[int(self.rng.integers(len(others)))]
        if self.remaining is not None:
            self.remaining -= 1
        self.given += 1
        return frozenset({right})


_KEYS = {
    "l": Action.LEFT,
    "left": Action.LEFT,
    "r": Action.RIGHT,
    "right": Action.RIGHT,
    "u": Action.UP,
    "up": Action.UP,
    "d": Action.DOWN,
    "down": Action.DOWN,
    "c": Action.CATCH,
    "catch": Action.CATCH,
}


class PromptTeacher:
    """A person at a prompt: shows the offset and reads a suggestion.

    Answers: ``l``/``r``/``u``/``d``/``c`` (or the words, or 1-5), several
    separated by spaces or commas for a set ("l u" = left or up), empty for no
    guidance, ``q`` to stop guiding. Unknown answers are asked again.
    """

    def __init__(
        self,
        *,
        input_fn: Callable[[str], str] = input,
        output: TextIO | None = None,
        budget: int | None = None,
    ) -> None:
        self.input_fn = input_fn
        self.output = output
        self.remaining = budget
        self.given = 0
        self.stopped = False

    def parse(self, answer: str) -> frozenset[Action] | None:
        """The actions in ``answer`` (None for empty); raises ValueError on unknown words."""
        words = answer.replace(",", " ").lower().split()
        if not words:
            return None
        actions = set()
        for word in words:
            if word in _KEYS:
                actions.add(_KEYS[word])
            elif word.isdigit() and 1 <= int(word) <= 5:
                actions.add(Action(int(word)))
            else:
                raise ValueError(
                    f"unknown action {word!r}; answer l, r, u, d, c, 1-5, "
                    "empty for none, or q to stop"
                )
        return frozenset(actions)

    def suggest(self, observation: NDArray[np.float64], state: int) -> frozenset[Action] | None:
        if self.stopped or (self.remaining is not None and self.remaining <= 0):
            return None
        prompt = (
            f"object offset ex={observation[0]:+.2f} ey={observation[1]:+.2f} "
            f"(state {state}); action [l/r/u/d/c, empty=none, q=quit]: "
        )
        while True:
            try:
                answer = self.input_fn(prompt)
            except EOFError:
                self.stopped = True
                return None
            if answer.strip().lower() == "q":
                self.stopped = True
                return None
            try:
                actions = self.parse(answer)
            except ValueError as exc:
                if self.output is not None:
                    print(exc, file=self.output)
                continue
            if actions is not None:
                self.given += 1
                if self.remaining is not None:
                    self.remaining -= 1
            return actions


# --- the loop of steps 1-15 ------------------------------------------------------------------


@dataclass
class EpisodeLog:
    steps: int = 0
    total_reward: float = 0.0
    guided_steps: int = 0
    outcome: str = "truncated"


def run_episode(
    env: Any,
    learner: QLearner,
    model: StateModel,
    *,
    teacher: Teacher | None = None,
    learn: bool = True,
    greedy: bool = False,
    seed: int | None = None,
) -> EpisodeLog:
    """One episode of seed 000 steps 2-14 on a gymnasium-style ``env``.

    ``env.step`` takes an :class:`Action` value (1..5) and the env reports
    ``info["outcome"]`` at the end. ``greedy=True`` runs the learned policy
    without exploration or guidance (testing); ``learn=False`` keeps Q fixed.
    """
    observation, _ = env.reset(seed=seed)
    log = EpisodeLog()
    state = model(observation)
    while True:
        if greedy:
            action = learner.greedy(state)
        else:
            guidance = teacher.suggest(observation, state) if teacher is not None else None
            log.guided_steps += guidance is not None
            action = learner.select(state, guidance)
        observation, reward, terminated, truncated, info = env.step(int(action))
        next_state = model(observation)
        if learn:
            learner.update(state, action, reward, next_state, terminal=terminated)
        log.steps += 1
        log.total_reward += float(reward)
        state = next_state
        if terminated or truncated:
            log.outcome = str(info.get("outcome", "terminated" if terminated else "truncated"))
            return log


@dataclass
class TrainingResult:
    episodes: int
    """Episodes run until the greedy policy was optimal (or the cap)."""
    steps: int
    """Actions executed, i.e. rewards the trainer had to give."""
    guidance: int
    """Steps on which the teacher's suggestion was used."""
    optimal: bool


def train_until_optimal(
    env: Any,
    learner: QLearner,
    model: StateModel,
    *,
    teacher: Teacher | None = None,
    max_episodes: int = 300,
    seed: int = 0,
) -> TrainingResult:
    """Train episode by episode until :func:`greedy_is_optimal` holds (or ``max_episodes``).

    Episode ``k`` resets the env with seed ``seed * 100_003 + k`` so that runs are repeatable.
    """
    steps = guidance = 0
    for episode in range(1, max_episodes + 1):
        log = run_episode(env, learner, model, teacher=teacher, seed=seed * 100_003 + episode)
        steps += log.steps
        guidance += log.guided_steps
        if greedy_is_optimal(learner, model):
            return TrainingResult(episode, steps, guidance, True)
    return TrainingResult(max_episodes, steps, guidance, False)


def optimality_trace(
    env: Any,
    learner: QLearner,
    model: StateModel,
    *,
    episodes: int,
    teacher: Teacher | None = None,
    seed: int = 0,
) -> tuple[list[bool], int, int]:
    """Train ``episodes`` episodes; whether the greedy policy was optimal after each.

    Returns ``(trace, steps, guidance)``. ``first = trace.index(True) + 1`` is when
    the policy was first optimal; the episode after the last ``False`` is when it
    became optimal *for good* (within this horizon). Episode seeds are those of
    :func:`train_until_optimal`, so both see the same episodes.
    """
    trace, steps, guidance = [], 0, 0
    for episode in range(1, episodes + 1):
        log = run_episode(env, learner, model, teacher=teacher, seed=seed * 100_003 + episode)
        steps += log.steps
        guidance += log.guided_steps
        trace.append(greedy_is_optimal(learner, model))
    return trace, steps, guidance


def evaluate_policy(
    env: Any, learner: QLearner, model: StateModel, *, episodes: int = 200, seed: int = 10**6
) -> dict[str, float]:
    """Run the greedy policy without learning: success rate and mean steps of caught episodes."""
    caught, steps = 0, []
    outcomes: dict[str, int] = {}
    for k in range(episodes):
        log = run_episode(env, learner, model, learn=False, greedy=True, seed=seed + k)
        outcomes[log.outcome] = outcomes.get(log.outcome, 0) + 1
        if log.outcome == "caught":
            caught += 1
            steps.append(log.steps)
    return {
        "success_rate": caught / episodes,
        "mean_steps": float(np.mean(steps)) if steps else float("nan"),
        **{f"outcome_{k}": v / episodes for k, v in sorted(outcomes.items())},
    }
