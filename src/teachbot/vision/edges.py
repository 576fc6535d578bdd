"""Edge operators: Sobel, fuzzy Sobel (seed 000 Table 2), Laplace and Canny
with the low threshold at 0.4 of the high one (seed 001 eq. 23).

Every function takes any accepted image (see :mod:`teachbot.vision.image`),
works on its grey version and returns a ``bool`` edge map of the same
height and width.
"""

from __future__ import annotations

import cv2
import numpy as np

from teachbot.vision.enhance import int_operator
from teachbot.vision.image import as_grey

CANNY_RATIO = 0.4  # seed 001 eq. (23): th1 = 0.4 * th2

# Membership of each grey level, plain and after the INT operator (seed 000 eq. 1);
# a table lookup fuzzifies a whole frame at once.
_MU = (np.arange(256, dtype=np.float32) / 255.0).astype(np.float32)
_MU_INT = int_operator(_MU).astype(np.float32)


def sobel_magnitude(grey: np.ndarray) -> np.ndarray:
    """Gradient magnitude of a grey uint8 or float image by 3x3 Sobel, float32."""
    gx = cv2.Sobel(grey, cv2.CV_32F, 1, 0, ksize=3)
    gy = cv2.Sobel(grey, cv2.CV_32F, 0, 1, ksize=3)
    return cv2.magnitude(gx, gy)


def _otsu_on(values: np.ndarray, scale: float) -> np.ndarray:
    v8 = cv2.convertScaleAbs(values, alpha=scale)
    _, binary = cv2.threshold(v8, 0, 255, cv2.THRESH_BINARY | cv2.THRESH_OTSU)
    return binary > 0


def sobel_edges(image: np.ndarray, *, threshold: float | None = None) -> np.ndarray:
    """Sobel edges: gradient magnitude above ``threshold`` (grey levels per pixel).

    With ``threshold=None`` the threshold is chosen by Otsu's method on the
    magnitude, as MATLAB's ``edge(I, 'sobel')`` picks one automatically.
    """
    mag = sobel_magnitude(as_grey(image))
    if threshold is None:
        return _otsu_on(mag, 255.0 / max(float(mag.max()), 1e-6))
    return mag > threshold


def fuzzy_sobel_edges(
    image: np.ndarray, *, threshold: float | None = None, intensify: bool = True
) -> np.ndarray:
    """Fuzzy Sobel edges (seed 000 Table 2): fuzzify, Sobel on memberships, defuzzify.

    1. fuzzify: grey level -> membership ``mu = p / 255``; with ``intensify``
       the INT operator of eq. (1) sharpens the memberships first;
    2. Sobel gradient of the membership plane (float32);
    3. defuzzify: the gradient magnitude of memberships (0 to about 5.7) is a
       degree of "edgeness"; a crisp edge is where it exceeds ``threshold``
       (membership units; Otsu when None).

    The seed's implementation took 48.8 s per image; vectorised it is a few
    milliseconds (see docs/BENCHMARKS.md).
    """
    grey = as_grey(image)
    mu = (_MU_INT if intensify else _MU)[grey]
    mag = sobel_magnitude(mu)
    if threshold is None:
        return _otsu_on(mag, 255.0 / max(float(mag.max()), 1e-6))
    return mag > threshold


def laplace_edges(image: np.ndarray, *, threshold: float | None = None) -> np.ndarray:
    """Laplacian edges: absolute 3x3 Laplacian above ``threshold`` (Otsu when None)."""
    lap = np.abs(cv2.Laplacian(as_grey(image), cv2.CV_32F, ksize=3))
    if threshold is None:
        return _otsu_on(lap, 255.0 / max(float(lap.max()), 1e-6))
    return lap > threshold


def canny_edges(
    image: np.ndarray,
    *,
    high: float = 100.0,
    low: float | None = None,
    blur_sigma: float = 1.0,
) -> np.ndarray:
    """Canny edges (seed 001 eq. 15-23): Gaussian smoothing, gradient, NMS, hysteresis.

    ``low`` defaults to ``0.4 * high`` (seed 001 eq. 23). ``blur_sigma=0``
    skips the Gaussian step.
    """
    grey = as_grey(image)
    if blur_sigma > 0:
        grey = cv2.GaussianBlur(grey, (0, 0), blur_sigma)
    lo = CANNY_RATIO * high if low is None else low
    if lo > high:
        raise ValueError(f"low threshold {lo} is above the high threshold {high}")
    return cv2.Canny(grey, lo, high) > 0
