"""The shape classifiers by name: what each is made of, and how to train them.

:data:`CLASSIFIER_NAMES` lists every classifier (the rows of seed 000
Table 3 and the later ones); :func:`make_classifier` makes a fresh one,
:func:`train_classifiers` trains several on the same masks, and
:func:`with_composites` assembles ``default`` from its trained parts
(:mod:`teachbot.vision.shape_default`).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from teachbot.vision.drawing import drawing_features
from teachbot.vision.shape_classifier import MLPShapeClassifier, ShapeClassifier
from teachbot.vision.shape_features import (
    contour_features,
    neuro_zernike_contour_features,
    neuro_zernike_features,
    raw_region_features,
    wavelet_features,
    zernike_magnitude_features,
)
from teachbot.vision.shape_hough import harris_features, hough_features
from teachbot.vision.shape_rules import (
    ContourShapeClassifier,
    HarrisShapeClassifier,
    HoughShapeClassifier,
)

MLP_FEATURES: dict[str, Callable[[np.ndarray], np.ndarray]] = {
    "neuro_zernike": neuro_zernike_features,
    "zernike_mag": zernike_magnitude_features,
    "neuro_contour": contour_features,
    "zernike_contour": neuro_zernike_contour_features,
    "neuro_hough": hough_features,
    "neuro_harris": harris_features,
    "raw_nn": raw_region_features,
    "neuro_wt": wavelet_features,
    "drawn_contour": drawing_features,
}
RULE_CLASSIFIERS: dict[str, type[ShapeClassifier]] = {
    "hough": HoughShapeClassifier,
    "harris": HarrisShapeClassifier,
    "contour": ContourShapeClassifier,
}
CLASSIFIER_NAMES = (
    "hough",
    "neuro_hough",
    "harris",
    "neuro_harris",
    "raw_nn",
    "neuro_wt",
    "contour",
    "neuro_contour",
    "zernike_mag",
    "neuro_zernike",
    "zernike_contour",
    "drawn_contour",
    "default",
)
#: The classifier behind :func:`classify_mask` and :func:`label_shapes`:
#: silhouettes by ``neuro_contour``, outline drawings by ``drawn_contour``
#: (:mod:`teachbot.vision.shape_default`).
DEFAULT_CLASSIFIER = "default"
#: Classifiers assembled from other trained ones (no weights of their own).
COMPOSITE_CLASSIFIERS = ("default",)


#: Training options per MLP classifier. ``drawn_contour`` learns from few
#: real drawings (11 circles): five members (seeds 0-4) averaged, so that one
#: unlucky initialisation does not decide a class.
MLP_OPTIONS: dict[str, dict[str, object]] = {"drawn_contour": {"members": 5}}


def make_classifier(name: str, **options: object) -> ShapeClassifier:
    """A fresh classifier by name (see :data:`CLASSIFIER_NAMES`).

    ``default`` is assembled from trained parts: use :func:`train_classifiers`
    or :func:`load_models` for it.
    """
    if name in MLP_FEATURES:
        options = {**MLP_OPTIONS.get(name, {}), **options}
        return MLPShapeClassifier(name, MLP_FEATURES[name], **options)  # type: ignore[arg-type]
    if name in RULE_CLASSIFIERS:
        return RULE_CLASSIFIERS[name](**options)  # type: ignore[arg-type]
    if name in COMPOSITE_CLASSIFIERS:
        raise ValueError(
            f"{name!r} is assembled from trained classifiers; get it from train_classifiers() "
            "or load_models()"
        )
    raise ValueError(f"unknown shape classifier {name!r}; accepted: {CLASSIFIER_NAMES}")


def with_composites(models: dict[str, ShapeClassifier]) -> dict[str, ShapeClassifier]:
    """Add ``default`` to ``models`` when its parts are there."""
    from teachbot.vision.shape_default import DefaultShapeConfig, build_default

    config = DefaultShapeConfig()
    if config.silhouette in models and config.drawing in models:
        models["default"] = build_default(models, config)
    return models



def train_classifiers(
    masks: Sequence[np.ndarray],
    labels: Sequence[str],
    *,
    names: Sequence[str] = CLASSIFIER_NAMES,
    seed: int = 0,
    progress: Callable[[str], None] | None = None,
) -> dict[str, ShapeClassifier]:
    """Train every named classifier on the same masks (rule ones are returned as is)."""
    if len(masks) != len(labels) or not masks:
        raise ValueError(
            f"need as many labels as masks (> 0); received {len(masks)} masks, {len(labels)} labels"
        )
    out: dict[str, ShapeClassifier] = {}
    wanted = list(names)
    if "default" in wanted:
        from teachbot.vision.shape_default import DefaultShapeConfig

        config = DefaultShapeConfig()
        # Its parts are trained as any other classifier (each on all masks).
        wanted = [n for n in wanted if n != "default"]
        wanted += [n for n in (config.silhouette, config.drawing) if n not in wanted]
    for name in wanted:
        if progress is not None:
            progress(name)
        clf = make_classifier(name, seed=seed) if name in MLP_FEATURES else make_classifier(name)
        out[name] = clf.fit(masks, labels)
    if "default" in names:
        with_composites(out)
    return out
