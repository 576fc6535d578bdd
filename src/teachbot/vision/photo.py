"""Objects in real photos: colour combined with edges (issue 13, ``detect --mode photo``).

The seeds' colour-first extraction (:mod:`teachbot.vision.segment`) thresholds
one frame-sized mask and traces it. In web photos that joins touching objects
of one colour, lets a background of the same hue swallow the object, and
returns every speck of colour as an object. This mode keeps the colour table
of :mod:`teachbot.vision.colour` for naming but finds objects so:

1. work on a copy shrunk to ``work_side`` pixels, smoothed by a Gaussian
   (speed, and it averages away JPEG chroma noise and texture);
2. one mask per chromatic colour, with a lower saturation bound than the
   table's (saturation and hue do not change with shading, value does),
   opened, closed, and with its holes filled (a highlight inside a fruit is
   a hole);
3. the Canny boundaries (seed 001) are cut out of each colour's mask: the
   parts they separate (touching objects of one colour, an object and a
   background of its hue) become markers, and a watershed gives every mask
   pixel back to one of them, so the parts tile the mask again;
4. a region over most of the frame touching three of its sides is
   background;
5. each remaining candidate is scored by a logistic model of thirteen shape,
   colour and boundary measures (:data:`FEATURE_NAMES`) and their pairwise
   products: size, solidity, saturation, value, thickness, aspect, extent,
   how much of its outline lies on an edge, frame sides touched, its
   colour's share, hue spread, colour contrast with a ring around it,
   circularity. Of candidates boxing the same object (IoU above
   ``overlap``) the best-scoring stays.
   The weights (:data:`SCORER_PATH`) were fitted on three quarters of the fruit
   photos (``teachbot evaluate detection --fit-scorer``); fragments scoring
   below ``min_score`` are dropped.

Pure: arrays in, :class:`~teachbot.types.Region` list out (frame pixels).
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import cv2
import numpy as np

from teachbot.types import Region
from teachbot.vision.colour import CHROMATIC_NAMES, HUE_LUT, colour_code, rgb_to_hsv_u8
from teachbot.vision.image import as_rgb
from teachbot.vision.segment import regions_from_mask, shifted


@dataclass(frozen=True)
class PhotoConfig:
    """Parameters of :func:`extract_photo_regions` (tuned on 3/4 of the fruit photos).

    Attributes
    ----------
    work_side : int
        Longer side of the working copy in pixels.
    blur_sigma : float
        Gaussian smoothing of the working copy, in working pixels.
    s_min, v_min : float
        Chromatic pixel: saturation and value at least these (in [0, 1]).
    close_fraction : float
        Closing kernel side as a fraction of the working copy's shorter side.
    min_area_fraction : float
        Smallest object as a fraction of the frame.
    canny_levels : tuple of float
        High Canny thresholds (low = 0.4 high, seed 001 eq. 23) of the
        boundaries that cut the colour masks, one candidate set each; 0 cuts
        nothing. The first level's edges feed the scorer's edge support.
    overlap : float
        Of two candidates whose boxes overlap more than this (IoU), the
        lower-scoring one is dropped.
    contained : float
        A candidate with more than this share of its box inside a better
        candidate's box is dropped as its fragment (1 keeps fragments).
    drop_background : bool
        Drop a region over half the frame touching three or more of its sides.
    min_score : float
        Candidates the region scorer gives a lower probability are dropped
        (0 keeps every candidate).
    """

    work_side: int = 320
    blur_sigma: float = 1.5
    s_min: float = 0.25
    v_min: float = 0.15
    close_fraction: float = 0.03
    min_area_fraction: float = 0.01
    canny_levels: tuple[float, ...] = (80.0, 40.0, 140.0)
    overlap: float = 0.5
    contained: float = 1.0
    drop_background: bool = True
    min_score: float = 0.15

    def __post_init__(self) -> None:
        if self.work_side < 32:
            raise ValueError(f"work_side must be >= 32 pixels, got {self.work_side}")
        for name in ("s_min", "v_min", "min_area_fraction", "close_fraction", "min_score",
                     "overlap", "contained"):
            value = getattr(self, name)
            if not 0.0 <= value <= 1.0:
                raise ValueError(f"{name} must be in [0, 1], got {value}")
        if self.blur_sigma < 0 or not self.canny_levels or min(self.canny_levels) < 0:
            raise ValueError(
                f"blur_sigma must be >= 0 and canny_levels one or more thresholds >= 0, got "
                f"{self.blur_sigma}, {self.canny_levels}")


@dataclass(frozen=True)
class Planes:
    """The smoothed working copy as HSV (full-range hue) and Lab, and the edge map
    the features use."""

    hsv: np.ndarray
    lab: np.ndarray
    edges: np.ndarray


@dataclass
class _Blob:
    """One candidate object on the working copy."""

    colour: str
    mask: np.ndarray  # uint8 0/255, working-copy size
    area: float


def _odd(k: float) -> int:
    k = max(3, round(k))
    return k if k % 2 else k + 1


def _fill_holes(mask: np.ndarray) -> np.ndarray:
    contours, _ = cv2.findContours(mask, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
    filled = np.zeros_like(mask)
    cv2.drawContours(filled, contours, -1, 255, thickness=cv2.FILLED)
    return filled


def _colour_masks(hsv: np.ndarray, cfg: PhotoConfig) -> dict[str, np.ndarray]:
    chroma = cv2.inRange(hsv, (0, int(np.ceil(cfg.s_min * 255)), int(np.ceil(cfg.v_min * 255))),
                         (255, 255, 255))
    hue_codes = cv2.LUT(hsv[..., 0], HUE_LUT)
    kernel = cv2.getStructuringElement(
        cv2.MORPH_ELLIPSE, (_odd(cfg.close_fraction * min(hsv.shape[:2])),) * 2)
    small = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (3, 3))
    masks = {}
    for name in CHROMATIC_NAMES:
        m = cv2.bitwise_and(chroma, cv2.inRange(hue_codes, colour_code(name), colour_code(name)))
        if cv2.countNonZero(m) == 0:
            continue
        m = cv2.morphologyEx(m, cv2.MORPH_OPEN, small)
        m = cv2.morphologyEx(m, cv2.MORPH_CLOSE, kernel)
        masks[name] = _fill_holes(m)
    return masks


def _components(mask: np.ndarray, min_area: float) -> list[np.ndarray]:
    n, labels, stats, _ = cv2.connectedComponentsWithStats(mask, connectivity=8)
    return [
        (labels == i).astype(np.uint8) * 255
        for i in range(1, n)
        if stats[i, cv2.CC_STAT_AREA] >= min_area
    ]


def _cut_by_edges(mask: np.ndarray, edges: np.ndarray, min_area: float) -> list[np.ndarray]:
    """The parts of one colour's mask that the Canny boundaries separate.

    The boundaries are cut out of the mask; each remaining connected part big
    enough is a marker, and a watershed on the mask's own distance relief
    gives every mask pixel back to a marker (so the parts tile the mask again).
    """
    cut = cv2.bitwise_and(mask, cv2.bitwise_not(edges))
    n, labels, stats, _ = cv2.connectedComponentsWithStats(cut, connectivity=4)
    keep = [i for i in range(1, n) if stats[i, cv2.CC_STAT_AREA] >= min_area]
    if len(keep) <= 1:
        return _components(mask, min_area)
    renumber = np.zeros(n, np.int32)  # component -> marker (0: left to the watershed)
    renumber[keep] = np.arange(1, len(keep) + 1, dtype=np.int32)
    markers = renumber[labels]
    background = len(keep) + 1
    markers[mask == 0] = background
    dist = cv2.distanceTransform(mask, cv2.DIST_L2, 3)
    relief = cv2.normalize(-dist, None, 0, 255, cv2.NORM_MINMAX).astype(np.uint8)
    cv2.watershed(cv2.merge([relief, relief, relief]), markers)
    parts = []
    grow = np.ones((3, 3), np.uint8)
    for j in range(1, background):
        # the watershed's ridge (label -1, also the frame's outermost pixels)
        # goes back to the parts beside it
        m = cv2.bitwise_and(cv2.dilate(cv2.inRange(markers, j, j), grow), mask)
        if cv2.countNonZero(m) >= min_area:
            parts.append(_fill_holes(m))  # a highlight ringed by its own edge
    return parts


def _is_background(blob: _Blob) -> bool:
    """A region over most of the frame touching three or four of its sides."""
    h, w = blob.mask.shape
    x, y, bw, bh = cv2.boundingRect(blob.mask)
    sides = (x == 0) + (y == 0) + (x + bw == w) + (y + bh == h)
    return sides >= 3 and blob.area > 0.5 * h * w


def _edge_map(grey: np.ndarray, high: float) -> np.ndarray:
    return cv2.dilate(cv2.Canny(grey, 0.4 * high, high), np.ones((3, 3), np.uint8))


def _box_iou(a: tuple[int, int, int, int], b: tuple[int, int, int, int]) -> float:
    ix = max(0, min(a[0] + a[2], b[0] + b[2]) - max(a[0], b[0]))
    iy = max(0, min(a[1] + a[3], b[1] + b[3]) - max(a[1], b[1]))
    inter = ix * iy
    return inter / float(a[2] * a[3] + b[2] * b[3] - inter)


def candidate_blobs(rgb_small: np.ndarray, cfg: PhotoConfig) -> tuple[list[_Blob], Planes]:
    """Candidate objects before scoring, with the smoothed HSV frame and the edge map
    the features use (Canny at ``canny_levels[0]``, or none)."""
    if cfg.blur_sigma > 0:
        rgb_small = cv2.GaussianBlur(rgb_small, (0, 0), cfg.blur_sigma)
    hsv = rgb_to_hsv_u8(rgb_small)
    min_area = cfg.min_area_fraction * hsv.shape[0] * hsv.shape[1]
    grey = cv2.cvtColor(rgb_small, cv2.COLOR_RGB2GRAY)
    edge_maps = [None if high <= 0 else _edge_map(grey, high) for high in cfg.canny_levels]
    masks = _colour_masks(hsv, cfg)
    blobs: list[_Blob] = []
    boxes: list[tuple[str, tuple[int, int, int, int]]] = []
    for edges in edge_maps:
        for name, mask in masks.items():
            parts = (_components(mask, min_area) if edges is None
                     else _cut_by_edges(mask, edges, min_area / 4))
            for m in parts:
                blob = _Blob(name, m, float(cv2.countNonZero(m)))
                if blob.area < min_area or (cfg.drop_background and _is_background(blob)):
                    continue
                box = cv2.boundingRect(m)
                # the same part found again at another edge level
                if any(c == name and _box_iou(box, o) > 0.9 for c, o in boxes):
                    continue
                boxes.append((name, box))
                blobs.append(blob)
    feature_edges = edge_maps[0] if edge_maps[0] is not None else np.zeros_like(grey)
    return blobs, Planes(hsv, cv2.cvtColor(rgb_small, cv2.COLOR_RGB2LAB), feature_edges)


def _inside(a: tuple[int, int, int, int], b: tuple[int, int, int, int]) -> float:
    """Share of box ``a`` inside box ``b``."""
    ix = max(0, min(a[0] + a[2], b[0] + b[2]) - max(a[0], b[0]))
    iy = max(0, min(a[1] + a[3], b[1] + b[3]) - max(a[1], b[1]))
    return ix * iy / float(max(1, a[2] * a[3]))


def _suppress(
    scored: list[tuple[_Blob, float]], overlap: float, contained: float = 1.01
) -> list[tuple[_Blob, float]]:
    """Best score first; a candidate whose box overlaps a kept one by more than
    ``overlap`` (IoU), or lies inside one by more than ``contained`` of its own
    box, is the same object found another way (or a fragment of it)."""
    kept: list[tuple[_Blob, float, tuple[int, int, int, int]]] = []
    for blob, p in sorted(scored, key=lambda bp: -bp[1]):
        box = cv2.boundingRect(blob.mask)
        if all(_box_iou(box, k[2]) <= overlap and _inside(box, k[2]) <= contained
               for k in kept):
            kept.append((blob, p, box))
    return [(b, p) for b, p, _ in kept]


FEATURE_NAMES = (
    "log_area", "solidity", "mean_s", "mean_v", "thickness", "aspect", "extent",
    "edge_support", "border_sides", "hue_share", "std_hue", "ring_contrast", "circularity",
)


def _ring_size(frame_shape: tuple[int, ...]) -> int:
    return _odd(0.04 * min(frame_shape[:2]))


def _ring_contrast(mask: np.ndarray, lab: np.ndarray, k: int) -> float:
    """Lab distance between the blob's mean colour and a ring just outside it (/100)."""
    ring = cv2.subtract(cv2.dilate(mask, cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (k, k))),
                        mask)
    if cv2.countNonZero(ring) == 0:
        return 0.0
    inside = np.array(cv2.mean(lab, mask=mask)[:3])
    outside = np.array(cv2.mean(lab, mask=ring)[:3])
    return float(np.linalg.norm(inside - outside)) / 100.0


