"""Reading an outline drawing as the shape it depicts.

People draw outlines with open ends, wobbly lines and corners that overshoot.
:func:`close_drawing` turns such a stroke mask (or a silhouette) into one
filled region: strokes are thickened so that small gaps close, the outer
contour is filled, the thickening is taken back, and thin spurs (overshoots)
are cut off by an opening. :func:`drawing_features` then describes the closed
contour with numbers that tolerate wobble:

* vertex counts of the polygonal approximation of the hull at several
  tolerances (1 to 16 % of its perimeter),
* corners found on the curvature of the smoothed contour,
* Fourier descriptors of the centroid-distance signature (rotation, start
  point and scale invariant),
* circularity, solidity, and how well an ellipse, a rectangle and a triangle
  fit (area over the area of the fitted shape).

Everything is plain OpenCV/numpy; one mask costs about 0.2 ms.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

#: Polygon tolerances (fraction of the hull perimeter) for the vertex counts.
POLY_TOLERANCES = (0.01, 0.02, 0.03, 0.045, 0.06, 0.08, 0.11, 0.16)
#: Fourier descriptors kept (harmonics 1..N of the centroid-distance signature).
FOURIER_HARMONICS = 10
#: Points the contour is resampled to for curvature and Fourier.
CONTOUR_SAMPLES = 128
#: Side of the canvas the closed drawing is normalised to.
CANVAS = 96
#: A mask is a silhouette (taken as closed as it is), not pen strokes, when
#: ink covers at least this share of its largest object's filled outline ...
#: (four-shapes: all 1.0; narrow hand-drawn triangles in thick strokes reach
#: 0.72, and coverage >= 0.6 alone took 15 % of the hand drawings, open
#: outlines among them, for silhouettes)
SILHOUETTE_MIN_COVERAGE = 0.9
#: ... its filled object is thick (largest inscribed radius over its longer
#: side; an open stroke "filled" is the stroke: hand-drawn strokes with
#: coverage >= 0.9 reach 0.10, four-shapes silhouettes start at 0.205) ...
SILHOUETTE_MIN_THICKNESS = 0.12
#: ... and that object has this share of the area of all outlines (a drawing
#: in several strokes is not the silhouette of its biggest piece: six
#: hand-drawn `other` shapes have a short thick stroke as their largest part).
SILHOUETTE_MIN_SHARE = 0.8
#: A clean closed outline filled is a silhouette too (a camera mask of a
#: hollow object, or a silhouette drawn as its outline): the largest object
#: encloses an interior of at least this share of its filled outline ...
FRAME_MIN_INTERIOR = 0.2
#: ... its ink covers the ring between outline and interior (no gaps) ...
FRAME_MIN_RING_COVERAGE = 0.9
#: ... the interior is empty and single: no stroke inside it (a face's eyes)
#: and no second hole (a cylinder's top) of more than this share of the ring's
#: ink or of the interior, respectively (camera outlines with noise: <= 0.022)
#: ...
FRAME_MAX_INNER = 0.05
#: ... and the ring is either a frame, its mean width at least this share of
#: the object's longer side (pen lines are thin: closed hand-drawn outlines
#: holding >= 0.8 of the ink reach 0.053; 2-4 px outlines of 13-21 px objects
#: 0.07-0.14, and the drawing reader had called some of them ``unknown``) ...
FRAME_MIN_WIDTH = 0.07
#: ... or the mask has segmentation noise, at least this many specks (outer
#: outlines of at most 2 px + 0.2 % of the object's area) beside the object:
#: scanned pen strokes have none (hand-drawn-shapes: 0 in 590), while noise
#: scattered round a thin outline misleads the drawing reader's size and
#: stray-ink measures.
NOISY_MIN_SPECKS = 20


@dataclass(frozen=True)
class ClosingConfig:
    """How strokes are closed (sizes as fractions of the drawing's larger side)."""

    gap: float = 0.08  # dilation radius: closes gaps up to about twice this
    spur: float = 0.04  # opening radius: cuts overshoots thinner than about twice this


def _disc(radius: int) -> np.ndarray:
    r = max(int(radius), 1)
    return cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * r + 1, 2 * r + 1))


