"""What the skills see: one sighting of a target in the head camera (depth or
RGB alone), one search by turning, one arm-camera observation, the narrow
side for the fingers, and the object's kind from above (arm camera + depth).

Only the :class:`~teachbot.robot.base.Robot` interface is used: ground truth
never enters.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import cv2
import numpy as np

from teachbot.agent.skills.motion import BaseParams, turn_by
from teachbot.agent.skills.target import Target, seen_kind
from teachbot.robot.base import Frame, Robot
from teachbot.robot.hardware.base_link import lamp_decision
from teachbot.robot.hardware.errors import HardwareError
from teachbot.types import Region
from teachbot.vision.geometry import distance_from_height, metric_size, pixel_ray
from teachbot.vision.segment import extract_regions
from teachbot.vision.shape import label_shapes


@dataclass(frozen=True)
class SenseParams:
    """Numbers of seeing and searching (pixels, metres, radians)."""

    min_region_pixels: int = 12
    min_area_fraction: float = 0.0002  # head camera: far objects are small
    head_depth: bool = True  # False: locate by seed 001 eq. 24-25 from RGB alone
    search_turn: float = math.radians(40)
    max_search_turns: int = 9
    distinct_distance: float = 0.06  # sightings further apart are different objects
    distinct_area_share: float = 0.25  # ... and at least this share of the largest one's area
    dark_below: float = 0.15  # mean image brightness (0..1) under which the lamp goes on ...
    bright_above: float = 0.40  # ... and light-sensor level over which it goes off again


@dataclass
class Sighting:
    """One object seen in the head camera: world ``centre`` (x, y, z_top),
    size, distances (depth and seed 001 eq. 24), and its kind word if vision
    could tell (:func:`teachbot.agent.skills.target.seen_kind`)."""

    region: Region
    frame: Frame
    centre: np.ndarray
    width: float
    height: float
    distance_depth: float
    distance_eq24: float | None
    kind: str | None = None

    def describe(self) -> dict:
        """Colour, kind word, world position and side ("left" / "right" / "ahead")."""
        side = bearing_side(self.frame, self.region)
        return {"colour": self.region.colour, "kind": self.kind,
                "position": [round(float(v), 3) for v in self.centre], "side": side}


def bearing_side(frame: Frame, region: Region) -> str:
    """Where a region is in the view: left / right third, else ahead."""
    x = region.centroid[0] / max(frame.intrinsics.width, 1)
    return "left" if x < 0.4 else "right" if x > 0.6 else "ahead"


def world_points(frame: Frame, mask: np.ndarray) -> np.ndarray:
    """World points (N, 3) of the mask's pixels that have finite depth."""
    if frame.depth is None:
        raise ValueError("the frame has no depth")
    ys, xs = np.nonzero(mask & np.isfinite(frame.depth))
    if xs.size == 0:
        return np.zeros((0, 3))
    d = frame.depth[ys, xs].astype(float)
    k = frame.intrinsics
    cam = np.stack([(xs - k.cx) * d / k.fx, (ys - k.cy) * d / k.fy, d, np.ones_like(d)])
    return (frame.pose @ cam)[:3].T


def head_regions(frame: Frame, colour: str | None, params: SenseParams) -> list[Region]:
    """Object regions of the head camera (of ``colour`` when given).

    With depth, every object standing on the floor or a table, black, white
    and grey included, each with its 3-D kind
    (:func:`teachbot.vision.rgbd.regions_from_rgbd`); without depth (or with
    no support plane in view) the chromatic colour extraction, with 2-D
    shapes when a shape model is there. The head camera sees the robot's own
    base along its bottom edge; nothing the robot can reach reaches that edge,
    so regions touching it are its body and are left out.
    """
    regions: list[Region] | None = None
    if frame.depth is not None:
        from teachbot.vision.rgbd import regions_from_rgbd

        try:
            regions = regions_from_rgbd(frame.rgb, frame.depth, frame.intrinsics, frame.pose)
        except ValueError:  # no support plane in view (looking at a wall, say)
            regions = None
        if regions is not None and colour is not None:
            regions = [r for r in regions if r.colour == colour]
    if regions is None:
        regions = extract_regions(frame.rgb, colour=colour,
                                  min_area_fraction=params.min_area_fraction)
        try:
            label_shapes(regions)
        except (OSError, ValueError):
            pass  # no trained shape model here: colour and depth still decide
    height = frame.rgb.shape[0]
    min_pixels = max(params.min_region_pixels,
                     params.min_area_fraction * frame.rgb.shape[0] * frame.rgb.shape[1])
    return [r for r in regions if r.area >= min_pixels and r.bbox[1] + r.bbox[3] < height - 1]