def blob_features(blob: _Blob, planes: Planes) -> np.ndarray:
    """Shape, colour and boundary measures of one blob (see :data:`FEATURE_NAMES`).

    Measured on a crop around the blob, wide enough for the ring and the
    distance transform, so the figures are those of the whole frame.
    """
    h, w = blob.mask.shape
    k = _ring_size(blob.mask.shape)
    bx, by, bbw, bbh = cv2.boundingRect(blob.mask)
    pad = k // 2 + 2
    x0, y0 = max(0, bx - pad), max(0, by - pad)
    x1, y1 = min(w, bx + bbw + pad), min(h, by + bbh + pad)
    mask = blob.mask[y0:y1, x0:x1]
    hsv = planes.hsv[y0:y1, x0:x1]
    contours, _ = cv2.findContours(mask, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE,
                                   offset=(x0, y0))
    contour = max(contours, key=cv2.contourArea)
    hull_area = cv2.contourArea(cv2.convexHull(contour))
    x, y, bw, bh = cv2.boundingRect(contour)
    (_, _), (rw, rh), _ = cv2.minAreaRect(contour)
    _h, mean_s, mean_v, _ = cv2.mean(hsv, mask=mask)
    pts = contour.reshape(-1, 2)
    inner = (pts[:, 0] > 0) & (pts[:, 1] > 0) & (pts[:, 0] < w - 1) & (pts[:, 1] < h - 1)
    support = (float(np.mean(planes.edges[pts[inner, 1], pts[inner, 0]] > 0)) if inner.any()
               else 0.0)
    inside = mask > 0
    hue = hsv[..., 0][inside].astype(np.float32) * (2 * np.pi / 256)
    resultant = float(np.hypot(np.cos(hue).mean(), np.sin(hue).mean()))
    sides = (x == 0) + (y == 0) + (x + bw == w) + (y + bh == h)
    thickness = 2.0 * float(cv2.distanceTransform(mask, cv2.DIST_L2, 3).max())
    return np.array([
        np.log(blob.area / (h * w)),
        blob.area / hull_area if hull_area else 0.0,
        mean_s / 255, mean_v / 255,
        thickness / min(h, w),
        min(rw, rh) / max(rw, rh, 1e-6),
        blob.area / max(1, bw * bh),
        support,
        float(sides),
        float(np.mean(cv2.LUT(hsv[..., 0], HUE_LUT)[inside] == colour_code(blob.colour))),
        np.sqrt(max(0.0, -2 * np.log(max(resultant, 1e-6)))),
        _ring_contrast(mask, planes.lab[y0:y1, x0:x1], k),
        4 * np.pi * blob.area / max(1.0, cv2.arcLength(contour, True)) ** 2,
    ], dtype=np.float64)


