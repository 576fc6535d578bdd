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
"""

from __future__ import annotations

import threading
import warnings
from collections.abc import Callable, Iterable, Sequence
from pathlib import Path

import cv2
import numpy as np

from teachbot.types import Region
from teachbot.vision.zernike import zernike_basis

SHAPE_LABELS = ("circle", "square", "rectangle", "triangle", "unknown")
LEARNED_CLASSES = ("circle", "quadrilateral", "triangle", "other")
SQUARE_MAX_ASPECT = 1.3
UNKNOWN_BELOW = 0.6

#: Seed step (f): orders and repetitions of the neuro-Zernike vector.
FEATURE_ORDERS = (8, 10, 120, 140)
FEATURE_REPETITIONS = (0, 2, 4, 6)
#: Side of the canonical crop the features are computed on (cached basis).
FEATURE_CROP = 128
#: Gaussian low-pass (crop pixels) applied before the moments, against aliasing.
FEATURE_BLUR_SIGMA = 1.0

DEFAULT_MODEL_PATH = Path(__file__).with_name("models") / "shapes_default.npz"


# --------------------------------------------------------------------------- masks


def _as_mask(mask: np.ndarray) -> np.ndarray:
    arr = np.asarray(mask)
    if arr.ndim != 2 or arr.size == 0:
        raise ValueError(f"expected a non-empty 2-D mask; received shape {arr.shape}")
    if arr.dtype != bool:
        if not np.issubdtype(arr.dtype, np.number):
            raise ValueError(f"expected a bool or numeric mask; received dtype {arr.dtype}")
        arr = arr > 0
    return arr


def prepare_mask(mask: np.ndarray, *, pad: int = 2) -> np.ndarray:
    """Largest object of ``mask``, filled, cropped to its box plus ``pad``: uint8 0/1.

    Raises ``ValueError`` for an empty mask.
    """
    arr = _as_mask(mask).astype(np.uint8)
    contours, _ = cv2.findContours(arr, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
    if not contours:
        raise ValueError("the mask is empty: no object pixel to classify")
    biggest = max(contours, key=lambda c: (cv2.contourArea(c), len(c)))
    x, y, w, h = cv2.boundingRect(biggest)
    out = np.zeros((h + 2 * pad, w + 2 * pad), np.uint8)
    cv2.drawContours(out, [biggest], -1, 1, thickness=cv2.FILLED, offset=(pad - x, pad - y))
    return out


def image_to_mask(image: np.ndarray) -> np.ndarray:
    """Boolean object mask of a picture of one shape, dark on light or light on dark.

    Otsu threshold on grey; the side that covers less of the image border is
    the object.
    """
    arr = np.asarray(image)
    if arr.ndim == 3 and arr.shape[2] in (3, 4):
        arr = cv2.cvtColor(arr[..., :3].astype(np.uint8), cv2.COLOR_RGB2GRAY)
    if arr.ndim != 2 or arr.size == 0:
        raise ValueError(f"expected a grey (H, W) or colour (H, W, 3|4) image; got {arr.shape}")
    grey = arr.astype(np.uint8) if arr.dtype != np.uint8 else arr
    _, bright = cv2.threshold(grey, 0, 1, cv2.THRESH_BINARY | cv2.THRESH_OTSU)
    bright = bright.astype(bool)
    border = np.concatenate([bright[0], bright[-1], bright[:, 0], bright[:, -1]])
    return ~bright if border.mean() > 0.5 else bright


def min_area_aspect(mask: np.ndarray) -> float:
    """Long / short side of the minimum-area rectangle around the largest object."""
    filled = prepare_mask(mask)
    contours, _ = cv2.findContours(filled, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)
    (_, (w, h), _) = cv2.minAreaRect(max(contours, key=cv2.contourArea))
    short = max(min(w, h), 1.0)
    return float(max(w, h, 1.0) / short)


def canonical_crop(mask: np.ndarray, size: int, *, fill: float = 1.0) -> np.ndarray:
    """Float32 ``size x size`` crop: centroid at the centre, farthest pixel at ``fill`` x half side.

    Linear resampling keeps sub-pixel edge information (a grey rim).
    """
    filled = prepare_mask(mask)
    m = cv2.moments(filled, binaryImage=True)
    if m["m00"] <= 0:
        raise ValueError("the mask has zero area")
    cx, cy = m["m10"] / m["m00"], m["m01"] / m["m00"]
    ys, xs = np.nonzero(filled)
    radius = float(np.sqrt(((xs - cx) ** 2 + (ys - cy) ** 2).max())) + 0.5
    scale = fill * (size / 2.0) / radius
    # Pixel centre (cx, cy) -> crop centre ((size - 1) / 2, (size - 1) / 2).
    affine = np.float32(
        [[scale, 0, (size - 1) / 2 - scale * cx], [0, scale, (size - 1) / 2 - scale * cy]]
    )
    return cv2.warpAffine(
        filled.astype(np.float32),
        affine,
        (size, size),
        flags=cv2.INTER_LINEAR,
        borderMode=cv2.BORDER_CONSTANT,
        borderValue=0.0,
    )


# --------------------------------------------------------------------------- features

_FEATURE_MOMENTS = tuple((n, m) for n in FEATURE_ORDERS for m in FEATURE_REPETITIONS)
_M = np.asarray(FEATURE_REPETITIONS, dtype=np.float64) / max(FEATURE_REPETITIONS)
#: Least-squares quadratic fit over the repetitions, as one matrix (steps h-i).
_QUADRATIC_FIT = np.linalg.pinv(np.stack([_M**2, _M, np.ones_like(_M)], axis=1))


def neuro_zernike_moments(mask: np.ndarray) -> np.ndarray:
    """The 16 complex moments of step (f), shape ``(4 orders, 4 repetitions)``."""
    crop = canonical_crop(mask, FEATURE_CROP)
    # Orders 120 and 140 oscillate faster than a 64-pixel radius can resolve;
    # a light low-pass keeps the staircase of the pixel grid (which turns with
    # the object) from aliasing into them. Measured: four-shapes held-out
    # triangles 98.7 % -> 100 % (docs/EVALUATION.md).
    crop = cv2.GaussianBlur(crop, (0, 0), FEATURE_BLUR_SIGMA)
    basis = zernike_basis(FEATURE_CROP, _FEATURE_MOMENTS)
    return basis.moments(crop).reshape(len(FEATURE_ORDERS), len(FEATURE_REPETITIONS))


def neuro_zernike_features(mask: np.ndarray) -> np.ndarray:
    """The seed's 24-value neuro-Zernike vector of one object mask.

    Steps: centroid-centred, radius-normalised unit disc (translation and
    scale invariant; the seed's image-centred disc is not) on a 128 x 128
    crop, low-passed with sigma 1 px against aliasing; moments
    ``n in (8, 10, 120, 140)``, ``m in (0, 2, 4, 6)`` (f); magnitudes divided
    by their maximum (g); per order, a quadratic fitted over ``m`` to the
    magnitudes and one to the phases (unwrapped along ``m``) (h); their three
    coefficients (i). Layout: for each order, 3 magnitude then 3 phase
    coefficients. Only the magnitude half is rotation invariant: a rotation
    by ``a`` adds ``-m a`` to the phases.

    Returns
    -------
    ndarray, shape (24,), float64
    """
    z = neuro_zernike_moments(mask)
    mag = np.abs(z)
    peak = mag.max()
    mag = mag / peak if peak > 0 else mag
    phase = np.unwrap(np.angle(z), axis=1)
    mag_coef = mag @ _QUADRATIC_FIT.T  # (4, 3)
    phase_coef = phase @ _QUADRATIC_FIT.T
    return np.concatenate([mag_coef, phase_coef], axis=1).ravel()


def zernike_magnitude_features(mask: np.ndarray) -> np.ndarray:
    """The 12 magnitude coefficients of :func:`neuro_zernike_features` (no phase)."""
    return neuro_zernike_features(mask).reshape(4, 6)[:, :3].ravel()


def raw_region_features(mask: np.ndarray, *, side: int = 16) -> np.ndarray:
    """The centred, scale-normalised region resampled to ``side x side``, flattened."""
    big = canonical_crop(mask, side * 4)
    return cv2.resize(big, (side, side), interpolation=cv2.INTER_AREA).ravel().astype(np.float64)


def contour_features(mask: np.ndarray) -> np.ndarray:
    """Eight rotation- and scale-invariant numbers of the outer contour.

    Hull circularity ``4 pi A / P^2``, solidity ``A / A_hull``, vertex counts of
    the approximated hull at 2, 4 and 8 % of its perimeter (divided by 10),
    log aspect ratio and extent (``A / A_rect``) of the minimum-area rectangle,
    and the share of the circumscribed circle (centred on the centroid) that
    the object fills.
    """
    filled = prepare_mask(mask)
    contours, _ = cv2.findContours(filled, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)
    contour = max(contours, key=cv2.contourArea)
    area = max(cv2.contourArea(contour), 1e-6)
    hull = cv2.convexHull(contour)
    hull_area = max(cv2.contourArea(hull), 1e-6)
    perimeter = max(cv2.arcLength(hull, True), 1e-6)
    vertices = [len(cv2.approxPolyDP(hull, e * perimeter, True)) / 10.0 for e in (0.02, 0.04, 0.08)]
    (_, (w, h), _) = cv2.minAreaRect(contour)
    long_side, short_side = max(w, h, 1.0), max(min(w, h), 1.0)
    m = cv2.moments(filled, binaryImage=True)
    cx, cy = m["m10"] / max(m["m00"], 1e-9), m["m01"] / max(m["m00"], 1e-9)
    pts = contour.reshape(-1, 2).astype(np.float64)
    r_max = float(np.sqrt(((pts - (cx, cy)) ** 2).sum(axis=1)).max()) + 0.5
    return np.array([
        4 * np.pi * hull_area / perimeter**2,
        area / hull_area,
        *vertices,
        np.log(long_side / short_side),
        area / (long_side * short_side),
        float(m["m00"]) / (np.pi * r_max**2),
    ])


def neuro_zernike_contour_features(mask: np.ndarray) -> np.ndarray:
    """The 24 neuro-Zernike values followed by the 8 :func:`contour_features`."""
    return np.concatenate([neuro_zernike_features(mask), contour_features(mask)])


def _haar_level(x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """One level of the orthonormal 2-D Haar transform: approximation and 3 details."""
    a, b = x[0::2, 0::2], x[0::2, 1::2]
    c, d = x[1::2, 0::2], x[1::2, 1::2]
    return (a + b + c + d) / 2, (a - b + c - d) / 2, (a + b - c - d) / 2, (a - b - c + d) / 2


def wavelet_features(mask: np.ndarray, *, levels: int = 3) -> np.ndarray:
    """Haar wavelet features of the centred 64x64 region (seed 000 Table 3 "Neuro WT").

    The ``8 x 8`` approximation after three levels plus the energy of each
    detail band (horizontal, vertical, diagonal per level): 73 values. Like
    the raw region, not rotation invariant.
    """
    x = canonical_crop(mask, 64).astype(np.float64)
    energies = []
    for _ in range(levels):
        x, *details = _haar_level(x)
        energies.extend(float((d * d).mean()) for d in details)
    return np.concatenate([x.ravel() / 2**levels, energies])


_HOUGH_CROP = 128
_HOUGH_RADIUS = 0.85 * _HOUGH_CROP / 2


def _edges(mask: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    crop = canonical_crop(mask, _HOUGH_CROP, fill=0.85)
    binary = (crop > 0.5).astype(np.uint8) * 255
    return binary, cv2.Canny(binary, 50, 150)


def _distinct_lines(lines: np.ndarray | None, limit: int = 12) -> list[tuple[float, float]]:
    """Strongest Hough lines with near-duplicates (same side of the shape) removed."""
    kept: list[tuple[float, float]] = []
    if lines is None:
        return kept
    for rho, theta in lines[:, :2]:
        duplicate = False
        for r0, t0 in kept:
            dt = abs(theta - t0)
            same = dt < np.radians(12) and abs(rho - r0) < 12
            flipped = abs(dt - np.pi) < np.radians(12) and abs(rho + r0) < 12
            if same or flipped:
                duplicate = True
                break
        if not duplicate:
            kept.append((float(rho), float(theta)))
            if len(kept) >= limit:
                break
    return kept


def _circle_fit(edges: np.ndarray) -> float:
    """Share of edge pixels within 2 px of the best Hough circle near the crop centre."""
    ys, xs = np.nonzero(edges)
    if xs.size == 0:
        return 0.0
    circles = cv2.HoughCircles(
        edges,
        cv2.HOUGH_GRADIENT,
        dp=1,
        minDist=_HOUGH_CROP,
        param1=150,
        param2=10,
        minRadius=int(_HOUGH_RADIUS * 0.6),
        maxRadius=int(_HOUGH_RADIUS * 1.1),
    )
    if circles is None:
        return 0.0
    cx, cy, r = circles[0, 0]
    dist = np.abs(np.hypot(xs - cx, ys - cy) - r)
    return float((dist <= 2.0).mean())


def _hough_lines(edges: np.ndarray) -> tuple[list[tuple[float, float]], np.ndarray | None]:
    lines = cv2.HoughLinesWithAccumulator(edges, 1, np.pi / 180, 20)
    if lines is not None:
        # OpenCV 4 gives (N, 1, 3), OpenCV 5 (N, 3): rows (rho, theta, votes).
        lines = lines.reshape(-1, 3)
        lines = lines[np.argsort(-lines[:, 2], kind="stable")]
    return _distinct_lines(lines), lines


def hough_features(mask: np.ndarray) -> np.ndarray:
    """Hough statistics: circle fit, distinct-line counts by vote level, top votes, angles."""
    _, edges = _edges(mask)
    fit = _circle_fit(edges)
    distinct, lines = _hough_lines(edges)
    votes = np.zeros(8)
    counts = np.zeros(5)
    angle_hist = np.zeros(6)
    if lines is not None:
        edge_count = max(int(edges.sum() // 255), 1)
        strength = {}
        for rho, theta, acc in lines:
            key = min(distinct, key=lambda d: abs(d[0] - rho) + 40 * abs(d[1] - theta))
            strength[key] = max(strength.get(key, 0.0), float(acc))
        top = sorted(strength.values(), reverse=True)[:8]
        votes[: len(top)] = np.array(top) / edge_count
        for i, level in enumerate((0.05, 0.08, 0.12, 0.16, 0.22)):
            counts[i] = sum(1 for v in strength.values() if v / edge_count >= level)
        angles = [t for (_, t) in distinct[:4]]
        for i in range(len(angles)):
            for j in range(i + 1, len(angles)):
                d = abs(angles[i] - angles[j]) % np.pi
                d = min(d, np.pi - d)
                angle_hist[min(int(d / (np.pi / 2) * 6), 5)] += 1
    return np.concatenate([[fit], counts, votes, angle_hist])


def _harris_response(mask: np.ndarray) -> np.ndarray:
    binary, _ = _edges(mask)
    # Smoothing first: on a raw binary mask every stair step of a slanted
    # edge is a "corner".
    smooth = cv2.GaussianBlur(np.float32(binary) / 255.0, (0, 0), 2.0)
    return cv2.cornerHarris(smooth, 7, 3, 0.06)


def _corner_points(response: np.ndarray, level: float) -> np.ndarray:
    """Centres of blobs of response above ``level`` x peak, merged within 12 px."""
    peak = float(response.max())
    if peak <= 0:
        return np.zeros((0, 2))
    _, _, _, centres = cv2.connectedComponentsWithStats((response > level * peak).astype(np.uint8))
    kept: list[np.ndarray] = []
    for c in centres[1:]:
        if all(np.hypot(*(c - k)) > 12 for k in kept):
            kept.append(c)
    return np.array(kept).reshape(-1, 2)


def _harris_corners(mask: np.ndarray, level: float) -> np.ndarray:
    return _corner_points(_harris_response(mask), level)


def harris_features(mask: np.ndarray) -> np.ndarray:
    """Harris statistics: corner counts at 5 response levels, angular gaps of corners."""
    response = _harris_response(mask)
    peak = float(response.max())
    counts = np.zeros(5)
    gaps = np.zeros(6)
    if peak > 0:
        for i, level in enumerate((0.05, 0.1, 0.2, 0.3, 0.5)):
            counts[i] = len(_corner_points(response, level))
        pts = _corner_points(response, 0.2) - (_HOUGH_CROP - 1) / 2
        if len(pts):
            ang = np.sort(np.arctan2(pts[:, 1], pts[:, 0]))
            gap = np.diff(np.concatenate([ang, ang[:1] + 2 * np.pi])) / (2 * np.pi)
            top = np.sort(gap)[::-1][:6]
            gaps[: len(top)] = top
    return np.concatenate([np.minimum(counts, 20) / 10.0, gaps])


# --------------------------------------------------------------------------- decisions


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
    from teachbot.vision.drawing import quad_aspect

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


class ContourShapeClassifier(ShapeClassifier):
    """Fast rules on the outer contour: polygon vertices, circularity, solidity.

    ``solidity = area / hull area`` below 0.85 (stars, crosses, L shapes) is
    ``other``; circularity ``4 pi A / P^2`` of the hull above 0.86 with more
    than 6 polygon vertices is a circle; otherwise 3 or 4 vertices of the
    approximated hull (tolerance 4 % of its perimeter) give triangle or
    quadrilateral. The confidence is how well the chosen model fits.
    """

    name = "contour"

    def predict_one(self, mask: np.ndarray) -> tuple[str, float]:
        filled = prepare_mask(mask)
        contours, _ = cv2.findContours(filled, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)
        contour = max(contours, key=cv2.contourArea)
        area = cv2.contourArea(contour)
        hull = cv2.convexHull(contour)
        hull_area = cv2.contourArea(hull)
        if area < 4 or hull_area <= 0:
            return "other", 0.0
        solidity = area / hull_area
        perimeter = cv2.arcLength(hull, True)
        circularity = 4 * np.pi * hull_area / perimeter**2
        poly = cv2.approxPolyDP(hull, 0.04 * perimeter, True)
        vertices = len(poly)
        if solidity < 0.85:
            return "other", float(np.clip((0.85 - solidity) / 0.2 + 0.6, 0, 1))
        if circularity > 0.86 and vertices > 4:
            return "circle", float(np.clip((circularity - 0.80) / 0.12, 0, 1))
        if vertices in (3, 4):
            fit = cv2.contourArea(poly) / hull_area
            label = "triangle" if vertices == 3 else "quadrilateral"
            return label, float(np.clip(1 - abs(1 - fit) * 2, 0.6, 1))
        return "other", 0.7

    def predict_learned(self, masks: Sequence[np.ndarray]) -> list[tuple[str, float]]:
        return [self.predict_one(m) for m in masks]


class HoughShapeClassifier(ShapeClassifier):
    """Rules on the Hough transform (seed 000 Table 3 "Hough Transform").

    A circle when at least 70 % of the edge pixels lie on the Hough circle;
    otherwise the number of distinct strong lines (votes >= 8 % of the edge
    pixels): 3 -> triangle, 4 -> quadrilateral, else other.
    """

    name = "hough"

    def predict_one(self, mask: np.ndarray) -> tuple[str, float]:
        f = hough_features(mask)
        fit, strong = f[0], int(f[2])
        if fit >= 0.7:
            return "circle", float(min(1.0, fit + 0.1))
        if strong == 3:
            return "triangle", float(np.clip(1.5 * f[1 + 5 + 2] / 0.2, 0.6, 1.0))
        if strong == 4:
            return "quadrilateral", float(np.clip(1.5 * f[1 + 5 + 3] / 0.15, 0.6, 1.0))
        return "other", 0.6

    def predict_learned(self, masks: Sequence[np.ndarray]) -> list[tuple[str, float]]:
        return [self.predict_one(m) for m in masks]


class HarrisShapeClassifier(ShapeClassifier):
    """Rules on Harris corners (seed 000 Table 3 "Harris Corner Detection").

    Corners are blobs of (smoothed) response above 20 % of the peak: 0-1 or
    more than 6 -> circle (a smooth rim has no dominant corners), 3 ->
    triangle, 4 -> quadrilateral, else other.
    """

    name = "harris"

    def predict_one(self, mask: np.ndarray) -> tuple[str, float]:
        n = len(_harris_corners(mask, 0.2))
        if n <= 1 or n > 6:
            return "circle", 0.7
        if n == 3:
            return "triangle", 0.9
        if n == 4:
            return "quadrilateral", 0.9
        return "other", 0.6

    def predict_learned(self, masks: Sequence[np.ndarray]) -> list[tuple[str, float]]:
        return [self.predict_one(m) for m in masks]


def _drawing_features(mask: np.ndarray) -> np.ndarray:
    from teachbot.vision.drawing import drawing_features

    return drawing_features(mask)


MLP_FEATURES: dict[str, Callable[[np.ndarray], np.ndarray]] = {
    "neuro_zernike": neuro_zernike_features,
    "zernike_mag": zernike_magnitude_features,
    "neuro_contour": contour_features,
    "zernike_contour": neuro_zernike_contour_features,
    "neuro_hough": hough_features,
    "neuro_harris": harris_features,
    "raw_nn": raw_region_features,
    "neuro_wt": wavelet_features,
    "drawn_contour": _drawing_features,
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


def _with_composites(models: dict[str, ShapeClassifier]) -> dict[str, ShapeClassifier]:
    """Add ``default`` to ``models`` when its parts are there."""
    from teachbot.vision.shape_default import DefaultShapeConfig, build_default

    config = DefaultShapeConfig()
    if config.silhouette in models and config.drawing in models:
        models["default"] = build_default(models, config)
    return models


# --------------------------------------------------------------------------- model files


def save_models(classifiers: Iterable[ShapeClassifier], path: str | Path) -> Path:
    """Write the trained MLP classifiers' arrays to one ``.npz`` (no pickle)."""
    arrays: dict[str, np.ndarray] = {}
    names = []
    for clf in classifiers:
        if isinstance(clf, MLPShapeClassifier):
            arrays.update(clf.arrays())
            names.append(clf.name)
    if not names:
        raise ValueError("no trained MLP classifier to save")
    arrays["names"] = np.array(names, dtype=str)
    return _write_arrays(arrays, path)


def _write_arrays(arrays: dict[str, np.ndarray], path: str | Path) -> Path:
    import io

    from teachbot.io_atomic import atomic_write

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    buffer = io.BytesIO()
    np.savez_compressed(buffer, **arrays)
    # Temporary file, sync, rename: a full disk or a kill leaves the old model.
    return atomic_write(path, buffer.getvalue())


def model_names(path: str | Path) -> list[str]:
    """Names of the MLP classifiers stored in the model file at ``path``."""
    with np.load(Path(path), allow_pickle=False) as data:
        return [str(n) for n in data["names"]] if "names" in data.files else []


def merge_models(classifiers: Iterable[ShapeClassifier], path: str | Path) -> Path:
    """Replace only the given trained MLPs in the existing model file ``path``.

    The other classifiers stored there are kept as they are; the file is
    rewritten atomically. Raises ``ValueError`` if ``path`` is not a model file.
    """
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"cannot merge into {path}: no such model file")
    with np.load(path, allow_pickle=False) as data:
        arrays = {k: data[k] for k in data.files}
    names = [str(n) for n in arrays.get("names", np.array([], dtype=str))]
    fresh = [c for c in classifiers if isinstance(c, MLPShapeClassifier)]
    if not fresh:
        raise ValueError("no trained MLP classifier to merge")
    for clf in fresh:
        arrays = {k: v for k, v in arrays.items() if not k.startswith(f"{clf.name}/")}
        arrays.update(clf.arrays())
        if clf.name not in names:
            names.append(clf.name)
    arrays["names"] = np.array(names, dtype=str)
    return _write_arrays(arrays, path)


