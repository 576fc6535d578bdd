"""Precision and recall exactly as seed 002 §5.2 defines them.

Every test prediction is one of three things:

* a false negative (fn) when its confidence is below the threshold
  (0.45 in the seed): the robot says it does not know;
* otherwise a true positive (tp) when the class is right;
* otherwise a false positive (fp): a confident wrong class.

``precision = tp / (tp + fp)`` and ``recall = tp / (tp + fn)``. Note that
this recall is not the usual one: a confident wrong answer lowers precision
only, a hesitant answer (right or wrong) lowers recall only.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

UNKNOWN_THRESHOLD = 0.45


@dataclass(frozen=True)
class PrecisionRecall:
    """Counts and rates of one classifier on one test set."""

    tp: int
    fp: int
    fn: int
    precision: float
    recall: float

    @property
    def n(self) -> int:
        return self.tp + self.fp + self.fn

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


def seed_precision_recall(
    y_true: Sequence[Any],
    y_pred: Sequence[Any],
    confidence: Sequence[float],
    *,
    threshold: float = UNKNOWN_THRESHOLD,
) -> PrecisionRecall:
    """Seed 002 §5.2 precision and recall.

    A rate whose denominator is zero is reported as 1.0 for precision (no
    confident answer, so none wrong) and 0.0 for recall (nothing found).
    """
    t, p = np.asarray(y_true), np.asarray(y_pred)
    c = np.asarray(confidence, dtype=float)
    if not (t.shape == p.shape == c.shape) or t.ndim != 1:
        raise ValueError(
            f"y_true {t.shape}, y_pred {p.shape} and confidence {c.shape} must be "
            "1-d arrays of the same length"
        )
    if np.isnan(c).any():
        raise ValueError("confidence contains NaN")
    confident = c >= threshold
    tp = int((confident & (t == p)).sum())
    fp = int((confident & (t != p)).sum())
    fn = int((~confident).sum())
    precision = tp / (tp + fp) if tp + fp else 1.0
    recall = tp / (tp + fn) if tp + fn else 0.0
    return PrecisionRecall(tp=tp, fp=fp, fn=fn, precision=precision, recall=recall)