def quadratic_terms(z: np.ndarray) -> np.ndarray:
    """Rows ``z`` (n, d) with every product ``z_i z_j`` (i <= j) appended: (n, d + d(d+1)/2)."""
    z = np.atleast_2d(z)
    i, j = np.triu_indices(z.shape[1])
    return np.hstack([z, z[:, i] * z[:, j]])


@dataclass(frozen=True)
class RegionScorer:
    """Logistic model on the standardised measures of :data:`FEATURE_NAMES` and
    their pairwise products: ``p = 1 / (1 + exp(-(w . q(z) + b)))`` with
    ``z = (x - mean) / scale`` and ``q`` :func:`quadratic_terms`."""

    mean: tuple[float, ...]
    scale: tuple[float, ...]
    weights: tuple[float, ...]
    bias: float

    def __post_init__(self) -> None:
        n = len(FEATURE_NAMES)
        if not len(self.mean) == len(self.scale) == n or len(self.weights) != n + n * (n + 1) // 2:
            raise ValueError(f"a region scorer needs {n} means and scales and "
                             f"{n + n * (n + 1) // 2} weights")

    def probability(self, features: np.ndarray) -> np.ndarray:
        """Probability of being an object for each row of ``features`` (n, d)."""
        z = (np.atleast_2d(features) - np.asarray(self.mean)) / np.asarray(self.scale)
        return 1.0 / (1.0 + np.exp(-(quadratic_terms(z) @ np.asarray(self.weights) + self.bias)))

    def to_dict(self) -> dict[str, object]:
        return {"features": list(FEATURE_NAMES), "mean": list(self.mean),
                "scale": list(self.scale), "weights": list(self.weights), "bias": self.bias}

    @classmethod
    def from_dict(cls, data: dict[str, object]) -> RegionScorer:
        if data.get("features") != list(FEATURE_NAMES):
            raise ValueError(f"scorer features {data.get('features')} are not "
                             f"{list(FEATURE_NAMES)}; refit it")
        return cls(tuple(data["mean"]), tuple(data["scale"]),  # type: ignore[arg-type]
                   tuple(data["weights"]), float(data["bias"]))  # type: ignore[arg-type]