def sight_mono(frame: Frame, region: Region) -> Sighting | None:
    """Position and size from one RGB image and the camera pose alone (seed 001
    eq. 24-25): the object stands on the floor, so its silhouette's lowest row
    is at ground distance ``BC = H / tan(alpha_bottom)`` (eq. 24 with h = 0);
    its top row then gives the height ``h = H - (BC + depth) tan(alpha_top)``,
    taking the object's depth as its width."""
    k = frame.intrinsics
    rot, cam = frame.pose[:3, :3], frame.pose[:3, 3]
    camera_height = float(cam[2])
    _, y, w, h = region.bbox
    u = float(region.centroid[0])

    def ray(v: float) -> tuple[float, np.ndarray]:
        d = rot @ pixel_ray(u, v, k)
        return math.atan2(-d[2], math.hypot(d[0], d[1])), d

    alpha_bottom, d_bottom = ray(y + h - 0.5)
    alpha_top, _ = ray(y + 0.5)
    if not 0 < alpha_bottom < math.pi / 2:
        return None
    ground = distance_from_height(camera_height=camera_height, object_height=0.0,
                                  tilt_rad=alpha_bottom)
    width = metric_size(w, math.hypot(ground, camera_height), k.fx)
    height = camera_height - (ground + width) * math.tan(alpha_top)
    height = float(np.clip(height, 0.01, camera_height - 0.05))
    horizontal = d_bottom[:2] / max(np.linalg.norm(d_bottom[:2]), 1e-9)
    xy = cam[:2] + horizontal * (ground + width / 2)
    return Sighting(region, frame, np.array([xy[0], xy[1], height]), width, height,
                    float("nan"), ground, kind=seen_kind(region.kind))


def sight_depth(frame: Frame, region: Region, min_points: int) -> Sighting | None:
    """Position and size of a region from the head camera's depth image, with
    the seed 001 eq. 24-25 ground distance beside it."""
    mask = region.mask_in_frame(frame.rgb.shape)
    pts = world_points(frame, mask)
    if len(pts) < min_points:
        return None
    top = float(np.percentile(pts[:, 2], 95))
    height = max(top, 0.01)
    upper = pts[pts[:, 2] >= 0.6 * top]
    xy = upper[:, :2].mean(axis=0) if len(upper) else pts[:, :2].mean(axis=0)
    cam = frame.pose[:3, 3]
    view = xy - cam[:2]
    view /= max(np.linalg.norm(view), 1e-9)
    lateral = pts[:, :2] @ np.array([-view[1], view[0]])
    width = float(np.percentile(lateral, 98) - np.percentile(lateral, 2))
    distance_depth = float(np.linalg.norm(xy - cam[:2]))
    # Seed 001 eq. 24-25: ground distance from the camera height H, the object's
    # height h and the depression angle alpha of the ray to the object's top.
    k = frame.intrinsics
    v_top = float(region.bbox[1])
    ray = frame.pose[:3, :3] @ np.array([0.0, (v_top - k.cy) / k.fy, 1.0])
    alpha = math.atan2(-ray[2], math.hypot(ray[0], ray[1]))
    try:
        eq24 = distance_from_height(camera_height=float(cam[2]), object_height=height,
                                    tilt_rad=alpha)
    except ValueError:
        eq24 = None
    return Sighting(region, frame, np.array([xy[0], xy[1], height]), width, height,
                    distance_depth, eq24, kind=seen_kind(region.kind))


def _distinct(sightings: list[Sighting], params: SenseParams) -> list[Sighting]:
    """One sighting per object: fragments near a bigger region are dropped, and
    so are regions much smaller than the biggest (specks, not objects)."""
    ordered = sorted(sightings, key=lambda s: s.region.area, reverse=True)
    kept: list[Sighting] = []
    for s in ordered:
        if kept and s.region.area < params.distinct_area_share * kept[0].region.area:
            continue
        if all(np.linalg.norm(s.centre[:2] - k.centre[:2]) > params.distinct_distance
               for k in kept):
            kept.append(s)
    return kept


@dataclass
class Look:
    """One look of the head camera for a target: the sightings that fit
    (``fits``, best first) and the objects of the same colour or kind that do
    not (``others``: what the robot can say it sees instead)."""

    fits: list[Sighting] = field(default_factory=list)
    others: list[Sighting] = field(default_factory=list)
    #: every object seen (any colour): what a drive must go round
    everything: list[Sighting] = field(default_factory=list)


def brightness(rgb: np.ndarray) -> float:
    """Mean brightness of an RGB picture in [0, 1]."""
    return float(np.asarray(rgb, dtype=np.float32).mean()) / 255.0


