"""The abstract tracking environment ``evaluate qlearning`` trains in, and the
catch-reward-5 variant of the seed's reward table."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from teachbot.control.qlearning import SEED_REWARD
from teachbot.control.tracking_env import TrackingEnv

if TYPE_CHECKING:
    from teachbot.evaluation.qlearning import QlearningParams

_CATCH_5_TABLE = SEED_REWARD.astype(float)
_CATCH_5_TABLE[4, 4] = 5.0
# 5 = 1 / (1 - gamma): a catch is then worth at least as much as any run of +1 steps.
CATCH_5 = {"reward_table": _CATCH_5_TABLE}
"""Environment options: the seed's rewards but 5 for CATCH in state 5."""


def tracking_env(args: QlearningParams, **overrides: Any) -> TrackingEnv:
    """A :class:`TrackingEnv` of ``args``' dead band and episode length, with ``overrides``."""
    options = {"threshold": args.threshold, "max_steps": args.max_steps, **overrides}
    return TrackingEnv(**options)