#: Fitted by ``teachbot evaluate detection --fit-scorer`` on the tuning photos
#: (fruit-detection-voc images whose index is not a multiple of 4).
SCORER_PATH = Path(__file__).with_name("models") / "photo_scorer.json"


@lru_cache(maxsize=4)
def load_scorer(path: str | None = None) -> RegionScorer:
    """The region scorer saved at ``path`` (the shipped one when omitted)."""
    p = Path(path) if path else SCORER_PATH
    try:
        return RegionScorer.from_dict(json.loads(p.read_text(encoding="utf-8")))
    except (OSError, ValueError, KeyError, TypeError) as exc:
        raise ValueError(f"{p}: not a region scorer ({exc})") from exc


def scored_candidates(
    rgb_small: np.ndarray, cfg: PhotoConfig, scorer: RegionScorer | None = None
) -> list[tuple[_Blob, float]]:
    """Candidates of a working-size frame with the scorer's probability each."""
    blobs, planes = candidate_blobs(rgb_small, cfg)
    if not blobs:
        return []
    feats = np.stack([blob_features(b, planes) for b in blobs])
    probs = (scorer or load_scorer()).probability(feats)
    return _suppress([(b, float(p)) for b, p in zip(blobs, probs, strict=True)], cfg.overlap,
                     cfg.contained)


