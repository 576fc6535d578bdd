"""The shape classifier interface and the learned (MLP) classifier.

A classifier decides among the learned classes (:data:`LEARNED_CLASSES`) with
a confidence; :func:`final_label` turns that into an answer of
:data:`SHAPE_LABELS`: ``quadrilateral`` is split into square or rectangle by
the long / short side ratio (:data:`SQUARE_MAX_ASPECT`), and ``other`` or a
confidence below :data:`UNKNOWN_BELOW` is ``unknown``.

The MLPs are trained with scikit-learn and kept as plain arrays (no pickle);
prediction is a small numpy forward pass.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable, Iterable, Sequence

import numpy as np

from teachbot.vision.shape_masks import min_area_aspect

SHAPE_LABELS = ("circle", "square", "rectangle", "triangle", "unknown")
LEARNED_CLASSES = ("circle", "quadrilateral", "triangle", "other")
SQUARE_MAX_ASPECT = 1.3
UNKNOWN_BELOW = 0.6


def final_label(
    mask: np.ndarray,
    learned: str,
    confidence: float,
    unknown_below: float,
    aspect: Callable[[np.ndarray], float] = min_area_aspect,
) -> str:
    """The answered label of a learned class: ``unknown`` rule, square/rectangle by aspect."""
    if learned == "other" or confidence < unknown_below:
        return "unknown"
    if learned == "quadrilateral":
        return "square" if aspect(mask) <= SQUARE_MAX_ASPECT else "rectangle"
    return learned


def _quad_aspect(mask: np.ndarray) -> float:
    from teachbot.vision.drawing import quad_aspect  # the drawing reader's rule

    return quad_aspect(mask)


def to_learned_label(label: str) -> str:
    """Map a dataset label onto the learned classes (square/rectangle -> quadrilateral)."""
    label = label.strip().lower()
    if label in ("square", "rectangle", "quadrilateral"):
        return "quadrilateral"
    if label in ("circle", "triangle"):
        return label
    return "other"


class ShapeClassifier:
    """Common interface: ``fit(masks, labels)`` then ``predict(masks)``.

    Subclasses implement :meth:`predict_learned` (learned class and
    confidence per mask); :meth:`predict` adds the square/rectangle split and
    the ``unknown`` rule.
    """

    name = "base"
    trainable = False

    def __init__(self, *, unknown_below: float = UNKNOWN_BELOW) -> None:
        if not 0.0 <= unknown_below <= 1.0:
            raise ValueError(f"unknown_below must be in [0, 1]; received {unknown_below!r}")
        self.unknown_below = unknown_below

    def fit(self, masks: Sequence[np.ndarray], labels: Sequence[str]) -> ShapeClassifier:
        """Rule classifiers need no training; they return themselves."""
        return self

    def predict_learned(self, masks: Sequence[np.ndarray]) -> list[tuple[str, float]]:
        raise NotImplementedError

    def predict(self, masks: Sequence[np.ndarray]) -> list[tuple[str, float]]:
        """``(label, confidence)`` per mask; labels from :data:`SHAPE_LABELS`."""
        out = []
        for mask, (learned, conf) in zip(masks, self.predict_learned(masks), strict=True):
            label = final_label(mask, learned, conf, self.unknown_below, self.aspect_of)
            out.append((label, conf))
        return out

    def aspect_of(self, mask: np.ndarray) -> float:
        """Long / short side that splits square from rectangle (see :data:`SQUARE_MAX_ASPECT`).

        Drawings (``drawn_contour``) measure the mean opposite sides of their
        best 4-gon, the rule their labels were made by; others the
        minimum-area rectangle.
        """
        return _quad_aspect(mask) if self.name == "drawn_contour" else min_area_aspect(mask)


class MLPShapeClassifier(ShapeClassifier):
    """Feature function -> standardisation -> one-hidden-layer MLP (ReLU, softmax)."""

    trainable = True

    def __init__(
        self,
        name: str,
        features: Callable[[np.ndarray], np.ndarray],
        *,
        hidden: int = 64,
        seed: int = 0,
        unknown_below: float = UNKNOWN_BELOW,
        members: int = 1,
    ) -> None:
        super().__init__(unknown_below=unknown_below)
        if int(members) < 1:
            raise ValueError(f"members must be >= 1; received {members!r}")
        self.name = name
        self.features = features
        self.hidden = hidden
        self.seed = seed
        self.members = int(members)
        self.params: dict[str, np.ndarray] | None = None

    def feature_matrix(self, masks: Iterable[np.ndarray]) -> np.ndarray:
        return np.stack([self.features(m) for m in masks])

    def fit(self, masks: Sequence[np.ndarray], labels: Sequence[str]) -> MLPShapeClassifier:
        return self.fit_features(self.feature_matrix(masks), labels)

    def fit_features(self, x: np.ndarray, labels: Sequence[str]) -> MLPShapeClassifier:
        from sklearn.exceptions import ConvergenceWarning  # training only
        from sklearn.neural_network import MLPClassifier

        y = np.array([to_learned_label(lab) for lab in labels])
        if len(set(y)) < 2:
            raise ValueError(f"need at least two classes to train; received {sorted(set(y))}")
        mean = x.mean(axis=0)
        scale = x.std(axis=0)
        scale[scale < 1e-12] = 1.0
        nets = []
        for k in range(self.members):
            net = MLPClassifier(
                hidden_layer_sizes=(self.hidden,),
                alpha=1e-3,
                max_iter=600,
                random_state=self.seed + k,
                tol=1e-5,
            )
            with warnings.catch_warnings():
                # The iteration cap is deliberate (fixed, reproducible training time).
                warnings.simplefilter("ignore", ConvergenceWarning)
                net.fit((x - mean) / scale, y)
            nets.append(net)
        # Members averaged in logit space are one wider net: their hidden units
        # side by side, output weights divided by their number. Same arrays,
        # same forward pass; one member gives exactly the single net.
        self.params = {
            "mean": mean,
            "scale": scale,
            "w0": np.concatenate([n.coefs_[0] for n in nets], axis=1),
            "b0": np.concatenate([n.intercepts_[0] for n in nets]),
            "w1": np.concatenate([n.coefs_[1] for n in nets], axis=0) / len(nets),
            "b1": np.mean([n.intercepts_[1] for n in nets], axis=0),
            "classes": np.array(nets[0].classes_, dtype=str),
        }
        return self

    def proba_features(self, x: np.ndarray) -> np.ndarray:
        if self.params is None:
            raise ValueError(f"classifier {self.name!r} is not trained; call fit() or load()")
        p = self.params
        hidden = np.maximum(((x - p["mean"]) / p["scale"]) @ p["w0"] + p["b0"], 0.0)
        logits = hidden @ p["w1"] + p["b1"]
        if logits.shape[1] == 1:  # sklearn's binary output: one logistic unit
            logits = np.concatenate([np.zeros_like(logits), logits], axis=1)
        logits -= logits.max(axis=1, keepdims=True)
        e = np.exp(logits)
        return e / e.sum(axis=1, keepdims=True)

    def predict_learned_features(self, x: np.ndarray) -> list[tuple[str, float]]:
        proba = self.proba_features(np.atleast_2d(x))
        classes = self.params["classes"]  # type: ignore[index]
        best = proba.argmax(axis=1)
        return [(str(classes[i]), float(proba[k, i])) for k, i in enumerate(best)]

    def predict_learned(self, masks: Sequence[np.ndarray]) -> list[tuple[str, float]]:
        if len(masks) == 0:
            return []
        return self.predict_learned_features(self.feature_matrix(masks))

    def arrays(self) -> dict[str, np.ndarray]:
        """Weights as plain arrays, keys prefixed by the classifier name."""
        if self.params is None:
            raise ValueError(f"classifier {self.name!r} is not trained")
        return {f"{self.name}/{k}": v for k, v in self.params.items()}

    def load_arrays(self, arrays: dict[str, np.ndarray]) -> MLPShapeClassifier:
        keys = ("mean", "scale", "w0", "b0", "w1", "b1", "classes")
        missing = [k for k in keys if f"{self.name}/{k}" not in arrays]
        if missing:
            raise ValueError(f"model arrays lack {missing} for classifier {self.name!r}")
        self.params = {k: np.asarray(arrays[f"{self.name}/{k}"]) for k in keys}
        return self
