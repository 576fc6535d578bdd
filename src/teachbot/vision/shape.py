"""Shape recognition: neuro-Zernike features (seed 000 §2A.5 steps f-i) and
the classifiers compared in seed 000 Table 3.

Labels are ``circle``, ``square``, ``rectangle``, ``triangle`` and ``unknown``.

How a mask is classified
------------------------
1. :func:`prepare_mask`: keep the largest object, fill it (so outlines and
   silhouettes look alike) and crop it.
2. A classifier decides among the *learned classes* ``circle``,
   ``quadrilateral``, ``triangle`` and ``other`` (distractors: stars,
   polygons with more corners, crosses ...), with a confidence in [0, 1].
3. ``quadrilateral`` becomes ``square`` when the long / short side ratio of
   the minimum-area rectangle is at most :data:`SQUARE_MAX_ASPECT` (1.3: the
   squares of four-shapes, seen in perspective, reach 1.22), else
   ``rectangle``.
4. ``other``, or any confidence below :data:`UNKNOWN_BELOW` (0.6), gives
   ``unknown``.

Classifiers (all :class:`ShapeClassifier`: ``fit(masks, labels)``,
``predict(masks) -> [(label, confidence)]``):

==================  ===========================================================
``neuro_zernike``   the seed's 24 values -> MLP (Table 3 "Neuro Zernike moments")
``zernike_mag``     only the 12 magnitude coefficients -> MLP (measures phase)
``hough``           rules on Hough lines and a Hough circle fit
``neuro_hough``     Hough line/circle statistics -> MLP
``harris``          rules on the number of Harris corners
``neuro_harris``    Harris corner statistics -> MLP
``raw_nn``          16x16 centred raw region -> MLP (not rotation invariant)
``neuro_wt``        Haar wavelet approximation and band energies -> MLP
``contour``         polygon approximation, circularity, solidity (fast rules)
``neuro_contour``   the 8 contour-geometry values -> MLP
``zernike_contour`` the seed's 24 values plus the 8 contour values -> MLP:
                    the default before ``default``, because the
                    high orders (120, 140) of a pixel grid vary with rotation
                    and size (aliasing), see docs/EVALUATION.md
``drawn_contour``   outline drawings: gaps closed, filled, then polygon
                    vertices at 8 tolerances, curvature corners, Fourier
                    descriptors and shape fits -> MLP (:mod:`.drawing`)
``default``         silhouettes to ``neuro_contour``, outline drawings to
                    ``drawn_contour`` (:mod:`.shape_default`): the classifier
                    behind :func:`classify_mask` and :func:`label_shapes`
==================  ===========================================================

The MLPs are trained with scikit-learn and stored as plain arrays
(``.npz``, no pickle); prediction is a small numpy forward pass.

Where things live (this module re-exports their public names):
:mod:`.shape_masks` (mask preparation), :mod:`.shape_features` and
:mod:`.shape_hough` (feature vectors), :mod:`.shape_classifier` (interface,
decisions, the MLP), :mod:`.shape_rules` (rule classifiers),
:mod:`.shape_registry` (classifiers by name, training), :mod:`.shape_models`
(model files); this module holds the shipped classifiers' entry points.
"""

from __future__ import annotations

import threading

import numpy as np

from teachbot.types import Region
from teachbot.vision.shape_classifier import (
    LEARNED_CLASSES,
    SHAPE_LABELS,
    SQUARE_MAX_ASPECT,
    UNKNOWN_BELOW,
    MLPShapeClassifier,
    ShapeClassifier,
    final_label,
    to_learned_label,
)
from teachbot.vision.shape_features import (
    FEATURE_BLUR_SIGMA,
    FEATURE_CROP,
    FEATURE_ORDERS,
    FEATURE_REPETITIONS,
    contour_features,
    neuro_zernike_contour_features,
    neuro_zernike_features,
    neuro_zernike_moments,
    raw_region_features,
    wavelet_features,
    zernike_magnitude_features,
)
from teachbot.vision.shape_hough import harris_features, hough_features
from teachbot.vision.shape_masks import (
    as_mask,
    canonical_crop,
    image_to_mask,
    min_area_aspect,
    prepare_mask,
)
from teachbot.vision.shape_models import (
    DEFAULT_MODEL_PATH,
    load_models,
    merge_models,
    model_names,
    save_models,
)
from teachbot.vision.shape_registry import (
    CLASSIFIER_NAMES,
    COMPOSITE_CLASSIFIERS,
    DEFAULT_CLASSIFIER,
    MLP_FEATURES,
    MLP_OPTIONS,
    RULE_CLASSIFIERS,
    make_classifier,
    train_classifiers,
)
from teachbot.vision.shape_rules import (
    ContourShapeClassifier,
    HarrisShapeClassifier,
    HoughShapeClassifier,
)

