"""Region quality: seed 002 eq. (2) and intersection over union."""

from __future__ import annotations

import math

from teachbot.types import BBox


def _check(box: BBox, name: str) -> None:
    if len(box) != 4 or box[2] < 0 or box[3] < 0:
        raise ValueError(f"{name} must be (x, y, w, h) with w, h >= 0, got {box!r}")


def roi_quality(found: BBox, truth: BBox) -> float:
    """The RoI quality ``q`` of seed 002 eq. (2).

    ``q = (A_RF - |A_RF - A_GT|) / (A_GT + |A_RF - A_GT| + d_e(POS_GT, POS_RF))``

    with ``A`` the box areas in pixels, ``d_e`` the Euclidean distance of the
    boxes' reference points (here the top-left corner, OpenCV's rectangle
    origin), ``RF`` the found box and ``GT`` the ground truth. A perfect box
    gives 1; a box of the right size but shifted, or of the wrong size, less;
    a box much smaller than the truth can give a negative q (as the seed's
    banana minimum -0.383 shows).
    """
    _check(found, "found")
    _check(truth, "truth")
    a_rf = float(found[2] * found[3])
    a_gt = float(truth[2] * truth[3])
    if a_gt <= 0:
        raise ValueError(f"ground-truth box has zero area: {truth!r}")
    diff = abs(a_rf - a_gt)
    dist = math.hypot(found[0] - truth[0], found[1] - truth[1])
    return (a_rf - diff) / (a_gt + diff + dist)


def iou(a: BBox, b: BBox) -> float:
    """Intersection over union of two ``(x, y, w, h)`` boxes."""
    _check(a, "a")
    _check(b, "b")
    ix = max(0.0, min(a[0] + a[2], b[0] + b[2]) - max(a[0], b[0]))
    iy = max(0.0, min(a[1] + a[3], b[1] + b[3]) - max(a[1], b[1]))
    inter = ix * iy
    union = a[2] * a[3] + b[2] * b[3] - inter
    return float(inter / union) if union > 0 else 0.0
