"""A gymnasium environment for centring an object in the arm camera (seed 000 §2D).

One environment, :class:`TrackingEnv`, holds the rules (spaces, observation,
reward, termination) over a :class:`TrackingBackend` that moves the object
relative to the camera and looks: :class:`KinematicBackend` here (the abstract
state model: the object's offset from the arm camera's image centre, which
each arm action shifts by one step), and the MuJoCo backend of
:mod:`teachbot.robot.sim.tracking_env` (the simulated arm and its camera).
Learners and teachers work with either, under the same rules.

Spaces (the contract)
---------------------
observation_space : ``Box(low=[-1, -1, 0], high=[1, 1, 1], shape=(3,), dtype=float32)``
    ``[ex, ey, distance]``: ``ex``/``ey`` are the object's image centre minus
    the image centre divided by half the image width / height (+x right, +y
    down); ``distance`` is the camera-to-object distance divided by
    ``max_distance`` (1 m by default), clipped to [0, 1].
action_space : ``Discrete(5, start=1)``
    The values of :class:`~teachbot.control.qlearning.Action`: 1 LEFT
    (reduces ``ex``), 2 RIGHT (increases ``ex``), 3 UP (reduces ``ey``),
    4 DOWN (increases ``ey``), 5 CATCH.

A backend builds its observations with
``make_observation(*offset_from_pixels(cx, cy, width=w, height=h), distance_m)``;
the env scores each step with :func:`score_action`.

Dynamics, rewards, ends
-----------------------
- A move shifts the offset by ``step_size * reference_distance / distance``
  (a fixed arm rotation moves a near object further across the image), plus
  optional object drift (a random walk, ``drift`` per step).
- Reward: the seed's table ``SEED_REWARD[state - 1, action - 1]`` (or
  ``reward_table``) of the state *before* the action
  (:func:`~teachbot.control.qlearning.offset_state` at ``threshold``), each
  move taken as the seed's action whose job it does on this camera (the
  backend's ``action_effects``): the action itself for the default mounting,
  a permutation for a camera turned by 90 or 180 degrees.
- CATCH in state 5 ends the episode (``terminated``, ``info["outcome"] ==
  "caught"``). CATCH elsewhere closes the gripper on air: by default that
  ends the attempt too (outcome ``"missed"``, reward 0 from the table); with
  ``missed_catch_ends=False`` it changes nothing and the episode goes on.
  Ending it matters for learning: a CATCH that changes nothing is a
  self-loop worth ``gamma * V(s)``, close enough to the right move's value
  that with the seed's aliased states (one state for near and far offsets)
  Q-learning at ``alpha = 0.5`` often ends up preferring it.
- An action after which the backend no longer sees the object (the
  kinematic one: ``|ex| > 1`` or ``|ey| > 1``), or a move it cannot make (the
  arm cannot reach there), ends it (``terminated``, outcome ``"lost"``).
- ``max_steps`` steps end it (``truncated``, outcome ``"truncated"``).

``info`` always holds ``state`` (the seed state of the true offset) and
``offset`` (the true, noise-free ``(ex, ey)``): evaluation only, a learner must
use the observation.

Registered as ``"teachbot/Tracking-v0"`` on import of this module; without
importing it first, ``gymnasium.make("teachbot.control.tracking_env:teachbot/Tracking-v0")``
imports and registers it in one go.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, Protocol, cast

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from numpy.typing import NDArray

from teachbot.control.qlearning import (
    SEED_REWARD,
    Action,
    QLearner,
    SeedStateModel,
    SimulatedTeacher,
    offset_state,
    run_episode,
)

__all__ = [
    "ENV_ID",
    "KinematicBackend",
    "TrackingBackend",
    "TrackingEnv",
    "action_space",
    "make_observation",
    "observation_space",
    "offset_from_pixels",
    "score_action",
    "train_policy",
]

ENV_ID = "teachbot/Tracking-v0"


def observation_space() -> spaces.Box:
    """The observation space every tracking env (abstract or simulated) uses."""
    return spaces.Box(
        low=np.array([-1.0, -1.0, 0.0], dtype=np.float32),
        high=np.array([1.0, 1.0, 1.0], dtype=np.float32),
        dtype=np.float32,
    )


def action_space() -> spaces.Discrete:
    """The action space every tracking env uses: the :class:`Action` values 1..5."""
    return spaces.Discrete(5, start=1)


def offset_from_pixels(x: float, y: float, *, width: int, height: int) -> tuple[float, float]:
    """Normalised offset ``(ex, ey)`` of an image point ``(x, y)`` (pixels, origin top left).

    ``ex = (x - w/2) / (w/2)``, ``ey = (y - h/2) / (h/2)``: +x right, +y down,
    +-1 at the image borders.
    """
    if width < 1 or height < 1:
        raise ValueError(f"image size must be positive, got {width}x{height}")
    half_w, half_h = width / 2.0, height / 2.0
    return (float(x) - half_w) / half_w, (float(y) - half_h) / half_h


def make_observation(ex: float, ey: float, distance: float, *, max_distance: float = 1.0
                     ) -> NDArray[np.float32]:
    """The observation vector of the contract: ``[ex, ey, distance / max_distance]`` clipped."""
    if max_distance <= 0:
        raise ValueError(f"max_distance must be positive, got {max_distance!r}")
    space = observation_space()
    obs = np.array([ex, ey, float(distance) / max_distance], dtype=np.float32)
    if not np.all(np.isfinite(obs)):
        raise ValueError(f"observation must be finite, got {obs!r}")
    return np.clip(obs, space.low, space.high)


def score_action(
    ex: float,
    ey: float,
    action: int,
    *,
    threshold: float,
    reward_table: Any = SEED_REWARD,
    missed_catch_ends: bool = True,
) -> tuple[float, str]:
    """Reward and outcome of ``action`` taken at the true offset ``(ex, ey)``.

    The rules every tracking env shares: the reward is ``reward_table[state -
    1, action - 1]`` of the seed state before the action; the outcome is
    ``"caught"`` for CATCH in state 5, ``"missed"`` for CATCH elsewhere (when
    ``missed_catch_ends``), else ``"running"``. Losing the object from view and
    truncation are the env's to decide.
    """
    action = Action(int(action))
    state = offset_state(ex, ey, threshold=threshold)
    reward = float(np.asarray(reward_table)[state - 1, action - 1])
    if action is Action.CATCH:
        if state == 5:
            return reward, "caught"
        if missed_catch_ends:
            return reward, "missed"
    return reward, "running"


class TrackingBackend(Protocol):
    """What moves and what is seen: the part of a tracking env that differs.

    The rules (reward, ends, spaces) are :class:`TrackingEnv`'s, the same for
    every backend. :class:`KinematicBackend` is the abstract image-plane model;
    :class:`teachbot.robot.sim.tracking_env.MuJoCoTrackingBackend` moves the
    simulated arm and looks through its camera.
    """

    render_modes: tuple[str, ...]

    def reset(self, rng: np.random.Generator, options: Mapping[str, Any], *,
              threshold: float) -> None:
        """Start an episode with the object off-centre (outside ``threshold``)."""

    def act(self, action: Action) -> bool:
        """Carry out one action (CATCH moves nothing); False if the move was impossible."""

    def observe(self, rng: np.random.Generator) -> tuple[NDArray[np.float32], bool]:
        """The observation vector of the contract and whether the object is in view."""

    def true_offset(self) -> tuple[float, float]:
        """The object's true (noise-free) ``(ex, ey)``: the teacher's judgement."""

    def action_effects(self) -> dict[Action, tuple[float, float]]:
        """The image shift direction of each move from here (ground truth, for teachers)."""

    def info(self) -> dict[str, Any]:
        """Extra ``info`` entries (evaluation only)."""

    def render(self, mode: str) -> Any: ...

    def close(self) -> None: ...


@dataclass
class KinematicBackend:
    """The abstract state model: each move shifts the offset in the image plane.

    Parameters
    ----------
    step_size : float
        Image shift of one move at ``reference_distance``.
    reference_distance : float
        Normalised distance at which a move shifts by exactly ``step_size``.
    distance_range : (float, float)
        Normalised distances an episode's object is drawn from.
    start_range : float
        Start offsets are drawn in ``[-start_range, start_range]^2``, outside the dead band.
    drift : float
        Standard deviation of the object's own motion per step (0: still object).
    observation_noise : float
        Standard deviation of noise on the observed offset.
    camera_roll : float
        Degrees the camera is turned about its optical axis from the mounting
        the action names assume: the image shift of each move turns with it, so
        at 90 or 180 the seed's diagonal policy no longer centres (a person's
        words still teach the right one, :mod:`teachbot.control.guidance`).
    """

    step_size: float = 0.1
    reference_distance: float = 0.5
    distance_range: tuple[float, float] = (0.3, 1.0)
    start_range: float = 0.9
    drift: float = 0.0
    observation_noise: float = 0.0
    camera_roll: float = 0.0
    render_modes: tuple[str, ...] = ("ansi",)

    def __post_init__(self) -> None:
        lo, hi = self.distance_range
        if not 0 < lo <= hi <= 1:
            raise ValueError(
                f"distance_range must satisfy 0 < lo <= hi <= 1, got {self.distance_range!r}"
            )
        if self.step_size <= 0 or self.reference_distance <= 0:
            raise ValueError(
                f"step_size and reference_distance must be positive, got "
                f"{self.step_size!r}, {self.reference_distance!r}"
            )
        if not 0 < self.start_range <= 1:
            raise ValueError(f"start_range must be in (0, 1], got {self.start_range!r}")
        if self.drift < 0 or self.observation_noise < 0:
            raise ValueError("drift and observation_noise must be >= 0")
        self.distance_range = (float(lo), float(hi))
        self._offset = np.zeros(2)
        self._distance = 0.5
        self._rng = np.random.default_rng(0)

    def reset(self, rng: np.random.Generator, options: Mapping[str, Any], *,
              threshold: float) -> None:
        """Draw (or take from ``options``: ``offset`` (ex, ey), ``distance``) an episode."""
        if not threshold < self.start_range:
            raise ValueError(f"start_range must be in (threshold, 1], got {self.start_range!r}")
        self._rng = rng
        if "offset" in options:
            offset = np.asarray(options["offset"], dtype=float)
            if offset.shape != (2,) or not np.all(np.abs(offset) <= 1):
                raise ValueError(f"options['offset'] must be (ex, ey) in [-1, 1], got {offset!r}")
            self._offset = offset.copy()
        else:
            while True:
                self._offset = rng.uniform(-self.start_range, self.start_range, 2)
                if np.abs(self._offset).max() > threshold:
                    break
        distance = options.get("distance")
        self._distance = (float(rng.uniform(*self.distance_range)) if distance is None
                          else float(distance))
        if not 0 < self._distance <= 1:
            raise ValueError(f"distance must be in (0, 1], got {self._distance!r}")

    def act(self, action: Action) -> bool:
        if action is not Action.CATCH:
            shift = self.step_size * self.reference_distance / self._distance
            self._offset = self._offset + shift * self._effect(action)
        if self.drift > 0:
            self._offset = self._offset + self._rng.normal(0.0, self.drift, 2)
        return True

    def observe(self, rng: np.random.Generator) -> tuple[NDArray[np.float32], bool]:
        offset = self._offset
        if self.observation_noise > 0:
            offset = offset + rng.normal(0.0, self.observation_noise, 2)
        seen = bool(np.abs(self._offset).max() <= 1.0)
        return make_observation(offset[0], offset[1], self._distance), seen

    def true_offset(self) -> tuple[float, float]:
        return float(self._offset[0]), float(self._offset[1])

    def _effect(self, action: Action) -> NDArray[np.float64]:
        c, s = np.cos(np.radians(self.camera_roll)), np.sin(np.radians(self.camera_roll))
        dx, dy = _MOVES[action]
        return np.array([c * dx - s * dy, s * dx + c * dy])

    def action_effects(self) -> dict[Action, tuple[float, float]]:
        """Image shift direction ``(dex, dey)`` of each move (ground truth)."""
        return {a: cast("tuple[float, float]", tuple(float(v) for v in self._effect(a)))
                for a in _MOVES}

    def info(self) -> dict[str, Any]:
        return {}

    def render(self, mode: str) -> str:
        size = 11
        grid = [["." for _ in range(size)] for _ in range(size)]
        half = size // 2
        grid[half][half] = "+"
        col = round(float(np.clip(self._offset[0], -1, 1)) * half) + half
        row = round(float(np.clip(self._offset[1], -1, 1)) * half) + half
        grid[row][col] = "O"
        return "\n".join("".join(r) for r in grid) + "\n"

    def close(self) -> None:
        pass


_MOVES = {Action.LEFT: (-1, 0), Action.RIGHT: (1, 0), Action.UP: (0, -1), Action.DOWN: (0, 1)}


class TrackingEnv(gym.Env):
    """Centre an object in the arm camera by moving the arm, then catch it.

    The rules of every tracking env (module notes); what moves and what is
    seen is the ``backend``'s.

    Parameters
    ----------
    backend : TrackingBackend, optional
        Default: a :class:`KinematicBackend` built from ``kinematic`` options.
    threshold : float, keyword-only
        Dead-band half width (normalised image units) for state 5.
    max_steps : int, keyword-only
    missed_catch_ends : bool, keyword-only
        Whether CATCH off-centre ends the episode (outcome ``"missed"``).
    reward_table : array_like (5, 5), optional, keyword-only
        ``R[state - 1, action - 1]``; the seed's table by default.
    render_mode : str, optional, keyword-only
        One of the backend's ``render_modes`` ("ansi" for the kinematic one).
    **kinematic
        :class:`KinematicBackend` parameters (``step_size``, ``reference_distance``,
        ``distance_range``, ``start_range``, ``drift``, ``observation_noise``),
        only without ``backend``.
    """

    # An instance attribute in gymnasium's Env, this class's value the default (each
    # __init__ narrows it to its backend's render modes), so no ClassVar.
    metadata: dict[str, Any] = {"render_modes": ["ansi"], "render_fps": 10}  # noqa: RUF012

    def __init__(
        self,
        backend: TrackingBackend | None = None,
        *,
        threshold: float = 0.1,
        max_steps: int = 50,
        missed_catch_ends: bool = True,
        reward_table: Any = None,
        render_mode: str | None = None,
        **kinematic: Any,
    ) -> None:
        super().__init__()
        if not 0 < threshold < 1:
            raise ValueError(f"threshold must be in (0, 1), got {threshold!r}")
        if max_steps < 1:
            raise ValueError(f"max_steps must be >= 1, got {max_steps!r}")
        if backend is not None and kinematic:
            raise ValueError(f"kinematic options {sorted(kinematic)} need the default backend")
        try:
            self.backend: TrackingBackend = backend or KinematicBackend(**kinematic)
        except TypeError as exc:
            raise ValueError(f"unknown tracking env option: {exc}") from None
        if isinstance(self.backend, KinematicBackend) and not threshold < self.backend.start_range:
            raise ValueError(
                f"start_range must be in (threshold, 1], got {self.backend.start_range!r}"
            )
        modes = tuple(self.backend.render_modes)
        if render_mode not in (None, *modes):
            raise ValueError(f"render_mode must be None or one of {modes}, got {render_mode!r}")
        self.metadata = {**type(self).metadata, "render_modes": list(modes)}
        self.threshold = float(threshold)
        self.max_steps = int(max_steps)
        self.missed_catch_ends = bool(missed_catch_ends)
        table = SEED_REWARD if reward_table is None else np.asarray(reward_table, dtype=float)
        if table.shape != (5, 5) or not np.all(np.isfinite(table)):
            raise ValueError(f"reward_table must be a finite 5x5 array, got shape {table.shape}")
        self.reward_table = table
        self.render_mode = render_mode
        self.observation_space = observation_space()
        self.action_space = action_space()
        self._steps = 0
        self._started = False
        self._named = {a: a for a in Action}

    # --- gymnasium API ---

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[NDArray[np.float32], dict[str, Any]]:
        """Start an episode; the kinematic backend takes ``options`` ``offset`` and ``distance``."""
        super().reset(seed=seed)
        self.backend.reset(self.np_random, options or {}, threshold=self.threshold)
        self._named = self._effect_names()
        self._steps = 0
        self._started = True
        obs, _ = self.backend.observe(self.np_random)
        return obs, self._info("running")

    def step(self, action: int) -> tuple[NDArray[np.float32], float, bool, bool, dict[str, Any]]:
        if not self._started:
            raise RuntimeError("call reset() before step()")
        if not self.action_space.contains(action):
            raise ValueError(f"action must be one of 1..5 (Action values), got {action!r}")
        action = Action(int(action))
        reward, outcome = score_action(*self.backend.true_offset(), self._named[action],
                                       threshold=self.threshold, reward_table=self.reward_table,
                                       missed_catch_ends=self.missed_catch_ends)
        self._steps += 1
        terminated = outcome != "running"
        reachable = True if terminated else self.backend.act(action)
        obs, seen = self.backend.observe(self.np_random)
        if not terminated and not (reachable and seen):
            terminated, outcome = True, "lost"
        truncated = not terminated and self._steps >= self.max_steps
        if truncated:
            outcome = "truncated"
        return obs, reward, terminated, truncated, self._info(outcome)

    def render(self) -> Any:
        if self.render_mode is None or not self._started:
            return None
        out = self.backend.render(self.render_mode)
        if isinstance(out, str):
            out += f"state {self.true_state()}\n"
        return out

    def close(self) -> None:
        self.backend.close()
        self._started = False

    # --- helpers ---

    def true_offset(self) -> tuple[float, float]:
        """The object's true offset ``(ex, ey)`` (evaluation and teachers only)."""
        return self.backend.true_offset()

    def action_effects(self) -> dict[Action, tuple[float, float]]:
        """How each move shifts the object in the image now (evaluation and teachers only)."""
        return self.backend.action_effects()

    def _effect_names(self) -> dict[Action, Action]:
        """Each action's name by its effect on this camera: the seed's action whose job it
        does (LEFT is whatever move lowers ``ex``). The identity for the default mounting;
        also where the effects do not name four different moves (a camera turned 45°)."""
        from teachbot.control.guidance import optimal_actions

        right = optimal_actions(self.backend.action_effects())
        named = {right[state]: Action(state) for state in range(1, 5)}
        if len(named) != 4:
            return {a: a for a in Action}
        return {**named, Action.CATCH: Action.CATCH}

    def true_state(self) -> int:
        """The seed state of the true (noise-free) offset."""
        return offset_state(*self.backend.true_offset(), threshold=self.threshold)

    def _info(self, outcome: str) -> dict[str, Any]:
        ex, ey = self.backend.true_offset()
        return {
            "state": offset_state(ex, ey, threshold=self.threshold),
            "offset": (float(ex), float(ey)),
            "outcome": outcome,
            "steps": self._steps,
            **self.backend.info(),
        }


if ENV_ID not in gym.registry:
    gym.register(id=ENV_ID, entry_point="teachbot.control.tracking_env:TrackingEnv")


def train_policy(
    *,
    episodes: int = 50,
    budget: int | None = 20,
    threshold: float = 0.1,
    seed: int = 0,
) -> QLearner:
    """A five-state tracking policy learned here with a simulated teacher (about 0.1 s).

    For callers that need a learned Q-policy without a saved file (the
    simulator's find-approach-grip pipeline): seeded, so always the same
    table; check it with :func:`~teachbot.control.qlearning.greedy_is_optimal`.
    """
    if episodes < 1:
        raise ValueError(f"episodes must be >= 1, got {episodes!r}")
    model = SeedStateModel(threshold=threshold)
    learner = QLearner(model.n_states, seed=seed)
    teacher = SimulatedTeacher(threshold=threshold, budget=budget, seed=seed + 1)
    env = TrackingEnv(threshold=threshold)
    for episode in range(1, episodes + 1):
        run_episode(env, learner, model, teacher=teacher, seed=seed * 100_003 + episode)
    return learner
