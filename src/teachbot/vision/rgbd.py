"""Every object on the table from one RGB-D frame: regions with colour and 3-D
kind (issue 10 §3).

:func:`regions_from_rgbd` is the entry point for a camera with depth (the
simulator's head camera): depth separates the objects from the support
(:mod:`teachbot.vision.depth`), each part's pixels vote its colour
(:mod:`teachbot.vision.colour`, black, white and grey included), and its 3-D
points give its kind (:mod:`teachbot.vision.kind`). A flat part larger than
any object (a table) is treated as a second support: the objects standing on
it are found the same way and the table itself is not reported.

:func:`regions_from_background` is the RGB-only (``--mono``) path: the pixels
that differ from a picture of the empty scene, traced into regions with their
colour; it cannot tell kinds (``Region.kind`` stays None).

``Region.shape`` keeps a 2-D name: by default the outline the kind shows from
above (cube -> square, prism -> triangle, cylinder -> circle, box ->
rectangle), or, with ``shape="classifier"``, the 2-D shape classifier's label
of the image mask (:func:`teachbot.vision.shape.classify_mask`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import cast

import cv2
import numpy as np

from teachbot.types import Region, RoiPic
from teachbot.vision.colour import COLOUR_NAMES, colour_labels_u8, rgb_to_hsv_u8, vote_colour
from teachbot.vision.depth import (
    DepthParams,
    Plane,
    background_mask,
    check_depth,
    fit_support_plane,
    label_parts,
    merge_occluded,
    point_cloud,
    standing_mask,
)
from teachbot.vision.geometry import Intrinsics
from teachbot.vision.image import as_rgb
from teachbot.vision.kind import (
    TOP_OUTLINE,
    KindFeatures,
    KindParams,
    classify_kind,
    kind_features,
    to_support_frame,
)
from teachbot.vision.segment import clean_mask, regions_from_mask

SHAPE_MODES = ("outline", "classifier", "none")


@dataclass(frozen=True)
class RgbdParams:
    """Parameters of :func:`regions_from_rgbd`.

    Attributes
    ----------
    depth : DepthParams
        Support plane and object separation.
    kind : KindParams
        Thresholds of the kind rules.
    min_object_height : float
        A part must reach this high above its support to be an object (floor
        marks and pads are 1 mm high; the flattest object, a disc, 20 mm).
    merge_extent : float
        Pieces of one colour on both sides of a nearer object are joined when
        together they span at most this many metres
        (:func:`teachbot.vision.depth.merge_occluded`); 0 never joins.
    max_float : float or None
        A part whose lowest visible point is higher than this above its support,
        with nothing nearer hiding its bottom, is in the air (the robot's arm
        reaching into the head camera's view, or an object it holds): it goes
        to ``RgbdResult.floating``, not to the objects. None keeps every part.
    max_footprint : float
        A part whose footprint seen from above (length x width, m²) is larger
        than this is furniture, not an object (the largest object, a 70 mm
        disc, covers 0.005; a table seen in part at the image's edge, whose
        top is not in view, 0.01 and more).
    white_share : float
        An achromatic part voted grey is white when at least this share of its
        pixels is white (the shaded side of a white object is grey; seen by the
        wrist camera, half of a white cylinder is); 0 keeps the plain vote.
    shape : {"outline", "classifier", "none"}
        How ``Region.shape`` is set (see the module text).
    """

    depth: DepthParams = field(default_factory=DepthParams)
    kind: KindParams = field(default_factory=KindParams)
    min_object_height: float = 0.008
    merge_extent: float = 0.13
    white_share: float = 0.3
    max_float: float | None = 0.03
    max_footprint: float = 0.007
    shape: str = "outline"

    def __post_init__(self) -> None:
        if self.shape not in SHAPE_MODES:
            raise ValueError(f"shape must be one of {', '.join(SHAPE_MODES)}, got {self.shape!r}")
        if not self.min_object_height > 0:
            raise ValueError(f"min_object_height must be > 0, got {self.min_object_height}")


@dataclass
class RgbdObject:
    """One object found in an RGB-D frame.

    Attributes
    ----------
    region : Region
        Pixels, box, colour, kind and 2-D shape.
    position : (3,) ndarray
        World point on the support under the middle of the object's visible
        points (where a gripper would aim, at the support's height).
    height : float
        Top of the object above its support, metres.
    support : Plane
        The plane it stands on (the floor, or a table top).
    features : KindFeatures
        The measurements its kind was decided from.
    """

    region: Region
    position: np.ndarray
    height: float
    support: Plane
    features: KindFeatures


@dataclass
class RgbdResult:
    """Everything :func:`analyse_rgbd` found: the objects (largest first), the
    floor plane, the supports found on it (table tops), the objects' pixel
    labels (1.. in the order of ``objects``), and the pixel masks of parts in
    the air (``floating``: the robot's own arm, or what it holds) and of parts
    too large to be objects (``furniture``: a table seen only in part)."""

    objects: list[RgbdObject]
    plane: Plane
    supports: list[Plane]
    labels: np.ndarray
    floating: list[np.ndarray] = field(default_factory=list)
    furniture: list[np.ndarray] = field(default_factory=list)

    @property
    def regions(self) -> list[Region]:
        return [o.region for o in self.objects]


def _check_inputs(rgb: np.ndarray, depth: np.ndarray, intrinsics: Intrinsics) -> np.ndarray:
    image = as_rgb(rgb)
    check_depth(depth, image.shape)
    if not isinstance(intrinsics, Intrinsics):
        raise ValueError(
            f"intrinsics must be a vision.geometry.Intrinsics (fx, fy, cx, cy), got "
            f"{type(intrinsics).__name__}"
        )
    return image


def _region_of(mask: np.ndarray, rgb: np.ndarray, hsv: np.ndarray) -> Region | None:
    """One region for one part's pixels. A part in pieces (an object seen on
    both sides of a nearer one) gets the box, mask and colour vote of all its
    pieces and the convex hull of them as its contour."""
    found = regions_from_mask(mask.astype(np.uint8) * 255, rgb, hsv, min_area=1.0)
    if len(found) <= 1:
        return found[0] if found else None
    ys, xs = np.nonzero(mask)
    x, y = int(xs.min()), int(ys.min())
    w, h = int(xs.max()) - x + 1, int(ys.max()) - y + 1
    crop = mask[y : y + h, x : x + w]
    colour, confidence = vote_colour(colour_labels_u8(hsv[y : y + h, x : x + w]), crop)
    hull = cv2.convexHull(np.concatenate([r.contour for r in found]).reshape(-1, 1, 2))
    return Region(
        bbox=(x, y, w, h), centroid=(float(xs.mean()), float(ys.mean())), area=float(xs.size),
        contour=hull.reshape(-1, 2).astype(np.int32), holes=[], colour=colour,
        colour_confidence=confidence,
        roi=RoiPic(image=rgb[y : y + h, x : x + w].copy(), mask=crop.copy()),
    )


def _measure(points: np.ndarray, plane: Plane, pixel: float,
             params: RgbdParams) -> tuple[KindFeatures, np.ndarray] | None:
    if len(points) < 4:
        return None
    n = np.asarray(plane.normal)
    local = to_support_frame(points, n, plane.offset)
    return kind_features(local, pixel=pixel, top_band=params.kind.top_band), local


def _white_in_shade(region: Region, hsv: np.ndarray, share: float) -> None:
    """A white object's shaded side votes grey; when at least ``share`` of an
    achromatic region's pixels are white it is white (a grey surface under the
    same light never reaches the white value bound)."""
    if region.colour != "grey" or share <= 0:
        return
    x, y, w, h = region.bbox
    labels = colour_labels_u8(hsv[y : y + h, x : x + w])[region.roi.mask]
    white = float(np.count_nonzero(labels == COLOUR_NAMES.index("white"))) / max(1, labels.size)
    if white >= share:
        region.colour, region.colour_confidence = "white", white


def _hanging(parts: dict[int, tuple[np.ndarray, np.ndarray]], labels: np.ndarray,
             depth: np.ndarray, max_float: float) -> set[int]:
    """Labels of the parts in the air: lowest visible point more than
    ``max_float`` above the support, and the bottom edge not hidden behind
    a nearer part that stands (a can behind a disc shows no bottom either,
    but the pixels under it are the nearer disc's). Parts hidden only by
    hanging parts, or by the robot's own body, hang too (the arm's upper link
    behind its gripper).

    ``parts`` maps label -> (pixel mask, points in the support frame).
    """
    below: dict[int, tuple[np.ndarray, np.ndarray]] = {}
    for label, (pix, local) in parts.items():
        if float(np.quantile(local[:, 2], 0.02)) <= max_float:
            continue
        cols = np.flatnonzero(pix.any(axis=0))
        bottom = pix.shape[0] - 1 - np.argmax(pix[::-1, cols], axis=0)
        inside = bottom + 1 < pix.shape[0]
        if not inside.any():
            continue  # cut by the image's lower edge: unknown, it stays
        cols, bottom = cols[inside], bottom[inside]
        nearer = depth[bottom + 1, cols] < depth[bottom, cols] - 0.01
        below[label] = (nearer, labels[bottom + 1, cols])
    hanging: set[int] = set()
    changed = True
    while changed:
        changed = False
        for label, (nearer, under) in below.items():
            if label in hanging:
                continue
            # only a standing part hides a bottom; the robot's own body (no part) does not
            hidden = nearer & (under > 0) & ~np.isin(under, list(hanging))
            if float(np.mean(hidden)) < 0.3:
                hanging.add(label)
                changed = True
    return hanging


def _flat_level(local: np.ndarray, params: RgbdParams) -> float | None:
    """Height of a horizontal face larger than ``support_min_area`` within one
    part (points in the support frame), or None: the most populated 2 mm
    height band, if its points cover that area seen from above."""
    z = local[:, 2]
    bins = np.floor(z / 0.002).astype(np.int64)
    values, counts = np.unique(bins, return_counts=True)
    band = z[bins == values[int(np.argmax(counts))]]
    level = float(np.median(band))
    if level < params.min_object_height:
        return None
    xy = local[np.abs(z - level) < 0.002, :2]
    if len(xy) < 3:
        return None
    hull = cv2.convexHull((xy / 1e-4).astype(np.float32))
    area = float(cv2.contourArea(hull)) * 1e-8
    return level if area > params.depth.support_min_area else None


def _on_support(points: np.ndarray, plane: Plane) -> np.ndarray:
    """The point of the support plane under the middle of ``points``."""
    centre = points.mean(axis=0)
    n = np.asarray(plane.normal)
    return cast(np.ndarray, centre - (centre @ n - plane.offset) * n)


def _objects_on(part: np.ndarray, points: np.ndarray, depth: np.ndarray, plane: Plane,
                k: Intrinsics, camera: np.ndarray, params: RgbdParams, rgb: np.ndarray,
                hsv: np.ndarray, supports: list[Plane], floating: list[np.ndarray],
                furniture: list[np.ndarray], *, level: int = 0) -> list[RgbdObject]:
    """Objects within the pixel mask ``part`` standing on ``plane``."""
    mask, _ = standing_mask(points, plane, camera, params.depth)
    mask &= part
    n, labels = label_parts(mask, depth, params.depth)
    if n > 3 and params.merge_extent > 0:  # an occluder and two pieces at least
        n, labels = merge_occluded(n, labels, depth, points, colour_labels_u8(hsv),
                                   max_extent=params.merge_extent)
    measured: dict[int, tuple[np.ndarray, np.ndarray, KindFeatures, np.ndarray]] = {}
    for label in range(1, n):
        pix = labels == label
        pts = points[pix]
        pixel = float(np.mean(depth[pix])) / k.fx
        m = _measure(pts, plane, pixel, params)
        if m is not None and m[0].height >= params.min_object_height:
            measured[label] = (pix, pts, m[0], m[1])
    hanging: set[int] = set()
    if params.max_float is not None:
        hanging = _hanging({i: (v[0], v[3]) for i, v in measured.items()}, labels, depth,
                           params.max_float)
    out: list[RgbdObject] = []
    for label, (pix, pts, f, local) in measured.items():
        if label in hanging:
            floating.append(pix)  # the robot's arm, or an object it holds
            continue
        shelf = _flat_level(local, params) if level == 0 else None
        if shelf is not None:
            # a table: its top becomes the support of what stands on it
            top_plane = Plane(plane.normal, plane.offset + shelf)
            supports.append(top_plane)
            out += _objects_on(pix, points, depth, top_plane, k, camera, params, rgb, hsv,
                               supports, floating, furniture, level=1)
            continue
        if f.length * f.width > params.max_footprint:
            furniture.append(pix)  # larger than anything a gripper takes: a table seen in part
            continue
        region = _region_of(pix, rgb, hsv)
        if region is None:
            continue
        _white_in_shade(region, hsv, params.white_share)
        kind, conf = classify_kind(f, params.kind)
        region.kind, region.kind_confidence = kind, conf
        if params.shape == "outline":
            region.shape, region.shape_confidence = TOP_OUTLINE.get(kind, "unknown"), conf
        out.append(RgbdObject(region, _on_support(pts, plane), f.height, plane, f))
    return out


def analyse_rgbd(rgb: np.ndarray, depth: np.ndarray, intrinsics: Intrinsics,
                 cam_pose: np.ndarray, params: RgbdParams | None = None) -> RgbdResult:
    """Find every object of an RGB-D frame, with colour, kind and 3-D position.

    Parameters
    ----------
    rgb : uint8 (H, W, 3)
        The colour image.
    depth : float (H, W)
        z-depth in metres along the optical axis, ``inf`` (or NaN, 0) where
        nothing was seen.
    intrinsics : Intrinsics
        Pinhole intrinsics in pixels (a ``robot.base.CameraIntrinsics`` is one).
    cam_pose : (4, 4) array
        ``world_from_camera`` in OpenCV axes (x right, y down, z forward),
        world z up.
    params : RgbdParams, optional

    Returns
    -------
    RgbdResult
        Objects largest first.

    Raises
    ------
    ValueError
        For malformed inputs, or when no support plane is in view.
    """
    p = params or RgbdParams()
    image = _check_inputs(rgb, depth, intrinsics)
    d = check_depth(depth)
    points = point_cloud(d, intrinsics, cam_pose)
    plane = fit_support_plane(points, p.depth)
    hsv = rgb_to_hsv_u8(image)
    camera = np.asarray(cam_pose, dtype=float)[:3, 3]
    supports: list[Plane] = []
    everything = np.ones(d.shape, dtype=bool)
    floating: list[np.ndarray] = []
    furniture: list[np.ndarray] = []
    objects = _objects_on(everything, points, d, plane, intrinsics, camera, p, image, hsv,
                          supports, floating, furniture)
    if p.shape == "classifier" and objects:
        from teachbot.vision.shape import classify_mask

        for o in objects:
            o.region.shape, o.region.shape_confidence = classify_mask(o.region.roi.mask)
    objects.sort(key=lambda o: -o.region.area)
    labels = np.zeros(d.shape, dtype=np.int32)
    for i, o in enumerate(objects, start=1):
        labels |= o.region.mask_in_frame(d.shape).astype(np.int32) * i
    return RgbdResult(objects, plane, supports, labels, floating, furniture)


def regions_from_rgbd(rgb: np.ndarray, depth: np.ndarray, intrinsics: Intrinsics,
                      cam_pose: np.ndarray, params: RgbdParams | None = None) -> list[Region]:
    """The regions of :func:`analyse_rgbd` (largest first), each with ``colour``,
    ``kind``, ``kind_confidence`` and ``shape`` set."""
    return analyse_rgbd(rgb, depth, intrinsics, cam_pose, params).regions


def regions_from_background(rgb: np.ndarray, background: np.ndarray, *, threshold: float = 30.0,
                            min_pixels: int = 12) -> list[Region]:
    """RGB-only objects: the pixels that differ from ``background`` (the empty
    scene from the same viewpoint, or :func:`teachbot.vision.depth.median_background`
    of several frames), cleaned and traced, largest first; colour by pixel vote,
    no kind."""
    image = as_rgb(rgb)
    mask = background_mask(image, as_rgb(background), threshold=threshold)
    cleaned = clean_mask(mask.astype(np.uint8) * 255, ksize=3)
    regions = regions_from_mask(cleaned, image, rgb_to_hsv_u8(image), min_area=float(min_pixels))
    return sorted(regions, key=lambda r: -r.area)


def region_mask_iou(a: np.ndarray, b: np.ndarray) -> float:
    """Intersection over union of two boolean masks (0 when both are empty)."""
    union = np.count_nonzero(a | b)
    return float(np.count_nonzero(a & b)) / union if union else 0.0


__all__ = [
    "RgbdObject",
    "RgbdParams",
    "RgbdResult",
    "analyse_rgbd",
    "region_mask_iou",
    "regions_from_background",
    "regions_from_rgbd",
]
