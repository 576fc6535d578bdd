"""``teachbot evaluate pid`` and ``teachbot evaluate qlearning`` under their old home.

The control evaluations live in small modules now (see docs/evaluation/reports-s3.md):
:mod:`~teachbot.evaluation.pid` (parameters, report, ``evaluate_pid``) over
:mod:`~teachbot.evaluation.pid_steps`, :mod:`~teachbot.evaluation.pid_sim` and
:mod:`~teachbot.evaluation.pid_plot`; :mod:`~teachbot.evaluation.qlearning` over
:mod:`~teachbot.evaluation.qlearning_runs`, :mod:`~teachbot.evaluation.qlearning_models`
and :mod:`~teachbot.evaluation.qlearning_sim`; shared helpers in
:mod:`~teachbot.evaluation.control_common`. This module re-exports their public names
for callers of the old one.
"""

from __future__ import annotations

from teachbot.evaluation.control_common import strict_json
from teachbot.evaluation.pid import DEFAULT_PLOT, SEED_FIG7, PidParams, PidReport, evaluate_pid
from teachbot.evaluation.qlearning import (
    Action,
    QlearningParams,
    QlearningReport,
    evaluate_qlearning,
)
from teachbot.evaluation.qlearning_env import CATCH_5
from teachbot.evaluation.qlearning_sim import HELD_OUT_LEARNER_SEEDS, HELD_OUT_SCENES

__all__ = ["CATCH_5", "DEFAULT_PLOT", "HELD_OUT_LEARNER_SEEDS", "HELD_OUT_SCENES",
           "SEED_FIG7", "Action", "PidParams", "PidReport", "QlearningParams",
           "QlearningReport", "evaluate_pid", "evaluate_qlearning", "strict_json"]
