"""``teachbot evaluate qlearning``: the interactive Q-learning table of docs/EVALUATION.md.

Episodes until the greedy policy is optimal, guided vs unguided, over many
seeds (seed 000 §2D), the learned Q tables next to the seed's, and the seed's
5-state model against a finer one (:mod:`~teachbot.evaluation.qlearning_runs`,
:mod:`~teachbot.evaluation.qlearning_models`). With ``sim``: the same in the
MuJoCo simulator with a scripted person's words (English or Arabic) as guidance
and reward, per arm camera mounting, dev and held-out seeds, tested on scenes
never trained on (:mod:`~teachbot.evaluation.qlearning_sim`).
:mod:`teachbot.interfaces.evaluate.qlearning` parses the options and prints.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

from teachbot.config import Settings
from teachbot.control.qlearning import Action
from teachbot.evaluation.control_common import check_positive, strict_json
from teachbot.evaluation.progress import Progress
from teachbot.evaluation.qlearning_runs import run_qlearning
from teachbot.evaluation.qlearning_sim import run_sim_qlearning

__all__ = ["Action", "QlearningParams", "QlearningReport", "evaluate_qlearning"]


@dataclass(frozen=True)
class QlearningParams:
    """What ``evaluate qlearning`` measures (the ``sim`` ones only with ``sim``).

    Parameters
    ----------
    seeds : int or None
        Random seeds; None: 20, or with ``sim`` 5 dev and 5 held-out learners.
    sim : bool
        In the MuJoCo simulator with a scripted person's words (slow: minutes).
    rolls : tuple of float
        ``sim``: arm camera mountings, degrees about its axis.
    max_episodes : int
        ``sim``: training episodes per learner before giving up.
    test_scenes : int
        ``sim``: held-out scenes each learned policy is tested on.
    budget : int
        Teacher's suggestions per training run.
    alpha : float
        Learning rate.
    threshold : float
        Dead band, fraction of the half image.
    max_steps : int
        Steps per episode before it is cut.
    horizon : int
        Training episodes per run.
    train_episodes : tuple of int
        Training lengths for the state-model comparison.
    test_episodes : int
        Greedy test episodes per learner.
    """

    seeds: int | None = None
    sim: bool = False
    rolls: tuple[float, ...] = (0.0, 90.0)
    max_episodes: int = 40
    test_scenes: int = 4
    budget: int = 20
    alpha: float = 0.1
    threshold: float = 0.1
    max_steps: int = 50
    horizon: int = 100
    train_episodes: tuple[int, ...] = (5, 20, 50, 100)
    test_episodes: int = 100

    def __post_init__(self) -> None:
        check_positive(self, "max_episodes", "test_scenes", "max_steps", "horizon",
                       "train_episodes", "test_episodes")
        if self.seeds is not None:
            check_positive(self, "seeds")
        if not self.rolls:
            raise ValueError("rolls must name at least one camera mounting")


@dataclass(frozen=True)
class QlearningReport:
    """The figures of ``evaluate qlearning`` (``sim`` False: variants, alpha sweep,
    Q tables, state models; ``sim`` True: rows per mounting, variant and seed block)."""

    sim: bool
    figures: dict[str, Any]

    def to_dict(self) -> dict[str, Any]:
        """The ``--json`` object (strict JSON: inf and nan as None)."""
        return strict_json(self.figures)


def evaluate_qlearning(params: QlearningParams, settings: Settings | None = None, *,
                       progress: Progress | None = None) -> QlearningReport:
    """Episodes to an optimal tracking policy, guided vs unguided (seed 000 §2D).

    Parameters
    ----------
    params : QlearningParams
    settings : Settings, optional
        Not read; taken like every area's.
    progress : callable, optional
        ``progress(stage, done, total)``: stages ``"qlearning"`` and ``"state models"``,
        or ``"qlearning --sim"``.

    Returns
    -------
    QlearningReport
    """
    if params.sim:
        return QlearningReport(True, run_sim_qlearning(params, progress))
    if params.seeds is None:
        params = dataclasses.replace(params, seeds=20)
    return QlearningReport(False, run_qlearning(params, progress))