def load_models(path: str | Path = DEFAULT_MODEL_PATH) -> dict[str, ShapeClassifier]:
    """All classifiers: MLPs from the ``.npz`` at ``path``, plus the rule classifiers."""
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"shape model file not found: {path} (run 'teachbot shapes train')")
    with np.load(path, allow_pickle=False) as data:
        arrays = {k: data[k] for k in data.files}
    out: dict[str, ShapeClassifier] = {}
    for name in CLASSIFIER_NAMES:
        if name in MLP_FEATURES:
            if f"{name}/w0" in arrays:
                out[name] = MLPShapeClassifier(name, MLP_FEATURES[name]).load_arrays(arrays)
        elif name in RULE_CLASSIFIERS:
            out[name] = make_classifier(name)
    return _with_composites(out)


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


# --------------------------------------------------------------------------- public entry points


def classify_mask(mask: np.ndarray) -> tuple[str, float]:
    """Shape label and confidence of one object mask (shipped :data:`DEFAULT_CLASSIFIER`).

    Silhouettes and outline drawings alike (:mod:`teachbot.vision.shape_default`).
    """
    return default_classifier().predict([_as_mask(mask)])[0]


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
    return clf.predict([_as_mask(mask)])[0]


def label_shapes(regions: list[Region]) -> list[Region]:
    """Set ``shape`` and ``shape_confidence`` of each region from its ``roi.mask`` (in place).

    Uses the shipped :data:`DEFAULT_CLASSIFIER` (silhouettes: 8
    contour-geometry values -> MLP, about 0.3 ms; outline drawings:
    ``drawn_contour``). A region whose mask is empty gets ``"unknown"`` with
    confidence 0.
    """
    clf = default_classifier()
    for region in regions:
        mask = np.asarray(region.roi.mask)
        if mask.ndim != 2 or not mask.any():
            region.shape, region.shape_confidence = "unknown", 0.0
            continue
        region.shape, region.shape_confidence = clf.predict([mask])[0]
    return regions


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
        _with_composites(out)
    return out