def lit_frame(robot: Robot, camera: str = "scene", *, depth: bool = True,
              params: SenseParams | None = None) -> Frame:
    """A picture from ``camera``, with the lamp switched as seed 001 §IV.C does:
    on when the light sensor (if the robot has one) reads dark, or when the
    picture itself is dark (then the picture is taken again); off when the
    light sensor reads bright again. A robot without a lamp just gives its picture."""
    params = params or SenseParams()
    lamp_on = bool(getattr(robot, "lamp_on", False))
    try:
        level = robot.light()
    except HardwareError:  # a hardware robot without its base: no light sensor
        level = None
    if level is not None:
        wanted = lamp_decision(level, lamp_on, dark_below=params.dark_below,
                               bright_above=params.bright_above)
        if wanted != lamp_on and robot.set_lamp(wanted):
            lamp_on = wanted
            robot.wait(0.05)
    frame = robot.frame(camera, depth=depth)
    if not lamp_on and brightness(frame.rgb) < params.dark_below and robot.set_lamp(True):
        robot.wait(0.05)
        frame = robot.frame(camera, depth=depth)
    return frame


def look_for(robot: Robot, target: Target, params: SenseParams) -> Look:
    """Look once with the head camera for ``target``.

    A region fits when its colour is the target's (if one was said) and its
    kind, when vision tells one, is one the target accepts; a 2-D outline the
    target may look like ranks first.
    """
    frame = lit_frame(robot, "scene", depth=params.head_depth, params=params)
    everything = []
    # with depth one look finds every object (the others are obstacles to drive round)
    for region in head_regions(frame, None if params.head_depth else target.colour, params):
        s = (sight_depth(frame, region, params.min_region_pixels) if params.head_depth
             else sight_mono(frame, region))
        if s is not None:
            everything.append(s)
    sightings = [s for s in everything
                 if target.colour is None or s.region.colour == target.colour]
    look = Look(everything=everything)
    for s in _distinct(sightings, params):
        (look.others if target.accepts(s.kind) is False else look.fits).append(s)
    look.fits.sort(key=lambda s: (s.region.shape in target.outlines, s.region.area), reverse=True)
    return look


def search(robot: Robot, target: Target, params: SenseParams,
           base: BaseParams | None = None) -> tuple[Look, int]:
    """Look, turning the base by ``search_turn`` until something fits, or an
    object of the target's colour is in view (at most ``max_search_turns``
    turns); returns the last look and the turns made."""
    base = base or BaseParams()
    look = look_for(robot, target, params)
    turns = 0
    # an object of the target's colour in view stops the search too: a closer
    # look decides whether it fits (turning away would lose it)
    while not look.fits and not look.others and turns < params.max_search_turns:
        turn_by(robot, params.search_turn, base)
        turns += 1
        look = look_for(robot, target, params)
    return look, turns


# ---------------------------------------------------------------------------
# The arm camera


@dataclass
class ArmView:
    """The target's largest region in the arm camera: offsets from the
    principal point (normalised to the half image and in pixels) and the
    depth of its top (None without depth)."""

    region: Region
    frame: Frame
    ex: float
    ey: float
    dx_px: float
    dy_px: float
    d_top: float | None

    @property
    def offset_px(self) -> float:
        return math.hypot(self.dx_px, self.dy_px)


def arm_view(frame: Frame, colour: str | None, *, min_pixels: int = 12) -> ArmView | None:
    """The largest region of ``colour`` in an arm-camera frame; None if none
    (or, with a depth image, none with a finite depth)."""
    regions = [r for r in extract_regions(frame.rgb, colour=colour) if r.area >= min_pixels]
    if not regions:
        return None
    region = max(regions, key=lambda r: r.area)
    k = frame.intrinsics
    dx = float(region.centroid[0] - k.cx)
    dy = float(region.centroid[1] - k.cy)
    d_top = None
    if frame.depth is not None:
        mask = region.mask_in_frame(frame.rgb.shape)
        d = frame.depth[mask & np.isfinite(frame.depth)]
        if d.size == 0:
            return None
        d_top = float(np.percentile(d, 10))
    return ArmView(region, frame, dx / (k.width / 2), dy / (k.height / 2), dx, dy, d_top)


def arm_offset(frame: Frame, colour: str, *, min_pixels: int = 12
               ) -> tuple[float, float, float] | None:
    """The largest ``colour`` region's centroid offset from the principal point:
    ``(dx, dy)`` in pixels and the pixel distance; None if nothing of that colour."""
    view = arm_view(frame, colour, min_pixels=min_pixels)
    return None if view is None else (view.dx_px, view.dy_px, view.offset_px)