def _working_copy(rgb: np.ndarray, cfg: PhotoConfig) -> tuple[np.ndarray, float]:
    h, w = rgb.shape[:2]
    scale = min(1.0, cfg.work_side / max(h, w))
    if scale == 1.0:
        return rgb, 1.0
    size = (max(1, round(w * scale)), max(1, round(h * scale)))
    return cv2.resize(rgb, size, interpolation=cv2.INTER_AREA), scale


def photo_candidates(
    image: np.ndarray, config: PhotoConfig | None = None, *, order: str = "rgb"
) -> list[tuple[str, tuple[int, int, int, int], np.ndarray]]:
    """Every candidate before scoring: ``(colour, bbox in frame pixels, features)``
    (the training rows of the region scorer)."""
    cfg = config or PhotoConfig()
    small, scale = _working_copy(as_rgb(image, order=order), cfg)
    blobs, planes = candidate_blobs(small, cfg)
    out = []
    for b in blobs:
        x, y, w, h = cv2.boundingRect(b.mask)
        box = (int(x / scale), int(y / scale), round(w / scale), round(h / scale))
        out.append((b.colour, box, blob_features(b, planes)))
    return out


def extract_photo_regions(
    image: np.ndarray, *, order: str = "rgb", config: PhotoConfig | None = None,
    scorer: RegionScorer | None = None,
) -> list[Region]:
    """Find coloured objects in a real photo (colour cut by edges, fragments scored).

    Parameters
    ----------
    image : ndarray
        Any accepted image (:mod:`teachbot.vision.image`); RGB unless ``order="bgr"``.
    config : PhotoConfig, optional
        Parameters; the tuned defaults when omitted.
    scorer : RegionScorer, optional
        The candidate scorer; the shipped one (:func:`load_scorer`) when omitted.

    Returns
    -------
    list of Region
        In the frame's own pixels, largest first. ``colour`` is the colour
        whose mask found the object; ``colour_confidence`` that colour's
        share of the region's pixels.
    """
    cfg = config or PhotoConfig()
    rgb = as_rgb(image, order=order)
    small, scale = _working_copy(rgb, cfg)
    blobs = [b for b, p in scored_candidates(small, cfg, scorer) if p >= cfg.min_score]
    if not blobs:
        return []
    regions: list[Region] = []
    for blob in blobs:
        region = _to_frame(blob, rgb, scale)
        if region is not None:
            regions.append(region)
    regions.sort(key=lambda r: -r.area)
    return regions


