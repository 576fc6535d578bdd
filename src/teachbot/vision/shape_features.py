"""Feature vectors of one object mask for the learned shape classifiers.

The seed's neuro-Zernike vector (seed 000 §2A.5 steps f-i), its magnitude
half, the contour geometry, the raw centred region and Haar wavelets (the
rows of seed 000 Table 3). Hough and Harris statistics are in
:mod:`teachbot.vision.shape_hough`, the drawing reader's in
:mod:`teachbot.vision.drawing`.
"""

from __future__ import annotations

import cv2
import numpy as np

from teachbot.vision.shape_masks import canonical_crop, prepare_mask
from teachbot.vision.zernike import zernike_basis

#: Seed step (f): orders and repetitions of the neuro-Zernike vector.
FEATURE_ORDERS = (8, 10, 120, 140)
FEATURE_REPETITIONS = (0, 2, 4, 6)
#: Side of the canonical crop the features are computed on (cached basis).
FEATURE_CROP = 128
#: Gaussian low-pass (crop pixels) applied before the moments, against aliasing.
FEATURE_BLUR_SIGMA = 1.0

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
