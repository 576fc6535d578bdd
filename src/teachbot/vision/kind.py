"""3-D object kind from an object's points above its support (issue 10 §3).

The head camera's 2-D outline cannot tell a cube from a cylinder (both look
like blobs from 40 degrees above); the 3-D points of the object can. From the
points of one object, in the support plane's frame (``z`` = height above the
support), :func:`kind_features` measures

* ``height``: the top above the support;
* the *top face*: the points within ``top_band`` of the top; a flat-topped
  object (cube, box, cylinder, disc, can, mug, prism) shows a large flat face,
  a round one (sphere, ball, banana) only a small cap;
* the top face's outline seen from above: the fill of its convex hull in the
  minimum-area rectangle (1 square, 0.785 circle, 0.5 triangle), its sides;
* a sphere fitted to all points (radius and RMS residual);
* a vertical cylinder fitted to the side points (radius, residual) and how far
  points reach beyond it (a mug's handle);
* the length and width of all points seen from above (a banana is long).

:func:`classify_kind` turns them into one of :data:`KINDS` by rules whose
numbers are physical sizes (see :class:`KindParams`), and a confidence: how
clearly the deciding measurements sit on their side of the thresholds.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import cast

import cv2
import numpy as np

#: The kinds this module names (the simulator's scenes hold these).
KINDS: tuple[str, ...] = (
    "cube", "box", "cylinder", "disc", "prism", "sphere", "can", "mug", "ball", "banana",
)

#: The 2-D outline each kind shows from above (for ``Region.shape`` words).
TOP_OUTLINE: dict[str, str] = {
    "cube": "square", "box": "rectangle", "cylinder": "circle", "disc": "circle",
    "prism": "triangle", "sphere": "circle", "can": "circle", "mug": "circle",
    "ball": "circle", "banana": "rectangle",
}


@dataclass(frozen=True)
class KindFeatures:
    """Measurements of one object (metres unless said otherwise); see the module text."""

    n_points: int
    height: float
    top_share: float
    top_length: float
    top_width: float
    top_fill: float
    top_area: float
    sphere_radius: float
    sphere_rms: float
    sphere_centre_height: float
    side_radius: float
    side_rms: float
    side_reach: float
    length: float
    width: float
    section_radius: float
    section_rms: float  # 1.0 (and radius 0) when not measured: objects under 1.5:1

    def to_dict(self) -> dict[str, float]:
        return asdict(self)


@dataclass(frozen=True)
class KindParams:
    """Thresholds of :func:`classify_kind` (metres unless said otherwise).

    The scenes' sizes (robot/sim/scenes.py) put the borders here: a can is
    90 mm high, a cylinder at most 75; a disc at most 25 mm, anything flat-topped
    else at least 30; a ball is 60 mm across, a sphere at most 55; a mug 55 mm
    across with a handle, a cylinder at most 50; a cube's three sides are
    equal, a box's longest and shortest differ by at least 10 mm.

    Attributes
    ----------
    top_band : points within this of the top are the top face.
    min_points : fewer points give ``"unknown"``.
    round_rms, round_height : a sphere fit this good (RMS), with the height
        equal to the diameter within ``round_height``, is a round object.
    section_rms, section_height, banana_aspect : a long object (length / width
        at least ``banana_aspect``) whose cross-section is a circle (RMS) as
        wide as it is high (within ``section_height``) is a banana.
    ball_diameter, disc_height, can_height, mug_diameter, handle_reach,
    triangle_fill, round_side_rms, max_round_radius, cube_spread :
        the borders between kinds named above (see :func:`classify_kind`).
    """

    top_band: float = 0.003
    min_points: int = 8
    round_rms: float = 0.0005
    round_height: float = 0.003
    section_rms: float = 0.001
    section_height: float = 0.005
    banana_aspect: float = 2.0
    ball_diameter: float = 0.0575
    disc_height: float = 0.0275
    can_height: float = 0.082
    mug_diameter: float = 0.0525
    handle_reach: float = 0.006
    triangle_fill: float = 0.7
    round_side_rms: float = 0.0005
    max_round_radius: float = 0.05
    cube_spread: float = 0.0065


def _plane_frame(normal: np.ndarray) -> np.ndarray:
    """Rows: two horizontal axes and the normal (rotation world -> plane frame)."""
    n = normal / np.linalg.norm(normal)
    a = np.array([1.0, 0.0, 0.0]) if abs(n[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    e1 = np.cross(n, a)
    e1 /= np.linalg.norm(e1)
    return np.stack([e1, np.cross(n, e1), n])


def to_support_frame(points: np.ndarray, normal: np.ndarray, offset: float) -> np.ndarray:
    """World points ``(N, 3)`` in a frame whose z is the height above the plane
    ``normal . X = offset`` and whose x, y lie in it."""
    rot = _plane_frame(np.asarray(normal, dtype=float))
    local = np.asarray(points, dtype=float) @ rot.T
    local[:, 2] -= offset
    return cast(np.ndarray, local)


def fit_sphere(points: np.ndarray) -> tuple[np.ndarray, float, float]:
    """Least-squares sphere ``(centre, radius, rms distance)`` through ``(N, 3)`` points."""
    a = np.column_stack([2 * points, np.ones(len(points))])
    b = (points**2).sum(axis=1)
    sol, *_ = np.linalg.lstsq(a, b, rcond=None)
    centre = sol[:3]
    radius = math.sqrt(max(float(sol[3] + centre @ centre), 0.0))
    rms = float(np.sqrt(np.mean((np.linalg.norm(points - centre, axis=1) - radius) ** 2)))
    return centre, radius, rms


def fit_circle(xy: np.ndarray) -> tuple[np.ndarray, float, float]:
    """Least-squares circle ``(centre, radius, rms distance)`` through ``(N, 2)`` points."""
    a = np.column_stack([2 * xy, np.ones(len(xy))])
    b = (xy**2).sum(axis=1)
    sol, *_ = np.linalg.lstsq(a, b, rcond=None)
    centre = sol[:2]
    radius = math.sqrt(max(float(sol[2] + centre @ centre), 0.0))
    rms = float(np.sqrt(np.mean((np.linalg.norm(xy - centre, axis=1) - radius) ** 2)))
    return centre, radius, rms


def _circles_through(p: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Circles through point triples ``(M, 3, 2)``: centres ``(M, 2)``, radii ``(M,)``
    and which triples were not collinear."""
    ax, ay, bx, by, cx, cy = (p[:, i, j] for i in range(3) for j in range(2))
    d = 2 * (ax * (by - cy) + bx * (cy - ay) + cx * (ay - by))
    ok = np.abs(d) > 1e-12
    d = np.where(ok, d, 1.0)
    a2, b2, c2 = ax * ax + ay * ay, bx * bx + by * by, cx * cx + cy * cy
    centres = np.column_stack([(a2 * (by - cy) + b2 * (cy - ay) + c2 * (ay - by)) / d,
                               (a2 * (cx - bx) + b2 * (ax - cx) + c2 * (bx - ax)) / d])
    return centres, np.hypot(ax - centres[:, 0], ay - centres[:, 1]), ok


