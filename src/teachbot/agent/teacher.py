"""The teacher's panel: a person guides and rewards the tracking Q-learning one click at a time.

Seed 000 §2D in steps the page can drive: a direction click ("left", ...) makes
the learner take that action (guidance, seed step 8), "step" lets it choose by
Q (step 10), and "good" / "bad" is the reward of the last action (step 14,
+1 / -1). An action left unjudged when the next one comes gets reward 0, as
silence does in :func:`teachbot.control.guidance.run_guided_episode`.

The env is any tracking env with the gymnasium API plus ``true_offset()``:
over the simulator the server passes the MuJoCo tracking env of
:mod:`teachbot.robot.sim.guided` (the arm camera rendered, the object found in
it); without one it is the kinematic model of
:class:`teachbot.control.tracking_env.TrackingEnv` (same rules, no
rendering). :func:`open_teacher` picks the env for a Controller.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from teachbot.control.guidance import interpret
from teachbot.control.qlearning import Action, QLearner, offset_state
from teachbot.control.tracking_env import TrackingEnv

#: Words the panel accepts besides the guidance words of :mod:`teachbot.control.guidance`.
PANEL_WORDS = ("step", "reset")


@dataclass
class _Pending:
    state: int
    action: Action
    next_state: int
    terminal: bool


class TeacherSession:
    """One guided Q-learning session over the kinematic tracking env.

    Parameters
    ----------
    seed : int
        Seeds the env and the learner (reproducible sessions).
    threshold : float
        Dead band of the centre state (normalised image units).
    env : tracking env, optional
        Default: the kinematic :class:`TrackingEnv`.
    env_name : str
        Shown on the panel (what the arm camera is).
    learner : QLearner, optional
        Start from this learner (a table the memory kept); default a fresh one.
    keep : callable, optional
        Called with the learner after every judged action (to keep the table).
    """

    def __init__(self, *, seed: int = 0, threshold: float = 0.1, env: Any = None,
                 env_name: str = "kinematic model", learner: QLearner | None = None,
                 keep: Callable[[QLearner], None] | None = None) -> None:
        self.env = env if env is not None else TrackingEnv(threshold=threshold, max_steps=40)
        self.env_name = env_name
        self.learner = learner if learner is not None else QLearner(seed=seed)
        self.keep = keep
        self.threshold = threshold
        self.seed = seed
        self.episode = 0
        self.steps = 0
        self.updates = 0
        self.last: dict[str, Any] | None = None
        self._pending: _Pending | None = None
        self._done = False
        self._reset()

    def _reset(self) -> None:
        observation, _ = self.env.reset(seed=self.seed + self.episode)
        self.episode += 1
        self.state = self._state(observation)
        self._done = False

    def _state(self, observation: Any) -> int:
        ex, ey, *_ = observation
        return offset_state(float(ex), float(ey), threshold=self.threshold)

    def _settle(self, reward: float) -> float:
        pending, self._pending = self._pending, None
        assert pending is not None
        self.updates += 1
        td = self.learner.update(pending.state, pending.action, reward, pending.next_state,
                                 terminal=pending.terminal)
        if self.keep is not None and reward != 0.0:
            self.keep(self.learner)
        return td

    def apply(self, word: str) -> dict[str, Any]:
        """Apply one click or word (English or Arabic guidance, or ``step`` / ``reset``).

        Returns what happened: ``kind`` ("action", "reward", "reset"), the action
        or reward, and the session :meth:`snapshot`.

        Raises
        ------
        ValueError
            For a word that is not guidance, ``step`` or ``reset``, or a reward
            with no action to judge.
        """
        if not isinstance(word, str):
            raise ValueError(f"word must be text, got {type(word).__name__}")
        text = word.strip().lower()
        if text == "reset":
            if self._pending is not None:
                self._settle(0.0)
            self._reset()
            return {"kind": "reset", **self.snapshot()}
        if text == "step":
            guidance_action = None
        else:
            try:
                guidance = interpret(word)
            except ValueError as exc:
                raise ValueError(f"{exc}; or one of: {', '.join(PANEL_WORDS)}") from None
            if guidance.stop:
                if self._pending is not None:
                    self._settle(0.0)
                self._reset()
                return {"kind": "reset", **self.snapshot()}
            if guidance.reward is not None:
                if self._pending is None:
                    raise ValueError("nothing to judge: press a direction or 'step' first")
                td = self._settle(float(guidance.reward))
                self.last = {**(self.last or {}), "reward": guidance.reward, "td": round(td, 4)}
                return {"kind": "reward", "reward": guidance.reward, **self.snapshot()}
            guidance_action = guidance.action
        if self._pending is not None:  # silence is reward 0
            self._settle(0.0)
        if self._done:
            self._reset()
        action = self.learner.select(self.state, guidance_action)
        before = self.env.true_offset()
        observation, _, terminated, truncated, info = self.env.step(int(action))
        next_state = self._state(observation)
        self._pending = _Pending(self.state, action, next_state, bool(terminated))
        self.steps += 1
        self.last = {"action": action.name.lower(), "guided": guidance_action is not None,
                     "from_state": self.state, "to_state": next_state,
                     "before": [round(float(v), 4) for v in before],
                     "outcome": str(info.get("outcome", "running"))}
        self.state = next_state
        self._done = bool(terminated or truncated)
        return {"kind": "action", "action": action.name.lower(), **self.snapshot()}

    def snapshot(self) -> dict[str, Any]:
        """The Q-table (rows: states 1..5, columns: LEFT RIGHT UP DOWN CATCH), the
        state, the true offset of the object in the arm camera, counters."""
        ex, ey = self.env.true_offset()
        return {
            "q": [[round(float(v), 4) for v in row] for row in self.learner.q],
            "actions": [a.name.lower() for a in Action],
            "state": self.state,
            "offset": [round(float(ex), 4), round(float(ey), 4)],
            "episode": self.episode,
            "steps": self.steps,
            "updates": self.updates,
            "awaiting_judgement": self._pending is not None,
            "last": self.last,
            "env": self.env_name,
        }

    def close(self) -> None:
        self.env.close()


def open_teacher(controller: Any, *, seed: int = 0) -> TeacherSession:
    """The teacher's session for ``controller``'s robot: over the simulator's own
    tracking env (a small MuJoCo world with the arm camera) when the robot is
    simulated, else over the kinematic model. It starts from the centring table
    the memory keeps (``TRACKING_POLICY``) and keeps every judged update there, so
    the robot's own tracking follows what the person taught on the panel."""
    from teachbot.agent.controller import TRACKING_POLICY, stored_policy

    store = getattr(controller, "store", None)
    learner = stored_policy(store, TRACKING_POLICY) if store is not None else None

    def keep(trained: QLearner) -> None:
        if store is not None and hasattr(store, "save_policy"):
            store.save_policy(TRACKING_POLICY, trained.to_table(),
                              {**trained.options(), "taught_by": "teacher's panel"})

    options: dict[str, Any] = {"seed": seed, "learner": learner, "keep": keep}
    if getattr(controller, "world", None) is not None:
        from teachbot.robot.sim.guided import GuidedSimConfig, make_env

        return TeacherSession(env=make_env(GuidedSimConfig()), env_name="simulator arm camera",
                              **options)
    return TeacherSession(**options)