@dataclass(frozen=True)
class ClosedDrawing:
    """A drawing read as one filled shape, and what the reading needed.

    ``filled``: uint8 0/1 (``CANVAS`` square); ``ink``: the size-normalised
    strokes on the same canvas; ``closing``: dilation radius that closed the
    outline (over the drawing's size; 0 for a silhouette); ``hull_used``: no
    radius closed it, the strokes' convex hull stands in; ``stray_ink``: share
    of ink farther from the outer contour than the closing gap (strokes
    inside or outside the outline: a cylinder, a face, a second shape).
    """

    filled: np.ndarray
    ink: np.ndarray
    closing: float
    hull_used: bool
    stray_ink: float
    parts: int


def _normalised_ink(mask: np.ndarray, config: ClosingConfig) -> tuple[np.ndarray, int]:
    arr = np.asarray(mask)
    if arr.ndim != 2 or arr.size == 0:
        raise ValueError(f"expected a non-empty 2-D mask; received shape {arr.shape}")
    ys, xs = np.nonzero(arr)
    if xs.size == 0:
        raise ValueError("the mask is empty: no stroke pixel to read")
    x0, x1, y0, y1 = xs.min(), xs.max() + 1, ys.min(), ys.max() + 1
    crop = (arr[y0:y1, x0:x1] > 0).astype(np.uint8)
    # Normalise the size first, so that the closing radii mean the same thing
    # for a 20-pixel sketch and a 600-pixel one.
    inner = CANVAS - 2 * int(CANVAS * (config.gap + 0.04))
    scale = inner / max(crop.shape)
    h, w = max(round(crop.shape[0] * scale), 1), max(round(crop.shape[1] * scale), 1)
    interp = cv2.INTER_AREA if scale < 1 else cv2.INTER_LINEAR
    small = cv2.resize(crop * 255, (w, h), interpolation=interp) > 40
    canvas = np.zeros((CANVAS, CANVAS), np.uint8)
    oy, ox = (CANVAS - h) // 2, (CANVAS - w) // 2
    canvas[oy : oy + h, ox : ox + w] = small
    return canvas, inner


