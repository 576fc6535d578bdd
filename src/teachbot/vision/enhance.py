"""Pre-processing: median denoising and the fuzzy contrast intensification of
seed 000 eq. (1).

Fuzzy intensification: each grey level ``p`` is a fuzzy singleton with
membership ``mu = p / 255``; the INT operator

    T(mu) = 2 mu^2              for 0 <= mu <= 0.5
          = 1 - 2 (1 - mu)^2    for 0.5 < mu <= 1

pushes memberships away from 0.5 (darker stays dark, brighter gets
brighter), and defuzzification maps back to ``255 * T(mu)``. With only 256
grey levels the whole chain is a lookup table, applied by ``cv2.LUT``.
"""

from __future__ import annotations

import cv2
import numpy as np

from teachbot.vision.image import check_array


def int_operator(mu: np.ndarray) -> np.ndarray:
    """The INT (intensification) operator of seed 000 eq. (1) on memberships in [0, 1]."""
    mu = np.asarray(mu, dtype=np.float64)
    return np.where(mu <= 0.5, 2.0 * mu**2, 1.0 - 2.0 * (1.0 - mu) ** 2)


def fuzzy_lut(iterations: int = 1) -> np.ndarray:
    """The 256-entry table of ``iterations`` applications of eq. (1), uint8."""
    if iterations < 0:
        raise ValueError(f"iterations must be >= 0, got {iterations}")
    mu = np.arange(256, dtype=np.float64) / 255.0
    for _ in range(iterations):
        mu = int_operator(mu)
    return np.clip(np.round(mu * 255.0), 0, 255).astype(np.uint8)


def fuzzy_intensify(image: np.ndarray, *, iterations: int = 1) -> np.ndarray:
    """Fuzzy contrast intensification (seed 000 eq. 1) of a grey or colour image.

    Each channel goes through the same table, so a colour image keeps its
    hue roughly while contrast grows. Returns uint8 of the input's shape.
    """
    arr = check_array(image)
    return cv2.LUT(np.ascontiguousarray(arr), fuzzy_lut(iterations))


def median_denoise(image: np.ndarray, *, ksize: int = 3) -> np.ndarray:
    """Median filter against salt-and-pepper noise (OpenCV ``medianBlur``).

    ``ksize`` must be odd and >= 3.
    """
    if ksize < 3 or ksize % 2 == 0:
        raise ValueError(f"ksize must be an odd integer >= 3, got {ksize}")
    arr = check_array(image)
    if arr.ndim == 3 and arr.shape[2] == 4:
        arr = arr[:, :, :3]
    return cv2.medianBlur(np.ascontiguousarray(arr), ksize)
