"""A calibrated "unknown": per-label distance models in feature space.

The ensemble's vote says which taught label a view resembles *most*; it
cannot say that the view resembles none of them (an ensemble that knows one
object has nothing to vote between). This module adds the missing question:
is the view near enough to the label's own taught views?

For every label and feature type the model keeps the label's taught
feature vectors, standardised per dimension, and calibrates a radius on
them by leave-one-out: each taught view's distance to its nearest other
taught view of the same label; the radius is a quantile of those distances
(the largest by default). A view's *novelty score* for a label is the
weighted mean over feature types of its nearest-neighbour distance to the
label's views divided by ``margin`` times the radius; a score at most 1
means "this label is a valid answer", above 1 "not this one".

Standardising uses the within-label spread per dimension (pooled over the
labels, so the distance between two taught objects does not inflate the
scale), floored so that a dimension that never varied (a hue bin no taught
object has) still counts: a view with something there is far from every
taught view.

Everything is recomputed from the stored feature vectors, so the model
needs no state of its own beyond its parameters.
"""

from __future__ import annotations

from collections.abc import Collection, Mapping, Sequence
from dataclasses import asdict, dataclass
from typing import Any, cast

import numpy as np


@dataclass(frozen=True)
class NoveltyParams:
    """Parameters of :class:`NoveltyModel`.

    Attributes
    ----------
    margin : float
        Radius multiplier: a view is this label's when its distance is at
        most ``margin`` times the label's calibrated radius.
    margins : tuple of (feature, margin) pairs
        Per-feature-type margins in place of ``margin``.
    combine : {"mean", "max"}
        Weighted mean of the feature types' ratios, or the largest ratio.
    quantile : float
        Which leave-one-out distance is the radius (1.0: the largest).
    weights : tuple of (feature, weight) pairs
        Weight of each feature type in the score; feature types not named
        are left out. Empty: every feature type the ensemble stores, weight 1.
    floor : float
        Per-dimension spread floor, as a share of the mean spread.
    min_spread : tuple of (feature, spread) pairs
        Absolute per-dimension spread floors in feature units (the feature's
        noise: e.g. one pixel in a silhouette's size), so an object whose
        taught views were all alike is not held to its own quantisation.
    min_radius : float
        Smallest radius, standardised units per square root of dimension
        (0: none), for the same reason.
    single_view_radius : float
        Radius (standardised units per square root of dimension) of a label
        taught with one view only, which has no leave-one-out distance.
    """

    margin: float = 1.5
    margins: tuple[tuple[str, float], ...] = ()
    combine: str = "mean"
    quantile: float = 1.0
    weights: tuple[tuple[str, float], ...] = ()
    floor: float = 0.1
    min_spread: tuple[tuple[str, float], ...] = ()
    min_radius: float = 0.0
    single_view_radius: float = 0.5

    def __post_init__(self) -> None:
        if not self.margin > 0:
            raise ValueError(f"margin must be > 0, got {self.margin}")
        if self.combine not in ("mean", "max"):
            raise ValueError(f"combine must be 'mean' or 'max', got {self.combine!r}")
        for name, m in self.margins:
            if not isinstance(name, str) or not m > 0:
                raise ValueError(f"margins must be (feature name, margin > 0) pairs, got "
                                 f"{(name, m)!r}")
        if not 0.0 < self.quantile <= 1.0:
            raise ValueError(f"quantile must be in (0, 1], got {self.quantile}")
        if not self.floor > 0 or not self.single_view_radius > 0:
            raise ValueError("floor and single_view_radius must be > 0")
        if not self.min_radius >= 0:
            raise ValueError(f"min_radius must be >= 0, got {self.min_radius}")
        for name, v in self.min_spread:
            if not isinstance(name, str) or not v >= 0:
                raise ValueError(f"min_spread must be (feature name, spread >= 0) pairs, got "
                                 f"{(name, v)!r}")
        for name, w in self.weights:
            if not isinstance(name, str) or not w >= 0:
                raise ValueError(f"weights must be (feature name, weight >= 0) pairs, got "
                                 f"{(name, w)!r}")

    def to_dict(self) -> dict[str, Any]:
        """JSON-able form (:meth:`from_dict` reverses it)."""
        d = asdict(self)
        d["weights"] = [list(p) for p in self.weights]
        d["margins"] = [list(p) for p in self.margins]
        d["min_spread"] = [list(p) for p in self.min_spread]
        return d

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> NoveltyParams:
        """Rebuild from :meth:`to_dict`; ValueError on unknown keys."""
        known = {"margin", "margins", "combine", "quantile", "weights", "floor",
                 "min_spread", "min_radius", "single_view_radius"}
        if set(data) - known:
            raise ValueError(f"unknown novelty parameters {sorted(set(data) - known)}")
        values = dict(data)
        for key in ("weights", "margins", "min_spread"):
            values[key] = tuple((str(n), float(w)) for n, w in values.get(key, ()))
        return cls(**values)