def _fill_outer(thick: np.ndarray) -> np.ndarray:
    contours, _ = cv2.findContours(thick, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
    filled = np.zeros_like(thick)
    cv2.drawContours(filled, [max(contours, key=cv2.contourArea)], -1, 1, thickness=cv2.FILLED)
    return filled


@dataclass(frozen=True)
class InkMeasures:
    """How a mask's largest object is inked (see :func:`ink_measures`).

    ``filled``: that object filled, cropped to its box plus 2 px (uint8 0/1);
    ``coverage``: share of ``filled`` that is ink; ``thickness``: largest
    inscribed radius of ``filled`` over the longer side of the box; ``share``:
    the object's ink over all ink of the mask; ``interior``: its largest hole
    over ``filled`` (0 without a hole); ``ring_coverage``: share of ``filled``
    outside that hole that is ink; ``ring_width``: mean width of that ring over
    the longer side of the box; ``specks``: outer outlines of at most 2 px +
    0.2 % of the object's area beside it (pixel noise); ``inner``: the larger
    of the largest ink component inside the interior (over the ring's ink) and
    the second hole (over the interior), 0 when there is none.
    """

    filled: np.ndarray
    coverage: float
    thickness: float
    share: float
    interior: float = 0.0
    ring_coverage: float = 0.0
    ring_width: float = 0.0
    specks: int = 0
    inner: float = 0.0

    @property
    def solid(self) -> bool:
        """A filled silhouette, ink all over (coverage, thickness and share thresholds met)."""
        return (
            self.coverage >= SILHOUETTE_MIN_COVERAGE
            and self.thickness >= SILHOUETTE_MIN_THICKNESS
            and self.share >= SILHOUETTE_MIN_SHARE
        )

    @property
    def clean_frame(self) -> bool:
        """A clean closed outline whose filling is a silhouette (see ``FRAME_*``).

        One object holding the ink, enclosing one empty interior, its ring
        fully inked, and either wide for its size (a frame, not a pen line) or
        in a mask with segmentation noise (a camera mask, not a scan of strokes).
        """
        return (
            self.share >= SILHOUETTE_MIN_SHARE
            and self.interior >= FRAME_MIN_INTERIOR
            and self.ring_coverage >= FRAME_MIN_RING_COVERAGE
            and self.inner <= FRAME_MAX_INNER
            and (self.ring_width >= FRAME_MIN_WIDTH or self.specks >= NOISY_MIN_SPECKS)
        )

    @property
    def silhouette(self) -> bool:
        """Read as a silhouette (filled), not as strokes: :attr:`solid` or :attr:`clean_frame`."""
        return self.solid or self.clean_frame


def _ring(filled: np.ndarray, crop: np.ndarray) -> tuple[float, float, float, float]:
    """Interior share, ring coverage, mean ring width (px) and inner ink of one object's ``crop``.

    See :class:`InkMeasures` (``interior``, ``ring_coverage``, ``ring_width``, ``inner``).
    """
    contours, hierarchy = cv2.findContours(crop, cv2.RETR_CCOMP, cv2.CHAIN_APPROX_NONE)
    if hierarchy is None:
        return 0.0, 0.0, 0.0, 0.0
    links = hierarchy[0]
    tops = [i for i in range(len(contours)) if links[i][3] < 0]
    outer = max(tops, key=lambda i: (cv2.contourArea(contours[i]), len(contours[i])))
    holes = [i for i in range(len(contours)) if links[i][3] == outer]
    if not holes:
        return 0.0, 0.0, 0.0, 0.0
    hole_areas = sorted((cv2.contourArea(contours[i]), i) for i in holes)
    hole = hole_areas[-1][1]
    inside = np.zeros_like(filled)
    cv2.drawContours(inside, contours, hole, 1, thickness=cv2.FILLED)
    ring = filled & (1 - inside)
    ring_area = int(ring.sum())
    if ring_area == 0:
        return 0.0, 0.0, 0.0, 0.0
    interior = cv2.contourArea(contours[hole]) / max(cv2.contourArea(contours[outer]), 1.0)
    perimeters = cv2.arcLength(contours[outer], True) + cv2.arcLength(contours[hole], True)
    mean_perimeter = perimeters / 2
    # Ink inside the interior: every component of the crop but the ring's own.
    _, _, stats, _ = cv2.connectedComponentsWithStats(crop, connectivity=8)
    pieces = sorted(stats[1:, cv2.CC_STAT_AREA])
    inner_ink = pieces[-2] / max(pieces[-1], 1) if len(pieces) > 1 else 0.0
    second = hole_areas[-2][0] / max(hole_areas[-1][0], 1.0) if len(hole_areas) > 1 else 0.0
    return (float(min(interior, 1.0)), int((crop & ring).sum()) / ring_area,
            ring_area / max(mean_perimeter, 1.0), float(max(inner_ink, second)))


def ink_measures(mask: np.ndarray, *, pad: int = 2) -> InkMeasures:
    """Coverage, thickness and ring of the largest object of ``mask``.

    Raises ``ValueError`` for an empty or non-2-D mask.
    """
    arr = np.asarray(mask)
    if arr.ndim != 2 or arr.size == 0:
        raise ValueError(f"expected a non-empty 2-D mask; received shape {arr.shape}")
    ink = (arr > 0).astype(np.uint8)
    contours, _ = cv2.findContours(ink, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
    if not contours:
        raise ValueError("the mask is empty: no ink pixel to measure")
    areas = [cv2.contourArea(c) for c in contours]
    k = max(range(len(contours)), key=lambda i: (areas[i], len(contours[i])))
    biggest = contours[k]
    x, y, w, h = cv2.boundingRect(biggest)
    filled = np.zeros((h + 2 * pad, w + 2 * pad), np.uint8)
    cv2.drawContours(filled, [biggest], -1, 1, thickness=cv2.FILLED, offset=(pad - x, pad - y))
    crop = np.zeros_like(filled)
    crop[pad : pad + h, pad : pad + w] = ink[y : y + h, x : x + w]
    crop &= filled
    area = max(int(filled.sum()), 1)
    inked = int(crop.sum())
    # Share by outline area, so that specks of pixel noise hardly count.
    total = max(sum(areas), 1e-6)
    # The filled object's inscribed radius: pixel noise inside a silhouette
    # must not make it thin (holes are what coverage measures).
    radius = float(cv2.distanceTransform(filled, cv2.DIST_L2, 3).max())
    share = min(areas[k] / total, 1.0) if total > 1e-6 else 1.0
    coverage = inked / area
    side = max(w, h, 1)
    speck = 2.0 + 0.002 * areas[k]
    specks = sum(1 for i, a in enumerate(areas) if i != k and a <= speck)
    interior = ring_coverage = ring_width = inner = 0.0
    if coverage < SILHOUETTE_MIN_COVERAGE:  # a solid one needs no ring
        interior, ring_coverage, width, inner = _ring(filled, crop)
        ring_width = width / side
    return InkMeasures(filled, coverage, radius / side, share, interior, ring_coverage,
                       ring_width, specks, inner)


def is_silhouette(mask: np.ndarray) -> bool:
    """Whether ``mask`` is read as a silhouette (filled) rather than as pen strokes.

    True for a solid silhouette (the ink covers at least
    :data:`SILHOUETTE_MIN_COVERAGE` of its largest object's filled outline,
    its largest inscribed radius is at least :data:`SILHOUETTE_MIN_THICKNESS`
    of that object's size, and that object holds :data:`SILHOUETTE_MIN_SHARE`
    of the ink) and for a clean closed outline (:attr:`InkMeasures.clean_frame`).
    Raises ``ValueError`` for an empty or non-2-D mask.
    """
    return ink_measures(mask).silhouette


def read_drawing(mask: np.ndarray, config: ClosingConfig | None = None) -> ClosedDrawing:
    """Close, fill and clean a drawing (outline or silhouette); see :class:`ClosedDrawing`.

    The smallest of a few dilation radii (up to ``config.gap``) that makes the
    strokes enclose an interior is used, then taken back by an erosion; an
    opening (``config.spur``, but at most 0.4 of the shape's half width, so
    thin rectangles survive) cuts overshooting corners. Raises ``ValueError``
    for an empty or non-2-D mask.
    """
    config = config or ClosingConfig()
    canvas, inner = _normalised_ink(mask, config)
    grow = max(round(config.gap * inner), 1)
    hull_used = True
    radius = grow
    # A silhouette (ink covers most of its own outline's inside and is thick)
    # is closed already: radius 1, nothing to take back.
    # (Only a solid one: an outline filled is closed by the radii below too.)
    silhouette = ink_measures(canvas).solid
    radii = [1] if silhouette else sorted({1, 2, max(grow // 2, 1), grow})
    for r in radii:
        thick = cv2.dilate(canvas, _disc(r))
        filled = _fill_outer(thick)
        interior = int(filled.sum()) - int(thick.sum())
        if len(radii) == 1 or interior >= max(4, int(0.005 * inner * inner)):
            hull_used, radius = False, r
            break
    if hull_used:
        # No radius closed it: the pen's hull is the best guess of the shape
        # meant (an open outline encloses nothing).
        hull = cv2.convexHull(cv2.findNonZero(thick))
        filled = np.zeros_like(canvas)
        cv2.drawContours(filled, [hull], -1, 1, thickness=cv2.FILLED)
    closed = cv2.erode(filled, _disc(radius))
    if closed.any():
        half_width = float(cv2.distanceTransform(closed, cv2.DIST_L2, 3).max())
        spur = min(round(config.spur * inner), int(0.4 * half_width))
        if spur >= 1:
            opened = cv2.morphologyEx(closed, cv2.MORPH_OPEN, _disc(spur))
            closed = opened if opened.any() else closed
    else:  # a line or a dot: keep the thickened stroke
        closed = thick
    # Ink far from the outer contour: strokes inside or outside the outline.
    edge = np.zeros_like(closed)
    contours, _ = cv2.findContours(closed, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)
    cv2.drawContours(edge, contours, -1, 1, thickness=1)
    dist = cv2.distanceTransform(1 - edge, cv2.DIST_L2, 3)
    ink = canvas > 0
    if len(radii) == 1:  # a silhouette: its ink is its outline
        ink = cv2.morphologyEx(canvas, cv2.MORPH_GRADIENT, _disc(1)) > 0
    stray = float((dist[ink] > max(grow, 3)).mean()) if ink.any() else 0.0
    _, _, stats, _ = cv2.connectedComponentsWithStats(cv2.dilate(canvas, _disc(1)))
    big = int((stats[1:, cv2.CC_STAT_AREA] >= 0.02 * max(int(ink.sum()), 1)).sum())
    return ClosedDrawing(
        filled=closed,
        ink=canvas,
        closing=0.0 if radius == 1 and not hull_used else radius / inner,
        hull_used=hull_used,
        stray_ink=stray,
        parts=big,
    )


def close_drawing(mask: np.ndarray, config: ClosingConfig | None = None) -> np.ndarray:
    """Filled uint8 0/1 mask (``CANVAS`` square) of the shape a drawing depicts.

    Works for outlines and silhouettes alike (:func:`read_drawing`).
    """
    return read_drawing(mask, config).filled


def _outer_contour(filled: np.ndarray) -> np.ndarray:
    contours, _ = cv2.findContours(filled, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)
    return max(contours, key=cv2.contourArea).reshape(-1, 2).astype(np.float64)


def _resample(points: np.ndarray, n: int) -> np.ndarray:
    closed = np.vstack([points, points[:1]])
    seg = np.hypot(*np.diff(closed, axis=0).T)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    if s[-1] <= 0:
        return np.repeat(points[:1], n, axis=0)
    t = np.linspace(0.0, s[-1], n, endpoint=False)
    return np.stack([np.interp(t, s, closed[:, 0]), np.interp(t, s, closed[:, 1])], axis=1)


def curvature_corners(points: np.ndarray, *, step: int = 6, min_turn_deg: float = 35.0) -> int:
    """Corners of a closed resampled contour: peaks of the turning angle.

    The turning angle at each point is measured between the chords to the
    points ``step`` before and after (which smooths wobble); a corner is a
    local maximum above ``min_turn_deg``, at most one per ``2 * step`` points.
    """
    a = np.roll(points, step, axis=0) - points
    b = np.roll(points, -step, axis=0) - points
    cos = (a * b).sum(axis=1) / np.maximum(np.hypot(*a.T) * np.hypot(*b.T), 1e-9)
    turn = 180.0 - np.degrees(np.arccos(np.clip(cos, -1.0, 1.0)))
    wrapped = np.concatenate([turn[-step:], turn, turn[:step]])
    window_max = np.lib.stride_tricks.sliding_window_view(wrapped, 2 * step + 1).max(axis=1)
    # Plateaus: count only the first point of an equal run.
    peak = (turn >= min_turn_deg) & (turn == window_max) & (np.roll(turn, 1) != turn)
    return int(peak.sum())


def fourier_descriptors(points: np.ndarray, harmonics: int = FOURIER_HARMONICS) -> np.ndarray:
    """Magnitudes of harmonics 1..N of the centroid-distance signature / its mean."""
    centre = points.mean(axis=0)
    r = np.hypot(*(points - centre).T)
    spectrum = np.abs(np.fft.rfft(r)) / max(len(r), 1)
    mean = max(spectrum[0], 1e-9)
    return spectrum[1 : harmonics + 1] / mean


def polygon_fit(contour: np.ndarray, k: int) -> tuple[np.ndarray, float, float]:
    """The hull simplified to at most ``k`` vertices, and how well it fits.

    The tolerance grows until ``k`` vertices remain. Returns the vertices
    ``(<=k, 2)``, the area of the symmetric difference between the filled
    contour and the polygon over the contour area (0 is a perfect fit), and
    the largest distance of a contour point from the polygon over the
    perimeter.
    """
    c32 = contour.astype(np.float32).reshape(-1, 1, 2)
    hull = cv2.convexHull(c32)
    perimeter = max(cv2.arcLength(hull, True), 1e-6)
    poly = hull
    for eps in _FIT_STEPS:
        poly = cv2.approxPolyDP(hull, eps * perimeter, True)
        if len(poly) <= k:
            break
    if len(poly) < 3:
        return poly.reshape(-1, 2), 1.0, 1.0
    area = max(cv2.contourArea(c32), 1e-6)
    poly_area = cv2.contourArea(poly)
    # Symmetric difference = A + P - 2 (A intersect P); the intersection by raster.
    inter = cv2.intersectConvexConvex(hull, poly)[0]
    mismatch = (area + poly_area - 2 * min(inter, area)) / area
    dist = max(abs(cv2.pointPolygonTest(poly, (float(x), float(y)), True)) for x, y in contour[::4])
    return poly.reshape(-1, 2), float(min(mismatch, 2.0)), float(dist / perimeter)


_FIT_STEPS = tuple(np.linspace(0.01, 0.3, 30))


def quad_aspect(mask: np.ndarray) -> float:
    """Long / short mean length of opposite sides of the best 4-gon of a drawing.

    The labelling rule of hand-drawn rectangles (pairs of opposite sides),
    measured on the closed drawing; falls back to the minimum-area rectangle
    when no 4-gon fits.
    """
    contour = _outer_contour(close_drawing(mask))
    poly, _, _ = polygon_fit(contour, 4)
    if len(poly) != 4:
        (_, (w, h), _) = cv2.minAreaRect(contour.astype(np.float32))
        return float(max(w, h, 1.0) / max(min(w, h), 1.0))
    sides = np.hypot(*(np.roll(poly, -1, axis=0) - poly).T.astype(np.float64))
    a, b = (sides[0] + sides[2]) / 2, (sides[1] + sides[3]) / 2
    return float(max(a, b, 1e-6) / max(min(a, b), 1e-6))


def _fit_ratio(area: float, other: float) -> float:
    return float(area / other) if other > 1e-9 else 0.0


def drawing_features(mask: np.ndarray) -> np.ndarray:
    """Wobble-tolerant description of the closed outer contour of a drawing.

    Returns
    -------
    ndarray, shape (4 + 4 + 8 + 2 + 10 + 7,) float64
        Closing radius, hull used, stray ink, parts (:class:`ClosedDrawing`);
        Area mismatch and largest distance of the best 3-gon and 4-gon
        (:func:`polygon_fit`); vertex counts at :data:`POLY_TOLERANCES` (/ 10); curvature corners at
        two smoothing steps (/ 10); :data:`FOURIER_HARMONICS` Fourier
        descriptors; hull circularity, solidity, log aspect of the minimum
        rectangle, and area over the fitted ellipse, minimum rectangle,
        minimum triangle and minimum circle.
    """
    drawing = read_drawing(mask)
    filled = drawing.filled
    contour = _outer_contour(filled)
    area = max(float(filled.sum()), 1.0)
    c32 = contour.astype(np.float32).reshape(-1, 1, 2)
    hull = cv2.convexHull(c32)
    hull_area = max(cv2.contourArea(hull), 1e-6)
    perimeter = max(cv2.arcLength(hull, True), 1e-6)
    vertices = [len(cv2.approxPolyDP(hull, e * perimeter, True)) / 10.0 for e in POLY_TOLERANCES]
    samples = _resample(contour, CONTOUR_SAMPLES)
    corners = [curvature_corners(samples, step=s) / 10.0 for s in (5, 9)]
    (_, (w, h), _) = cv2.minAreaRect(c32)
    long_side, short_side = max(w, h, 1.0), max(min(w, h), 1.0)
    if len(contour) >= 5:
        (_, (ea, eb), _) = cv2.fitEllipse(c32)
        ellipse_area = np.pi * ea * eb / 4.0
    else:
        ellipse_area = 0.0
    triangle_area, _ = cv2.minEnclosingTriangle(c32)
    (_, radius) = cv2.minEnclosingCircle(c32)
    fits = [v for k in (3, 4) for v in polygon_fit(contour, k)[1:]]
    return np.array([
        drawing.closing * 10,
        float(drawing.hull_used),
        drawing.stray_ink,
        min(drawing.parts, 5) / 5.0,
        *fits,
        *vertices,
        *corners,
        *fourier_descriptors(samples),
        4 * np.pi * hull_area / perimeter**2,
        area / hull_area,
        np.log(long_side / short_side),
        min(_fit_ratio(area, ellipse_area), 2.0),
        _fit_ratio(area, long_side * short_side),
        _fit_ratio(area, float(triangle_area)),
        _fit_ratio(area, np.pi * radius**2),
    ])


def drawing_aspect(mask: np.ndarray) -> float:
    """Long / short side of the minimum-area rectangle of the closed drawing."""
    contour = _outer_contour(close_drawing(mask)).astype(np.float32)
    (_, (w, h), _) = cv2.minAreaRect(contour)
    return float(max(w, h, 1.0) / max(min(w, h), 1.0))