def _to_frame(blob: _Blob, rgb: np.ndarray, scale: float) -> Region | None:
    """A working-copy blob as a Region of the full frame (its crop upscaled only)."""
    h, w = rgb.shape[:2]
    sx, sy, sw, sh = cv2.boundingRect(blob.mask)
    x0, y0 = int(sx / scale), int(sy / scale)
    x1, y1 = min(w, int(np.ceil((sx + sw) / scale))), min(h, int(np.ceil((sy + sh) / scale)))
    crop = np.ascontiguousarray(blob.mask[sy:sy + sh, sx:sx + sw])
    if scale != 1.0:
        crop = cv2.resize(crop, (x1 - x0, y1 - y0), interpolation=cv2.INTER_LINEAR)
        crop = cv2.threshold(crop, 127, 255, cv2.THRESH_BINARY)[1]
    rgb_crop = rgb[y0:y1, x0:x1]
    hsv_crop = rgb_to_hsv_u8(rgb_crop)
    found = regions_from_mask(crop, rgb_crop, hsv_crop, min_area=1.0)
    if not found:
        return None
    r = max(found, key=lambda q: q.area)
    r.children = []
    inside = crop > 0
    r.colour_confidence = float(np.mean(cv2.LUT(hsv_crop[..., 0], HUE_LUT)[inside]
                                        == colour_code(blob.colour)))
    r.colour = blob.colour
    return shifted(r, x0, y0)