def _nn_distances(queries: np.ndarray, views: np.ndarray) -> np.ndarray:
    """(n_queries,) Euclidean distance of each query to its nearest view."""
    d2 = (
        (queries**2).sum(1)[:, None] - 2.0 * queries @ views.T + (views**2).sum(1)[None, :]
    )
    return cast(np.ndarray, np.sqrt(np.maximum(d2.min(axis=1), 0.0)))


def _loo_distances(views: np.ndarray) -> np.ndarray:
    """Each view's distance to its nearest *other* view."""
    d2 = (views**2).sum(1)[:, None] - 2.0 * views @ views.T + (views**2).sum(1)[None, :]
    np.fill_diagonal(d2, np.inf)
    return cast(np.ndarray, np.sqrt(np.maximum(d2.min(axis=1), 0.0)))


class NoveltyModel:
    """Per-label nearest-neighbour distance model with leave-one-out radii."""

    def __init__(self, params: NoveltyParams | None = None) -> None:
        self.params = params or NoveltyParams()
        self.classes_: np.ndarray = np.array([], dtype=str)
        self._centre: dict[str, np.ndarray] = {}
        self._scale: dict[str, np.ndarray] = {}
        self._views: dict[str, dict[str, np.ndarray]] = {}  # feature -> label -> views
        self._radius: dict[str, dict[str, float]] = {}
        self._weights: dict[str, float] = {}

    def _feature_weights(self, available: Sequence[str]) -> dict[str, float]:
        if not self.params.weights:
            return {f: 1.0 for f in available}
        missing = [n for n, _ in self.params.weights if n not in available]
        if missing:
            raise ValueError(f"novelty weights name features {missing} the ensemble does not "
                             f"store; it stores {sorted(available)}")
        return {n: w for n, w in self.params.weights if w > 0}

    def fit(
        self, memory: Mapping[str, np.ndarray], labels: Sequence[str] | np.ndarray
    ) -> NoveltyModel:
        """Calibrate on the taught views: ``{feature: (n, d)}`` and ``n`` labels."""
        y = np.asarray(labels).astype(str)
        if y.size == 0:
            raise ValueError("no taught views to calibrate the novelty model on")
        self._weights = self._feature_weights(list(memory))
        if not self._weights:
            raise ValueError("novelty weights leave no feature type with weight > 0")
        self.classes_ = np.unique(y)
        p = self.params
        for f in self._weights:
            x = np.asarray(memory[f], dtype=np.float64)
            if x.shape[0] != y.size:
                raise ValueError(f"feature {f!r} has {x.shape[0]} rows for {y.size} labels")
            within = [np.mean((x[y == c] - x[y == c].mean(axis=0)) ** 2, axis=0)
                      for c in self.classes_]
            spread = np.sqrt(np.mean(within, axis=0))
            self._centre[f] = x.mean(axis=0)
            floor = max(p.floor * float(spread.mean()), dict(p.min_spread).get(f, 0.0))
            self._scale[f] = np.maximum(spread, floor + 1e-9)
            z = (x - self._centre[f]) / self._scale[f]
            self._views[f] = {c: z[y == c] for c in self.classes_}
            radii = {}
            for c, v in self._views[f].items():
                if v.shape[0] >= 2:
                    radii[c] = float(np.quantile(_loo_distances(v), p.quantile))
                else:
                    radii[c] = p.single_view_radius * float(np.sqrt(v.shape[1]))
                radii[c] = max(radii[c], p.min_radius * float(np.sqrt(v.shape[1])), 1e-9)
            self._radius[f] = radii
        return self

    def scores(self, features: Mapping[str, np.ndarray], *,
               skip: Collection[str] = ()) -> np.ndarray:
        """Novelty scores ``(n, k)`` over :attr:`classes_`; at most 1 means known.

        ``skip`` leaves feature types out (e.g. the 3-D shape of a view that
        had no depth); ValueError when nothing is left.
        """
        if self.classes_.size == 0:
            raise ValueError("the novelty model is not fitted; teach an object first")
        used = {f: w for f, w in self._weights.items() if f not in set(skip)}
        if not used:
            raise ValueError(f"skipping {sorted(skip)} leaves no feature type of "
                             f"{sorted(self._weights)} to score")
        margins = dict(self.params.margins)
        parts = []
        for f in used:
            z = (np.asarray(features[f], dtype=np.float64) - self._centre[f]) / self._scale[f]
            margin = margins.get(f, self.params.margin)
            parts.append(np.stack([
                _nn_distances(z, self._views[f][c]) / (margin * self._radius[f][c])
                for c in self.classes_
            ], axis=1))
        if self.params.combine == "max":
            return cast(np.ndarray, np.max(parts, axis=0))
        w = np.array(list(used.values()))
        return cast(np.ndarray, np.tensordot(w, np.stack(parts), axes=1) / w.sum())

    def radius(self, feature: str, label: str) -> float:
        """The calibrated leave-one-out radius of one label in one feature type."""
        return self._radius[feature][label]
