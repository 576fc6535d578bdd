"""Helpers the control evaluations share (``evaluate pid`` and ``evaluate qlearning``):
strict JSON, a summary of seeds' figures, the parameters' whole-number check."""

from __future__ import annotations

from typing import Any

import numpy as np


def strict_json(value: Any) -> Any:
    """``value`` with numpy scalars as Python numbers and inf / nan as None (strict JSON)."""
    if isinstance(value, dict):
        return {str(k): strict_json(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [strict_json(v) for v in value]
    if isinstance(value, np.ndarray):
        return strict_json(value.tolist())
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not np.isfinite(value):
        return None
    return value


def summary(values: list[float]) -> dict[str, float]:
    """Mean, sample standard deviation (0 for one value), median, min and max."""
    a = np.asarray(values, dtype=float)
    return {"mean": float(a.mean()), "std": float(a.std(ddof=1)) if a.size > 1 else 0.0,
            "median": float(np.median(a)), "min": float(a.min()), "max": float(a.max())}


def nanmean(values: list[float]) -> float:
    """Mean of the finite values; nan when there are none."""
    finite = [v for v in values if np.isfinite(v)]
    return float(np.mean(finite)) if finite else float("nan")


def check_positive(owner: object, *names: str) -> None:
    """Raise ValueError unless each attribute ``names`` of ``owner`` is a whole number
    >= 1 (or a non-empty tuple of them)."""
    for name in names:
        value = getattr(owner, name)
        values = value if isinstance(value, tuple) else (value,)
        if not values or any(isinstance(v, bool) or not isinstance(v, int) or v < 1
                             for v in values):
            raise ValueError(f"{name} must be a positive whole number, got {value!r}")
