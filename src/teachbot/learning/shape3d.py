"""3-D shape features of an object from the depth points of one view.

The silhouette (:mod:`teachbot.learning.silhouette`) sees the projected
outline only: a disc and a ball are both round from above, a can and a
cylinder of similar width look alike. The robot's depth camera knows more:
every object pixel is a point in the world frame, with the floor at
``z = 0``. From those points this module computes a small vector that is
invariant to the object's yaw and position on the floor:

* ``log`` of the height (a high percentile of ``z``) and of the horizontal
  spread of the top band and of all points (principal axes, metres);
* how the points fill the height: shares of the points within 2, 5, 10 and
  20 mm of the top (a flat top gathers them near it, a sphere spreads them)
  and a 5-bin histogram of ``z / height``;
* how far the lower points reach out beside the top (a mug's handle, a
  sphere's bulge): the 95th percentile of their horizontal distance to the
  top's centre over the top's own.

Views from the robot's camera carry their points in a :class:`DepthRoi` (a
:class:`~teachbot.types.RoiPic` with an optional ``points`` array); a plain
RoiPic (a still photo, COIL) has none and gets the zero vector, so the
feature is only useful for ensembles trained on depth views.

Pure: arrays in, arrays out.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from teachbot.types import RoiPic

#: Length of :func:`shape3d_features`' vector.
SHAPE3D_SIZE = 15
#: Top bands (metres below the top) whose point shares are features.
TOP_BANDS = (0.002, 0.005, 0.010, 0.020)
#: Points at least this high (metres) are the object's (below: floor noise).
MIN_Z = 0.002
#: Fewer points than this give the zero vector (nothing to measure).
MIN_POINTS = 20
_EPS = 1e-3  # metres: log floor for lengths (1 mm)


@dataclass(frozen=True)
class DepthRoi(RoiPic):
    """A RoiPic cut out of a depth view, with the object's 3-D points.

    Attributes
    ----------
    points : ndarray (n, 3) or None
        The object's points in a frame with ``z`` up and the floor at
        ``z = 0`` (metres); None when the view had no depth.
    """

    points: np.ndarray | None = None


def _axes(xy: np.ndarray) -> tuple[float, float]:
    """Long and short principal spread (2 standard deviations) of horizontal points."""
    if xy.shape[0] < 3:
        return _EPS, _EPS
    cov = np.cov(xy.T)
    ev = np.sort(np.linalg.eigvalsh(cov))[::-1]
    return (max(2.0 * math.sqrt(max(ev[0], 0.0)), _EPS),
            max(2.0 * math.sqrt(max(ev[1], 0.0)), _EPS))


def points_features(points: np.ndarray) -> np.ndarray:
    """The 3-D shape vector (module docstring) of object points ``(n, 3)``, z up.

    Zeros when fewer than :data:`MIN_POINTS` points are above the floor.
    ValueError for an array that is not ``(n, 3)`` or holds non-finite values.
    """
    p = np.asarray(points, dtype=np.float64)
    if p.ndim != 2 or p.shape[1] != 3:
        raise ValueError(f"points must be an (n, 3) array, got shape {p.shape}")
    if not np.all(np.isfinite(p)):
        raise ValueError("points must be finite (drop invalid depth pixels first)")
    out = np.zeros(SHAPE3D_SIZE, dtype=np.float32)
    p = p[p[:, 2] > MIN_Z]
    if p.shape[0] < MIN_POINTS:
        return out
    z = p[:, 2]
    height = float(np.percentile(z, 98))
    top = p[z >= height - TOP_BANDS[1]]
    if top.shape[0] < 3:  # a spike above the rest: use the top band of 1 cm
        top = p[z >= height - TOP_BANDS[2]]
    top_long, top_short = _axes(top[:, :2])
    all_long, all_short = _axes(p[:, :2])
    centre = top[:, :2].mean(axis=0)  # a mean, not a per-axis median: yaw-invariant
    r_top = float(np.percentile(np.hypot(*(top[:, :2] - centre).T), 95))
    below = p[z < height - TOP_BANDS[2]]
    r_below = (float(np.percentile(np.hypot(*(below[:, :2] - centre).T), 95))
               if below.shape[0] >= 3 else r_top)
    out[0] = math.log(max(height, _EPS))
    out[1] = math.log(top_long)
    out[2] = math.log(top_short)
    out[3] = math.log(all_long)
    out[4] = math.log(all_short)
    out[5] = math.log(max(r_below, _EPS) / max(r_top, _EPS))
    for i, band in enumerate(TOP_BANDS):
        out[6 + i] = float(np.mean(z >= height - band))
    hist, _ = np.histogram(np.clip(z / height, 0.0, 1.0), bins=5, range=(0.0, 1.0))
    out[10:15] = hist / p.shape[0]
    return out


def shape3d_features(roi: RoiPic) -> np.ndarray:
    """The 3-D shape vector of a :class:`DepthRoi`'s points; zeros for a RoiPic without."""
    if not isinstance(roi, RoiPic):
        raise ValueError(f"expected a RoiPic, got {type(roi).__name__}")
    points = getattr(roi, "points", None)
    if points is None:
        return np.zeros(SHAPE3D_SIZE, dtype=np.float32)
    return points_features(points)
