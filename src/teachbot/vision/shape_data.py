"""Seeded synthetic shape masks for training and testing shape classifiers.

Every mask is drawn from polygon vertices in a unit frame, then stretched
(aspect ratio), rotated, put through a mild random perspective, scaled,
shifted, drawn filled or as an outline, blurred and noised, and thresholded
again (which leaves ragged edges like a segmented camera image).

Classes: ``circle``, ``square`` (aspect 1, perspective only), ``rectangle``
(aspect 1.5 to 3), ``triangle`` (every angle >= 25 degrees) and the
distractor class ``other`` (stars with 5 to 8 points, crosses, L shapes and
elongated ellipses; no pentagons or hexagons, which at small sizes are
circles to every method).
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass

import cv2
import numpy as np

SYNTHETIC_CLASSES = ("circle", "square", "rectangle", "triangle", "other")


@dataclass(frozen=True)
class ShapeRanges:
    """Ranges the generator draws from (uniform unless said)."""

    rotation_deg: tuple[float, float] = (0.0, 360.0)
    scale: tuple[float, float] = (0.35, 0.9)  # object radius / half canvas
    rectangle_aspect: tuple[float, float] = (1.5, 3.0)
    perspective: float = 0.08  # max corner displacement / canvas (uniform from 0)
    outline_probability: float = 0.2
    noise: float = 0.4  # max std of additive pixel noise (uniform from 0), before the blur
    blur_sigma: tuple[float, float] = (0.3, 1.5)


def _unit_polygon(kind: str, rng: np.random.Generator, ranges: ShapeRanges) -> np.ndarray:
    """Vertices (K, 2) of a shape of radius about 1 centred on 0."""
    if kind == "circle":
        t = np.linspace(0, 2 * np.pi, 180, endpoint=False)
        return np.stack([np.cos(t), np.sin(t)], axis=1)
    if kind == "square":
        return np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]], dtype=float) / np.sqrt(2)
    if kind == "rectangle":
        a = rng.uniform(*ranges.rectangle_aspect)
        w, h = 1.0, 1.0 / a
        return np.array([[-w, -h], [w, -h], [w, h], [-w, h]]) / np.hypot(w, h)
    if kind == "triangle":
        while True:
            angles = rng.dirichlet([4, 4, 4]) * np.pi
            if angles.min() >= np.radians(25):
                break
        a, b, _ = angles
        # Vertices: A at 0, B on the x axis, C from the angles at A and B.
        ab = 1.0
        ac = ab * np.sin(b) / np.sin(np.pi - a - b)
        pts = np.array([[0, 0], [ab, 0], [ac * np.cos(a), ac * np.sin(a)]])
        pts -= pts.mean(axis=0)
        return pts / np.linalg.norm(pts, axis=1).max()
    if kind == "other":
        # No pentagons or hexagons: a small one is a circle to any method.
        choice = rng.integers(2, 7)  # 2-3 star, 4 cross, 5 L, 6 ellipse
        if choice <= 3:  # star
            k = int(rng.integers(5, 9))
            inner = rng.uniform(0.35, 0.6)
            t = np.arange(2 * k) * np.pi / k
            r = np.where(np.arange(2 * k) % 2 == 0, 1.0, inner)
            return np.stack([r * np.cos(t), r * np.sin(t)], axis=1)
        if choice == 4:  # cross
            a = rng.uniform(0.25, 0.4)
            p = [
                (a, 1),
                (a, a),
                (1, a),
                (1, -a),
                (a, -a),
                (a, -1),
                (-a, -1),
                (-a, -a),
                (-1, -a),
                (-1, a),
                (-a, a),
                (-a, 1),
            ]
            return np.array(p, dtype=float) / np.hypot(1, a)
        if choice == 5:  # L shape
            a = rng.uniform(0.3, 0.5)
            p = [(-1, -1), (1, -1), (1, -1 + a), (-1 + a, -1 + a), (-1 + a, 1), (-1, 1)]
            return np.array(p, dtype=float) / np.sqrt(2)
        t = np.linspace(0, 2 * np.pi, 180, endpoint=False)  # elongated ellipse
        a = rng.uniform(1.8, 3.0)
        return np.stack([np.cos(t), np.sin(t) / a], axis=1)
    raise ValueError(f"unknown shape kind {kind!r}; accepted: {SYNTHETIC_CLASSES}")


def render_shape(
    kind: str,
    *,
    rng: np.random.Generator,
    size: int = 96,
    ranges: ShapeRanges | None = None,
) -> np.ndarray:
    """One random ``size x size`` boolean mask of a shape of class ``kind``."""
    if size < 16:
        raise ValueError(f"size must be >= 16 pixels; received {size}")
    ranges = ranges or ShapeRanges()
    pts = _unit_polygon(kind, rng, ranges)
    angle = np.radians(rng.uniform(*ranges.rotation_deg))
    rot = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])
    radius = rng.uniform(*ranges.scale) * size / 2
    pts = pts @ rot.T * radius
    # Shift so that the object stays inside the canvas.
    free = max(0.0, size / 2 - radius - 2)
    pts += size / 2 + rng.uniform(-free, free, size=2) * 0.6
    if ranges.perspective > 0:
        src = np.float32([[0, 0], [size, 0], [size, size], [0, size]])
        # Strength drawn per shape, so square-on views (no distortion) occur too.
        strength = rng.uniform(0.0, ranges.perspective) * size
        dst = src + rng.uniform(-1, 1, size=(4, 2)).astype(np.float32) * strength
        homography = cv2.getPerspectiveTransform(src, dst)
        pts = cv2.perspectiveTransform(pts[None].astype(np.float32), homography)[0]
    canvas = np.zeros((size, size), np.uint8)
    poly = [np.round(pts * 16).astype(np.int32)]  # 4 fractional bits: sub-pixel vertices
    if rng.random() < ranges.outline_probability:
        thick = int(rng.integers(2, 5))
        cv2.polylines(canvas, poly, True, 255, thick, cv2.LINE_AA, shift=4)
    else:
        cv2.fillPoly(canvas, poly, 255, cv2.LINE_AA, shift=4)
    grey = canvas.astype(np.float32) / 255.0
    # Noise first, then blur: the blur turns pixel noise into the slightly
    # ragged edge of a segmented camera image instead of a frayed one.
    grey += rng.normal(0, rng.uniform(0.0, ranges.noise), grey.shape).astype(np.float32)
    grey = cv2.GaussianBlur(grey, (0, 0), rng.uniform(*ranges.blur_sigma))
    return grey > 0.5


def synthetic_shapes(
    n_per_class: int,
    *,
    seed: int = 0,
    size: int = 96,
    classes: Sequence[str] = SYNTHETIC_CLASSES,
    ranges: ShapeRanges | None = None,
) -> tuple[list[np.ndarray], list[str]]:
    """``n_per_class`` masks of each class, reproducible from ``seed``.

    Returns
    -------
    masks : list of bool ndarray (size, size)
    labels : list of str
    """
    if n_per_class < 1:
        raise ValueError(f"n_per_class must be >= 1; received {n_per_class}")
    unknown = set(classes) - set(SYNTHETIC_CLASSES)
    if unknown:
        raise ValueError(f"unknown classes {sorted(unknown)}; accepted: {SYNTHETIC_CLASSES}")
    rng = np.random.default_rng(seed)
    masks: list[np.ndarray] = []
    labels: list[str] = []
    for _ in range(n_per_class):
        for kind in classes:
            mask = render_shape(kind, rng=rng, size=size, ranges=ranges)
            if mask.sum() < 20:  # noise ate the object: draw again
                mask = render_shape(kind, rng=rng, size=size, ranges=ranges)
            masks.append(mask)
            labels.append(kind)
    return masks, labels


#: Training ranges of the shipped model: rotations within +-30 degrees and
#: objects of 22-43 px radius, so that :data:`BEYOND_TRAINING` is a real test.
TRAINING_RANGES = ShapeRanges(rotation_deg=(-30.0, 30.0), scale=(0.45, 0.9))
#: Rotations 30-330 degrees and object radii of 13-21 px (canvas 96) ...
BEYOND_TRAINING_SMALL = ShapeRanges(rotation_deg=(30.0, 330.0), scale=(0.28, 0.44))
#: ... and 50-90 px (canvas 200): outside the training range on both sides.
BEYOND_TRAINING_LARGE = ShapeRanges(rotation_deg=(30.0, 330.0), scale=(0.5, 0.9))


def beyond_training_set(
    n_per_class: int, *, seed: int = 1000
) -> tuple[list[np.ndarray], list[str]]:
    """Synthetic test set rotated and scaled beyond :data:`TRAINING_RANGES`.

    Half the masks small (96 px canvas), half large (200 px canvas).
    """
    small = synthetic_shapes(
        (n_per_class + 1) // 2, seed=seed, size=96, ranges=BEYOND_TRAINING_SMALL
    )
    large = synthetic_shapes(
        max(n_per_class // 2, 1), seed=seed + 1, size=200, ranges=BEYOND_TRAINING_LARGE
    )
    return small[0] + large[0], small[1] + large[1]


def is_held_out(file: str, *, block: int = 150, every: int = 4) -> bool:
    """Deterministic held-out split of a labelled image list by sample number.

    Four-shapes' sample numbers are consecutive video frames, so a random split
    would put near-duplicates on both sides; whole blocks of ``block``
    consecutive numbers are held out instead (every ``every``-th block, 25 %).
    Names without a number fall back to a CRC of the name.
    """
    import re
    import zlib

    stem = file.replace("\\", "/").rsplit("/", 1)[-1]
    digits = re.findall(r"\d+", stem)
    if digits:
        return (int(digits[-1]) // block) % every == every - 1
    return zlib.crc32(file.encode("utf-8")) % every == every - 1


# --------------------------------------------------------------------------- drawn strokes


@dataclass(frozen=True)
class StrokeRanges:
    """How synthetic hand drawings vary (sizes as fractions of the shape radius)."""

    wobble: tuple[float, float] = (0.0, 0.06)  # amplitude of the slow deviation
    gap: tuple[float, float] = (0.0, 0.08)  # share of the outline left undrawn
    overshoot: tuple[float, float] = (0.0, 0.25)  # corner overshoot, per side
    line_px: tuple[int, int] = (1, 3)  # stroke width on the 70 px canvas
    rectangle_aspect: tuple[float, float] = (1.4, 4.0)
    circle_aspect: tuple[float, float] = (1.0, 1.18)  # labels allow short/long >= 0.85
    # How hand-drawn circles go wrong (seen on the three circles the model
    # missed, see docs/evaluation/perception-2d.md): flattened sides, the pen
    # running past its start (spiral overlap), ends that miss each other.
    circle_squareness: tuple[float, float] = (2.0, 2.8)  # superellipse exponent
    circle_flat_side: float = 0.35  # probability of one flattened side ("D")
    circle_overlap: tuple[float, float] = (-0.08, 0.15)  # extra turn (< 0: gap)
    circle_spiral: tuple[float, float] = (-0.1, 0.1)  # radius change over the stroke
    scene_share: float = 0.3  # `other` drawn in several strokes (cylinder, face, heart)


def _moon_or_heart(rng: np.random.Generator) -> np.ndarray:
    t = np.linspace(0, 2 * np.pi, 120, endpoint=False)
    if rng.random() < 0.5:  # heart
        x = 16 * np.sin(t) ** 3
        y = -(13 * np.cos(t) - 5 * np.cos(2 * t) - 2 * np.cos(3 * t) - np.cos(4 * t))
        pts = np.stack([x, y], axis=1)
    else:  # crescent: outer arc then inner arc back
        outer = np.stack([np.cos(t[:60] * 1.0 + np.pi / 2), np.sin(t[:60] + np.pi / 2)], axis=1)
        k = rng.uniform(0.4, 0.7)
        inner = outer[::-1] * [k, 1.0] + [0.0, 0.0]
        pts = np.vstack([outer, inner])
    pts = pts - pts.mean(axis=0)
    return pts / np.linalg.norm(pts, axis=1).max()


def _drawn_circle(rng: np.random.Generator, ranges: StrokeRanges) -> np.ndarray:
    """One pen stroke around a circle as people draw it (radius about 1).

    A superellipse (exponent 2: round; up to 2.8: a little square), sometimes
    one side flattened, stretched to an aspect of up to 1.18, drawn as one
    stroke that turns a little more or less than once while its radius drifts
    (a spiral: the ends overlap or miss each other), with a slow wobble.
    """
    turn = 1.0 + rng.uniform(*ranges.circle_overlap)
    t = np.linspace(0.0, 2 * np.pi * turn, max(int(240 * turn), 24))
    p = rng.uniform(*ranges.circle_squareness)
    c, s = np.cos(t), np.sin(t)
    x = np.sign(c) * np.abs(c) ** (2 / p)
    y = np.sign(s) * np.abs(s) ** (2 / p)
    if rng.random() < ranges.circle_flat_side:
        x = np.minimum(x, rng.uniform(0.7, 0.92))
    radius = 1.0 + rng.uniform(*ranges.circle_spiral) * np.linspace(0.0, 1.0, len(t))
    pts = np.stack([x * radius, y * radius / rng.uniform(*ranges.circle_aspect)], axis=1)
    pts = pts + _wobble(len(pts), rng.uniform(*ranges.wobble), rng)
    pts -= pts.mean(axis=0)
    return pts / np.linalg.norm(pts, axis=1).max()


def _drawn_outline(kind: str, rng: np.random.Generator, ranges: StrokeRanges) -> list[np.ndarray]:
    """Closed outline (or, for polygons, its sides) of a shape of radius about 1."""
    if kind == "rectangle":
        a = rng.uniform(*ranges.rectangle_aspect)
        w, h = 1.0, 1.0 / a
        return [np.array([[-w, -h], [w, -h], [w, h], [-w, h]]) / np.hypot(w, h)]
    if kind == "square":
        a = rng.uniform(1.0, 1.08)
        return [np.array([[-1, -1 / a], [1, -1 / a], [1, 1 / a], [-1, 1 / a]]) / np.sqrt(2)]
    if kind == "triangle":
        return [_unit_polygon("triangle", rng, ShapeRanges())]
    if rng.random() < 0.35:
        return [_moon_or_heart(rng)]
    return [_unit_polygon("other", rng, ShapeRanges())]


def _wobble(n: int, amplitude: float, rng: np.random.Generator) -> np.ndarray:
    """Slow random deviation along a path of ``n`` points (sum of a few sines)."""
    s = np.linspace(0, 1, n)
    out = np.zeros((n, 2))
    for k in (1, 2, 3, 5):
        out += rng.normal(0, amplitude / k, size=(1, 2)) * np.sin(
            2 * np.pi * k * s[:, None] + rng.uniform(0, 2 * np.pi, size=(1, 2))
        )
    return out


def render_drawing(
    kind: str, *, rng: np.random.Generator, size: int = 70, ranges: StrokeRanges | None = None
) -> np.ndarray:
    """A boolean stroke mask of a hand-drawn-looking outline of class ``kind``.

    The outline is rotated, drawn as one stroke with a slow wobble, a gap
    where the pen did not meet its start, corners that overshoot, and a
    random line width; circles as :func:`_drawn_circle` describes.
    """
    if kind not in SYNTHETIC_CLASSES:
        raise ValueError(f"unknown shape kind {kind!r}; accepted: {SYNTHETIC_CLASSES}")
    ranges = ranges or StrokeRanges()
    if kind == "circle":
        circle = _drawn_circle(rng, ranges) @ _rotation(rng.uniform(0, 2 * np.pi)).T
        return _stroke_mask(circle, rng=rng, size=size, ranges=ranges)
    if kind == "other" and rng.random() < ranges.scene_share:
        return _stroke_mask(_drawn_scene(rng, ranges), rng=rng, size=size, ranges=ranges)
    (pts,) = _drawn_outline(kind, rng, ranges)
    angle = rng.uniform(0, 2 * np.pi) if kind != "square" else rng.uniform(-0.3, 0.3)
    if kind in ("rectangle", "triangle"):
        angle = rng.choice([0.0, np.pi / 2]) + rng.uniform(-0.35, 0.35)
    pts = pts @ _rotation(angle).T
    overshoot = rng.uniform(*ranges.overshoot) if len(pts) <= 12 else 0.0
    # Densify each side; an overshoot draws past the corner along the side.
    path = []
    for i in range(len(pts)):
        p, q = pts[i], pts[(i + 1) % len(pts)]
        lo, hi = (-overshoot * rng.random(), 1 + overshoot * rng.random()) if overshoot else (0, 1)
        t = np.linspace(lo, hi, 30)[:, None]
        path.append(p + t * (q - p))
    line = np.vstack(path)
    line = line + _wobble(len(line), rng.uniform(*ranges.wobble), rng)
    gap = rng.uniform(*ranges.gap)
    keep = round(len(line) * (1 - gap))
    start = int(rng.integers(0, len(line)))
    line = np.roll(line, -start, axis=0)[: max(keep, 2)]
    return _stroke_mask(line, rng=rng, size=size, ranges=ranges)


def _rotation(angle: float) -> np.ndarray:
    return np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])


def _stroke_mask(
    line: np.ndarray | list[np.ndarray],
    *,
    rng: np.random.Generator,
    size: int,
    ranges: StrokeRanges,
) -> np.ndarray:
    """Open polylines of radius about 1, scaled into a ``size`` canvas and drawn."""
    lines = line if isinstance(line, list) else [line]
    radius = size * rng.uniform(0.36, 0.46)
    canvas = np.zeros((size, size), np.uint8)
    width = int(rng.integers(ranges.line_px[0], ranges.line_px[1] + 1))
    poly = [np.round((stroke * radius + size / 2) * 16).astype(np.int32) for stroke in lines]
    cv2.polylines(canvas, poly, False, 255, width, cv2.LINE_AA, shift=4)
    return canvas > 100


def _drawn_scene(rng: np.random.Generator, ranges: StrokeRanges) -> list[np.ndarray]:
    """An `other` drawing in several strokes, as the data set's README lists them.

    A cylinder (an outline with an ellipse across its top: ink inside the
    outline), a face (a round outline with eyes and a mouth), or a heart with
    a shallow notch: round things that are not circles.
    """
    t = np.linspace(0, 2 * np.pi, 120)
    choice = int(rng.integers(0, 3))
    if choice == 0:  # cylinder: sides, bottom arc, top ellipse
        w, h = rng.uniform(0.5, 0.8), rng.uniform(0.6, 0.9)
        e = rng.uniform(0.2, 0.4) * w
        top = np.stack([w * np.cos(t), -h + e * np.sin(t)], axis=1)
        half = t[:60]
        body = np.vstack([
            [[-w, -h], [-w, h]],
            np.stack([-w * np.cos(half), h + e * np.sin(half)], axis=1),
            [[w, h], [w, -h]],
        ])
        strokes = [top, _densify(body)]
    elif choice == 1:  # face
        eye = rng.uniform(0.06, 0.12)
        arc = np.linspace(0.2 * np.pi, 0.8 * np.pi, 30)
        strokes = [
            np.stack([np.cos(t), np.sin(t)], axis=1),
            np.stack([-0.35 + eye * np.cos(t), -0.3 + eye * np.sin(t)], axis=1),
            np.stack([0.35 + eye * np.cos(t), -0.3 + eye * np.sin(t)], axis=1),
            np.stack([0.5 * np.cos(arc), 0.15 + 0.35 * np.sin(arc)], axis=1),
        ]
    else:  # heart, notch depth drawn at random
        notch = rng.uniform(0.5, 3.0)
        x = 16 * np.sin(t) ** 3
        y = -(13 * np.cos(t) - notch * np.cos(2 * t) - 2 * np.cos(3 * t) - np.cos(4 * t))
        strokes = [np.stack([x, y], axis=1) / 16.0]
    angle = rng.uniform(-0.4, 0.4)
    out = []
    for stroke in strokes:
        stroke = stroke @ _rotation(angle).T
        out.append(stroke + _wobble(len(stroke), rng.uniform(*ranges.wobble), rng))
    scale = max(float(np.abs(np.vstack(out)).max()), 1e-6)
    return [stroke / scale for stroke in out]


def _densify(points: np.ndarray, per_side: int = 20) -> np.ndarray:
    t = np.linspace(0.0, 1.0, per_side, endpoint=False)[:, None]
    sides = [p + t * (q - p) for p, q in itertools.pairwise(points)]
    return np.vstack([*sides, points[-1:]])


#: Camera-like masks among the synthetic drawings: outlines (60 %) and
#: silhouettes of the training ranges; the thin and outlined ones are what the
#: default classifier sends to its drawing reader besides people's drawings.
CAMERA_LIKE_RANGES = ShapeRanges(
    rotation_deg=(-30.0, 30.0), scale=(0.45, 0.9), outline_probability=0.6
)


def synthetic_drawings(
    n_per_class: int,
    *,
    seed: int = 0,
    size: int = 70,
    ranges: StrokeRanges | None = None,
    camera_share: float = 0.15,
) -> tuple[list[np.ndarray], list[str]]:
    """``n_per_class`` synthetic drawings of each class, reproducible from ``seed``.

    A ``camera_share`` of them are camera-like masks (:data:`CAMERA_LIKE_RANGES`,
    96 px canvas); the rest are pen strokes (:func:`render_drawing`).
    """
    if n_per_class < 1:
        raise ValueError(f"n_per_class must be >= 1; received {n_per_class}")
    if not 0.0 <= camera_share <= 1.0:
        raise ValueError(f"camera_share must be in [0, 1]; received {camera_share!r}")
    rng = np.random.default_rng(seed)
    camera = np.random.default_rng([seed, 1])  # its own stream: strokes stay as they were
    masks, labels = [], []
    for _ in range(n_per_class):
        for kind in SYNTHETIC_CLASSES:
            if camera.random() < camera_share:
                masks.append(render_shape(kind, rng=camera, size=96, ranges=CAMERA_LIKE_RANGES))
            else:
                masks.append(render_drawing(kind, rng=rng, size=size, ranges=ranges))
            labels.append(kind)
    return masks, labels