__all__ = [
    "CLASSIFIER_NAMES",
    "COMPOSITE_CLASSIFIERS",
    "DEFAULT_CLASSIFIER",
    "DEFAULT_MODEL_PATH",
    "DRAWING_CLASSIFIER",
    "FEATURE_BLUR_SIGMA",
    "FEATURE_CROP",
    "FEATURE_ORDERS",
    "FEATURE_REPETITIONS",
    "LEARNED_CLASSES",
    "MLP_FEATURES",
    "MLP_OPTIONS",
    "RULE_CLASSIFIERS",
    "SHAPE_LABELS",
    "SQUARE_MAX_ASPECT",
    "UNKNOWN_BELOW",
    "ContourShapeClassifier",
    "HarrisShapeClassifier",
    "HoughShapeClassifier",
    "MLPShapeClassifier",
    "ShapeClassifier",
    "as_mask",
    "canonical_crop",
    "classify_drawing",
    "classify_mask",
    "contour_features",
    "default_classifier",
    "final_label",
    "harris_features",
    "hough_features",
    "image_to_mask",
    "label_shapes",
    "load_models",
    "make_classifier",
    "merge_models",
    "min_area_aspect",
    "model_names",
    "neuro_zernike_contour_features",
    "neuro_zernike_features",
    "neuro_zernike_moments",
    "prepare_mask",
    "raw_region_features",
    "region_classifier",
    "save_models",
    "to_learned_label",
    "train_classifiers",
    "wavelet_features",
    "zernike_magnitude_features",
]

_default_lock = threading.Lock()
_default_classifier: ShapeClassifier | None = None


def default_classifier() -> ShapeClassifier:
    """The shipped :data:`DEFAULT_CLASSIFIER`, loaded once (thread-safe)."""
    global _default_classifier
    with _default_lock:
        if _default_classifier is None:
            models = load_models(DEFAULT_MODEL_PATH)
            if DEFAULT_CLASSIFIER not in models:
                raise ValueError(
                    f"the shape model {DEFAULT_MODEL_PATH} lacks the parts of "
                    f"{DEFAULT_CLASSIFIER!r}; run 'teachbot shapes train' (see "
                    "docs/evaluation/perception-2d.md)"
                )
            _default_classifier = models[DEFAULT_CLASSIFIER]
        return _default_classifier


def region_classifier() -> ShapeClassifier:
    """The reader of camera regions: the default's silhouette part.

    A region of the colour extraction is a blob of one colour, a filled
    silhouette by how it is made (highlights may leave holes, which the
    silhouette reader's own preparation fills); it is never pen strokes, so
    the default's drawing test (:func:`teachbot.vision.drawing.ink_measures`)
    is not asked of it. Irregular fruit blobs used to fail that test and
    cost the drawing reader's 1.5-2.6 ms each.
    """
    clf = default_classifier()
    return getattr(clf, "silhouette", clf)


# --------------------------------------------------------------------------- public entry points


def classify_mask(mask: np.ndarray) -> tuple[str, float]:
    """Shape label and confidence of one object mask (shipped :data:`DEFAULT_CLASSIFIER`).

    Silhouettes and outline drawings alike (:mod:`teachbot.vision.shape_default`).
    """
    return default_classifier().predict([as_mask(mask)])[0]


#: The classifier behind :func:`classify_drawing` (outline drawings by people).
DRAWING_CLASSIFIER = "drawn_contour"
_drawing_classifier: ShapeClassifier | None = None


def classify_drawing(mask: np.ndarray) -> tuple[str, float]:
    """Shape label and confidence of an outline drawing (shipped :data:`DRAWING_CLASSIFIER`).

    ``mask`` is the ink of one drawing (True where drawn); open ends, wobble
    and overshooting corners are tolerated (:mod:`teachbot.vision.drawing`).
    Shapes that are none of the four give ``"unknown"``.
    """
    global _drawing_classifier
    with _default_lock:
        if _drawing_classifier is None:
            models = load_models(DEFAULT_MODEL_PATH)
            if DRAWING_CLASSIFIER not in models:
                raise ValueError(
                    f"the shape model {DEFAULT_MODEL_PATH} lacks {DRAWING_CLASSIFIER!r}; "
                    "train it with 'teachbot shapes train --only drawn_contour --merge ...'"
                )
            _drawing_classifier = models[DRAWING_CLASSIFIER]
        clf = _drawing_classifier
    return clf.predict([as_mask(mask)])[0]


def label_shapes(regions: list[Region]) -> list[Region]:
    """Set ``shape`` and ``shape_confidence`` of each region from its ``roi.mask`` (in place).

    Uses the silhouette part of the shipped :data:`DEFAULT_CLASSIFIER`
    (:func:`region_classifier`: 8 contour-geometry values -> MLP, about
    0.3 ms); drawings are read by :func:`classify_mask` /
    :func:`classify_drawing`. A region whose mask is empty gets ``"unknown"``
    with confidence 0.
    """
    clf = region_classifier()
    for region in regions:
        mask = np.asarray(region.roi.mask)
        if mask.ndim != 2 or not mask.any():
            region.shape, region.shape_confidence = "unknown", 0.0
            continue
        region.shape, region.shape_confidence = clf.predict([mask])[0]
    return regions