def narrow_side(region: Region, d_top: float, frame: Frame) -> tuple[float, float]:
    """Roll angle that closes the fingers across the region's narrow side, and
    that side's length in metres (seen at depth ``d_top``)."""
    corners = cv2.boxPoints(cv2.minAreaRect(region.contour.astype(np.float32)))
    e1, e2 = corners[1] - corners[0], corners[2] - corners[1]
    short = e1 if np.linalg.norm(e1) <= np.linalg.norm(e2) else e2
    # the fingers close along the image x-axis at roll 0; roll turns that
    # direction by the same angle in the image (x right, y down)
    angle = math.atan2(float(short[1]), float(short[0]))
    angle = (angle + math.pi / 2) % math.pi - math.pi / 2
    width = metric_size(float(np.linalg.norm(short)), d_top, frame.intrinsics.fx)
    return angle, width


@dataclass(frozen=True)
class KindParams:
    """Thresholds of :func:`kind_from_above` (metres, ratios); tuned on seeds
    0-19 of ``teachbot evaluate skills --skill kinds`` (20-39 held out), the
    curved-top spread lowered after a 4 cm sphere of grasp scene 18."""

    curved_spread: float = 0.002  # depth spread over the inner top: a curved top (flat: 0)
    elongated: float = 2.6  # long / short side of the outline: a banana
    square: float = 1.18  # long / short below this: square outline
    box_fill: float = 0.88  # area / min-area-rectangle at least: a box outline
    triangle_fill: float = 0.86  # area / enclosing triangle at least: a triangle
    mug_solidity: float = 0.955  # area / convex hull below this (a handle): a mug
    disc_height: float = 0.032  # flat and lower than this: a disc
    can_height: float = 0.083  # round, flat and higher than this: a can
    ball_height: float = 0.057  # curved, round and higher than this: a ball (else a sphere)
    min_pixels: int = 250  # a smaller region's outline is too coarse to tell: unknown


def top_view_features(view: ArmView) -> dict[str, float]:
    """Shape and depth measures of an object seen from above (arm camera, depth)."""
    region, frame = view.region, view.frame
    contour = region.contour.astype(np.float32)
    area = float(cv2.contourArea(contour)) or float(region.area)
    (_, _), (w, h), _ = cv2.minAreaRect(contour)
    long_side, short_side = max(w, h), max(min(w, h), 1e-6)
    hull = float(cv2.contourArea(cv2.convexHull(contour))) or area
    triangle_area, _ = cv2.minEnclosingTriangle(contour.reshape(-1, 1, 2))
    mask = region.mask_in_frame(frame.rgb.shape).astype(np.uint8)
    size = max(3, int(0.3 * short_side))
    inner = cv2.erode(mask, np.ones((size, size), np.uint8)).astype(bool)
    spread = 0.0
    if frame.depth is not None:
        d = frame.depth[inner & np.isfinite(frame.depth)]
        if d.size >= 5:
            spread = float(np.percentile(d, 90) - np.percentile(d, 10))
    cam_z = float(frame.pose[2, 3])
    height = cam_z - view.d_top if view.d_top is not None else float("nan")
    return {"aspect": long_side / short_side, "rect_fill": area / max(w * h, 1e-6),
            "solidity": area / max(hull, 1e-6),
            "triangle_fill": area / max(float(triangle_area), 1e-6),
            "spread": spread, "height": height}


def kind_from_above(view: ArmView, params: KindParams | None = None
                    ) -> tuple[str | None, dict]:
    """The object's kind from the arm camera straight above it (with depth).

    A curved top is a sphere / ball (round) or a banana (long); a flat top is
    named by its outline: triangle -> prism, square -> cube, rectangle -> box,
    round with a handle -> mug, and round by its height: disc, cylinder, can.
    Returns the kind (None for a region under ``min_pixels``: too coarse to
    tell) and the measures it was decided on.
    """
    params = params or KindParams()
    f = top_view_features(view)
    f["pixels"] = float(view.region.area)
    if view.region.area < params.min_pixels:
        return None, {k: round(v, 4) for k, v in f.items()}
    if f["aspect"] >= params.elongated:
        kind = "banana"
    elif f["spread"] >= params.curved_spread:
        if f["aspect"] >= 0.8 * params.elongated:
            kind = "banana"
        else:
            kind = "ball" if f["height"] > params.ball_height else "sphere"
    elif f["triangle_fill"] >= params.triangle_fill and f["rect_fill"] < 0.8:
        kind = "prism"
    elif f["rect_fill"] >= params.box_fill:
        kind = "cube" if f["aspect"] < params.square else "box"
    elif f["solidity"] < params.mug_solidity:
        kind = "mug"
    elif f["height"] < params.disc_height:
        kind = "disc"
    elif f["height"] > params.can_height:
        kind = "can"
    else:
        kind = "cylinder"
    return kind, {k: round(v, 4) for k, v in f.items()}


__all__ = ["ArmView", "KindParams", "Look", "SenseParams", "Sighting", "arm_offset", "arm_view",
           "bearing_side", "head_regions", "kind_from_above", "look_for", "narrow_side",
           "search", "sight_depth", "sight_mono", "top_view_features", "world_points"]
