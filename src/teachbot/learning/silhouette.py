"""Silhouette size and shape features of a RoiPic whose pixels have a known size.

The seed's features are scale-free (TinyPic fills its square, colour and
texture are shares of pixels), so a black disc and a black cylinder seen
from above look alike to all of them. When the robot cuts an object out of
its own depth camera it knows the object's distance and resamples the crop
to a fixed size per pixel (:func:`teachbot.agent.recognition.crop`); then
the mask's size *is* the object's size, and this feature keeps it. On
pictures without a known scale (COIL) it is only a shape descriptor with an
arbitrary size, and the seed's learners do not use it.

Values (logarithms of lengths in pixels, then unit-free shape ratios):
long and short side of the minimum-area rectangle, square root of the area,
fill of that rectangle, solidity (area over convex hull area), circularity
(4 pi area / perimeter^2) and the first four Hu moments (log-magnitude).
"""

from __future__ import annotations

import math

import cv2
import numpy as np

from teachbot.types import RoiPic

#: Length of :func:`silhouette_features`' vector.
SILHOUETTE_SIZE = 10


def silhouette_features(roi: RoiPic) -> np.ndarray:
    """The silhouette vector of ``roi``'s mask (module docstring); zeros for an empty mask."""
    if not isinstance(roi, RoiPic):
        raise ValueError(f"expected a RoiPic, got {type(roi).__name__}")
    mask = np.asarray(roi.mask, dtype=bool)
    if mask.ndim != 2:
        raise ValueError(f"RoiPic mask must be 2-d, got shape {mask.shape}")
    out = np.zeros(SILHOUETTE_SIZE, dtype=np.float32)
    area = float(mask.sum())
    if area == 0:
        return out
    m8 = mask.astype(np.uint8)
    contours, _ = cv2.findContours(m8, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)
    contour = max(contours, key=cv2.contourArea)
    (_, _), (a, b), _ = cv2.minAreaRect(contour)
    long, short = max(a, b, 1.0), max(min(a, b), 1.0)
    hull = float(cv2.contourArea(cv2.convexHull(contour)))
    perimeter = float(cv2.arcLength(contour, True))
    hu = cv2.HuMoments(cv2.moments(m8, binaryImage=True)).ravel()[:4]
    out[0] = math.log(long)
    out[1] = math.log(short)
    out[2] = 0.5 * math.log(area)
    out[3] = min(area / (long * short), 1.0)
    out[4] = min(area / hull, 1.0) if hull > 0 else 1.0
    out[5] = min(4.0 * math.pi * area / perimeter**2, 1.0) if perimeter > 0 else 1.0
    out[6:] = -np.sign(hu) * np.log10(np.abs(hu) + 1e-12) / 10.0
    return out