def robust_circle(xy: np.ndarray, *, tolerance: float = 0.001, iterations: int = 40,
                  seed: int = 0) -> tuple[np.ndarray, float, float]:
    """Circle through most of ``(N, 2)`` points: RANSAC over point triples (inliers
    within ``tolerance``), then least squares on the best triple's inliers, so a
    minority of other points (a mug's handle) does not bend it. Returns
    ``(centre, radius, rms)``, the RMS over the inliers; an RMS of 1 (metre)
    means no circle holds half of the points."""
    if len(xy) < 3:
        return np.zeros(2), 0.0, 1.0
    rng = np.random.default_rng(seed)
    triples = xy[rng.integers(0, len(xy), size=(iterations, 3))]
    centres, radii, ok = _circles_through(triples)
    dist = np.linalg.norm(xy[None, :, :] - centres[:, None, :], axis=2)
    counts = np.where(ok, (np.abs(dist - radii[:, None]) < tolerance).sum(axis=1), 0)
    best = int(np.argmax(counts))
    if counts[best] < max(3, len(xy) // 2):
        centre, radius, _ = fit_circle(xy)
        return centre, radius, 1.0
    inl = np.abs(dist[best] - radii[best]) < tolerance
    centre, radius, rms = fit_circle(xy[inl])
    return centre, radius, rms


def cross_section(points: np.ndarray) -> tuple[float, float]:
    """Radius and RMS of a circle fitted to the cross-section of a lying,
    elongated object: points of its middle 60 % along the long horizontal axis,
    as (across, height) pairs. A lying capsule (a banana) fits a circle to a
    fraction of a millimetre; a box's square section does not."""
    xy = points[:, :2] - points[:, :2].mean(axis=0)
    _, _, vt = np.linalg.svd(xy, full_matrices=False)
    along, across = xy @ vt[0], xy @ vt[1]
    lo, hi = np.quantile(along, [0.2, 0.8])
    mid = (along >= lo) & (along <= hi)
    if mid.sum() < 6:
        return 0.0, 1.0
    _, radius, rms = robust_circle(np.column_stack([across[mid], points[mid, 2]]))
    return radius, rms


def _outline(xy: np.ndarray, pixel: float) -> tuple[float, float, float, float]:
    """``(length, width, fill, area)`` of points seen from above: the minimum-area
    rectangle of their convex hull (grown by one sample spacing ``pixel``, since
    pixel centres stop half a pixel short of each edge) and the hull's share of it.

    The growth is isotropic on purpose: the top band takes in the upper
    millimetres of the visible side faces, which reach the top's edge along the
    line of sight; a growth by the longer footprint along the line of sight was
    measured to over-size cubes into boxes (seeds 0-39: cube 8/19 instead of 19/19).
    """
    if len(xy) < 3:
        return 0.0, 0.0, 0.0, 0.0
    pts = (xy / 1e-4).astype(np.float32)  # 0.1 mm units for OpenCV
    hull = cv2.convexHull(pts)
    (_, _), (w, h), _ = cv2.minAreaRect(hull)
    w, h = w * 1e-4 + pixel, h * 1e-4 + pixel
    area = float(cv2.contourArea(hull)) * 1e-8
    perimeter = float(cv2.arcLength(hull, True)) * 1e-4
    area += perimeter * pixel / 2 + math.pi * (pixel / 2) ** 2  # the same growth for the hull
    rect = w * h
    return float(max(w, h)), float(min(w, h)), float(area / rect) if rect > 0 else 0.0, area


def kind_features(points: np.ndarray, *, pixel: float, top_band: float = 0.003) -> KindFeatures:
    """Measure one object from its ``(N, 3)`` points in the support frame
    (:func:`to_support_frame`: z = height above the support).

    Parameters
    ----------
    points : (N, 3) array
    pixel : float
        Typical spacing of neighbouring points on the object (metres: depth /
        focal length at the object), used to correct outline sizes.
    top_band : float
        Points within this of the top are the top face.
    """
    p = np.asarray(points, dtype=float)
    if p.ndim != 2 or p.shape[1] != 3:
        raise ValueError(f"points must be an (N, 3) array, got shape {p.shape}")
    p = p[np.all(np.isfinite(p), axis=1)]
    n = len(p)
    if n < 4:
        raise ValueError(f"need at least 4 finite points to measure an object, got {n}")
    height = float(np.max(p[:, 2]))
    top = p[p[:, 2] > height - top_band]
    top_length, top_width, top_fill, top_area = _outline(top[:, :2], pixel)
    length, width, _, _ = _outline(p[:, :2], pixel)
    s_centre, s_radius, s_rms = fit_sphere(p)
    s_centre_h = float(s_centre[2])
    side = p[(p[:, 2] > 0.15 * height) & (p[:, 2] < height - top_band)]
    if len(side) >= 6:
        c, radius, c_rms = robust_circle(side[:, :2])
        # the third farthest point: one stray pixel of a neighbour is no handle
        radial = np.sort(np.linalg.norm(p[:, :2] - c, axis=1))
        reach = float(radial[-min(3, len(radial))] - radius)
    else:
        radius, c_rms, reach = 0.0, 1.0, 0.0
    # the lying-cylinder fit only matters for long objects (bananas)
    elongated = width > 0 and length / width >= 1.5
    sec_radius, sec_rms = cross_section(p) if elongated else (0.0, 1.0)
    return KindFeatures(
        n_points=n, height=height, top_share=len(top) / n, top_length=top_length,
        top_width=top_width, top_fill=top_fill, top_area=top_area, sphere_radius=s_radius,
        sphere_rms=s_rms, sphere_centre_height=s_centre_h, side_radius=radius, side_rms=c_rms,
        side_reach=reach, length=length, width=width, section_radius=sec_radius,
        section_rms=sec_rms,
    )


def _margin(value: float, threshold: float, scale: float) -> float:
    """Confidence in [0.5, 1] from how far ``value`` is from ``threshold`` (in ``scale``)."""
    return 0.5 + 0.5 * min(1.0, abs(value - threshold) / scale)


def classify_kind(f: KindFeatures, params: KindParams | None = None) -> tuple[str, float]:
    """The object's kind (one of :data:`KINDS`) and a confidence in [0, 1].

    Rules, in order: too few points -> ``"unknown"``; round (a sphere explains
    the points to about a millimetre) -> ball or sphere by diameter; long, low
    and round in cross-section -> banana; taller than any cylinder -> can; a
    triangular top -> prism; a round side (a vertical cylinder explains the side
    points) -> disc when low, else mug (handle or diameter) or cylinder;
    otherwise a quadrilateral -> cube when its three sizes agree, else box.
    The confidence is how far the deciding measurement is from its threshold
    (0.5 on the border, 1 far away).
    """
    k = params or KindParams()
    if f.n_points < k.min_points:
        return "unknown", 0.0
    if f.sphere_rms < k.round_rms and abs(f.height - 2 * f.sphere_radius) < k.round_height:
        d = 2 * f.sphere_radius
        conf = _margin(f.sphere_rms, k.round_rms, k.round_rms) * _margin(d, k.ball_diameter, 0.004)
        return ("ball" if d >= k.ball_diameter else "sphere"), conf
    aspect = f.length / f.width if f.width > 0 else 0.0
    lying_round = abs(2 * f.section_radius - f.height) < k.section_height
    if aspect >= k.banana_aspect and f.section_rms < k.section_rms and lying_round:
        return "banana", _margin(f.section_rms, k.section_rms, k.section_rms)
    if f.height >= k.can_height:
        return "can", _margin(f.height, k.can_height, 0.005)
    if f.top_fill < k.triangle_fill:
        return "prism", _margin(f.top_fill, k.triangle_fill, 0.1)
    if f.side_rms < k.round_side_rms and f.side_radius < k.max_round_radius:
        if f.height < k.disc_height:
            return "disc", _margin(f.height, k.disc_height, 0.004)
        d = 2 * f.side_radius
        if f.side_reach >= k.handle_reach or d >= k.mug_diameter:
            return "mug", max(_margin(f.side_reach, k.handle_reach, 0.004),
                              _margin(d, k.mug_diameter, 0.004))
        return "cylinder", min(_margin(d, k.mug_diameter, 0.004),
                               _margin(f.side_reach, k.handle_reach, 0.004))
    sizes = (f.top_length, f.top_width, f.height)
    spread = max(sizes) - min(sizes)
    return ("cube" if spread < k.cube_spread else "box"), _margin(spread, k.cube_spread, 0.004)
