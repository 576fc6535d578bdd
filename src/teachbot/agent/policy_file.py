"""A Q-table saved by ``QLearner.save`` (.json or .npz), read for a command.

``teachbot sim --policy`` and ``teachbot train-tracking --load`` take such a
file; a file that cannot be read, or holds a table of the wrong size, is said
plainly as a :class:`ValueError`.
"""

from __future__ import annotations

from pathlib import Path

from teachbot.control.qlearning import QLearner

__all__ = ["QLearner", "load_policy"]


def load_policy(path: str | Path, *, n_states: int | None = None, n_actions: int | None = None,
                seed: int | None = None) -> QLearner:
    """The learner saved in ``path``, checked to have ``n_states`` x ``n_actions``.

    Raises
    ------
    ValueError
        The file is missing, unreadable or not a saved Q-table, or its table has
        another size than asked (the message gives both sizes).
    """
    try:
        learner = QLearner.load(path, seed=seed)
    except (OSError, ValueError, KeyError) as exc:
        raise ValueError(f"cannot load {path}: {exc}") from exc
    rows, cols = learner.q.shape
    if (n_states is not None and rows != n_states) or (n_actions is not None
                                                       and cols != n_actions):
        want = f"{n_states if n_states is not None else rows} states x " \
               f"{n_actions if n_actions is not None else cols} actions"
        raise ValueError(f"{path} has a {rows} states x {cols} actions Q-table; {want} "
                         "are needed here")
    return learner
