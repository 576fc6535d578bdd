"""Learning objects from the robot's own camera (seed 002's way of getting training data).

Teaching "this is my mug" makes the robot take several views of the object
with its wrist ("arm") camera: it finds the object in 3-D with the head
camera's depth, drives until the object is within the arm's reach, points the
arm camera at it from several elevations and distances, cuts the object out
of each view with the depth image (the points above the floor near the
object: black, white and grey objects included, the robot's own fingers left
out), drives back to where it was and trains the hybrid ensemble with the
views. Each view keeps the object's depth points (a
:class:`~teachbot.learning.shape3d.DepthRoi`), so the ensemble sees its 3-D
shape (height, flat or round top, a handle) besides colour, pixel pattern and
silhouette. Recognising takes a few new views the same way and lets the ensemble
decide, with a calibrated "unknown" (:mod:`teachbot.learning.novelty`) and
the colour the person taught as a soft prior, never an override.

Only the :class:`~teachbot.robot.base.Robot` interface is used (frames,
joint targets, wheels, odometry, wait); ground truth never enters here.

:class:`CameraAppearance` is the :class:`~teachbot.dialogue.ports.AppearancePort`
for the dialogue; :func:`take_views` is the view-taking skill alone.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import cv2
import numpy as np

from teachbot.control.kinematics import inverse_kinematics
from teachbot.dialogue.ports import SeenObject
from teachbot.learning.ensemble import UNKNOWN, HybridEnsemble, seed_learners
from teachbot.learning.novelty import NoveltyParams
from teachbot.learning.shape3d import DepthRoi
from teachbot.robot.base import Frame, Robot
from teachbot.types import RoiPic

#: Distance along the tool axis from the arm camera to the grasp point
#: (robot.xml: camera 0.063 m and grasp 0.105 m from the wrist pitch axis).
CAMERA_TO_GRASP = 0.042


@dataclass(frozen=True)
class ViewParams:
    """How the robot takes views of an object with its arm camera.

    Attributes
    ----------
    elevations_deg : tuple of float
        Elevations of the camera's line of sight (negative: looking down).
    distances : tuple of float
        Camera-to-object distances, metres; every elevation is tried at
        every distance, in order, until ``n_views`` views are taken.
    n_views : int
        Views to take when teaching.
    n_recognise : int
        Views to take when recognising (their votes are pooled).
    recognise_elevations_deg, recognise_distances : tuple of float
        Viewpoints for recognising (other than the teaching ones, so the
        ensemble is asked about views it was not trained on).
    stand_off : float
        Object distance from the arm's yaw axis the base drives to.
    reach_slack : float
        No drive when the object is already within this of ``stand_off``.
    drive_speed, turn_speed : float
        Base speeds, m/s and rad/s.
    move_seconds, settle_seconds : float
        Time for one arm move and the wait before a picture.
    min_height : float
        Points at least this high above the floor belong to objects, metres.
    min_depth : float
        Nearer points are the robot's own gripper, metres.
    object_radius : float
        Points further than this (horizontally) from the object's centre
        estimate are other things, metres.
    min_pixels : int
        A view with fewer object pixels is dropped.
    margin : int
        Pixels of background kept around the object in the crop.
    metres_per_pixel : float or None
        Every crop is resampled to this scale at the object's depth, so a
        crop's size in pixels is the object's size (the ensemble's
        ``silhouette`` feature uses it); None keeps the camera's pixels.
    """

    elevations_deg: tuple[float, ...] = (-88.0, -70.0, -55.0, -42.0)
    distances: tuple[float, ...] = (0.17, 0.23)
    n_views: int = 8
    n_recognise: int = 3
    recognise_elevations_deg: tuple[float, ...] = (-78.0, -62.0, -48.0)
    recognise_distances: tuple[float, ...] = (0.20,)
    stand_off: float = 0.24
    reach_slack: float = 0.04
    drive_speed: float = 0.25
    turn_speed: float = 1.2
    move_seconds: float = 0.6
    settle_seconds: float = 0.25
    min_height: float = 0.004
    min_depth: float = 0.075
    object_radius: float = 0.075
    min_pixels: int = 60
    margin: int = 2
    metres_per_pixel: float | None = 0.0025

    def __post_init__(self) -> None:
        if self.n_views < 1 or self.n_recognise < 1:
            raise ValueError(f"n_views and n_recognise must be >= 1, got {self.n_views}, "
                             f"{self.n_recognise}")
        for name in ("elevations_deg", "recognise_elevations_deg"):
            values = getattr(self, name)
            if not values or not all(-90.0 <= e < 0.0 for e in values):
                raise ValueError(f"{name} must be non-empty, each in [-90, 0), got {values}")
        for name in ("distances", "recognise_distances"):
            values = getattr(self, name)
            if not values or not all(0.08 <= d <= 0.5 for d in values):
                raise ValueError(f"{name} must be non-empty, each in [0.08, 0.5] m, got {values}")


@dataclass
class ViewSet:
    """What one view-taking run gave.

    Attributes
    ----------
    rois : list of RoiPic
        The object cut out of each usable view.
    centre : ndarray (3,) or None
        The object's centre estimate, world frame.
    ok : bool
        At least one view was taken.
    cause : str or None
        Why not, when ``ok`` is False (``"not_found"``, ``"unreachable"``,
        ``"no_views"``).
    frames : int
        Arm pictures taken (usable or not).
    """

    rois: list[RoiPic] = field(default_factory=list)
    centre: np.ndarray | None = None
    ok: bool = False
    cause: str | None = None
    frames: int = 0


# ---------------------------------------------------------------------------
# Seeing the object in 3-D


def world_points(frame: Frame) -> tuple[np.ndarray, np.ndarray]:
    """``(points (H, W, 3) world frame, valid (H, W))`` of a frame with depth."""
    if frame.depth is None:
        raise ValueError(f"frame of camera {frame.camera!r} has no depth; take it with depth=True")
    k = frame.intrinsics
    h, w = frame.depth.shape
    u, v = np.meshgrid(np.arange(w, dtype=np.float64), np.arange(h, dtype=np.float64))
    z = frame.depth.astype(np.float64)
    valid = np.isfinite(z) & (z > 0)
    z = np.where(valid, z, 0.0)
    cam = np.stack([(u - k.cx) * z / k.fx, (v - k.cy) * z / k.fy, z], axis=-1)
    pts = cam @ frame.pose[:3, :3].T + frame.pose[:3, 3]
    return pts, valid


def object_mask(
    frame: Frame,
    *,
    near: np.ndarray | None = None,
    pixel: tuple[float, float] | None = None,
    params: ViewParams | None = None,
) -> np.ndarray | None:
    """The object's pixels in a frame with depth: one connected blob above the floor.

    Parameters
    ----------
    near : ndarray (3,), optional
        World centre estimate; points further than ``object_radius`` from it
        (horizontally) are dropped and the blob nearest to it is kept.
    pixel : (u, v), optional
        Without ``near``: the blob containing or nearest this pixel is kept.

    Returns
    -------
    Boolean mask (H, W), or None when nothing qualifies.
    """
    params = params or ViewParams()
    pts, valid = world_points(frame)
    mask = valid & (pts[..., 2] > params.min_height) & (frame.depth > params.min_depth)
    if near is not None:
        d = np.hypot(pts[..., 0] - near[0], pts[..., 1] - near[1])
        mask &= d < params.object_radius
    if mask.sum() < params.min_pixels:
        return None
    n, labels, stats, centroids = cv2.connectedComponentsWithStats(mask.astype(np.uint8), 8)
    blobs = [i for i in range(1, n) if stats[i, cv2.CC_STAT_AREA] >= params.min_pixels]
    if not blobs:
        return None
    if near is not None:
        def score(i: int) -> float:
            sel = labels == i
            c = np.median(pts[sel], axis=0)
            return float(np.hypot(c[0] - near[0], c[1] - near[1]))
    elif pixel is not None:
        u, v = round(pixel[0]), round(pixel[1])
        h, w = mask.shape
        if 0 <= v < h and 0 <= u < w and labels[v, u] > 0 and labels[v, u] in blobs:
            return labels == labels[v, u]

        def score(i: int) -> float:
            return float(np.hypot(*(centroids[i] - np.array(pixel))))
    else:
        def score(i: int) -> float:
            return -float(stats[i, cv2.CC_STAT_AREA])
    best = min(blobs, key=score)
    return labels == best


def object_centre(frame: Frame, mask: np.ndarray) -> np.ndarray:
    """World centre estimate of the object under ``mask``: the median of its
    points horizontally, half its highest point vertically (it rests on the floor)."""
    pts, valid = world_points(frame)
    sel = pts[mask & valid]
    top = float(np.percentile(sel[:, 2], 95))
    return np.array([float(np.median(sel[:, 0])), float(np.median(sel[:, 1])), top / 2])


#: At most this many of an object's depth points are kept per view (evenly spaced).
MAX_POINTS = 3000


def object_points(frame: Frame, mask: np.ndarray, max_points: int = MAX_POINTS) -> np.ndarray:
    """The world points ``(n, 3)`` (float32, floor at z = 0) under ``mask``, at most
    ``max_points`` of them, evenly spaced in image order (deterministic)."""
    pts, valid = world_points(frame)
    sel = pts[mask & valid]
    if sel.shape[0] > max_points:
        sel = sel[np.linspace(0, sel.shape[0] - 1, max_points).round().astype(int)]
    return sel.astype(np.float32)


def crop(frame: Frame, mask: np.ndarray, margin: int = 2,
         metres_per_pixel: float | None = None) -> RoiPic:
    """The RoiPic (RGB crop and mask) of the mask's bounding box plus ``margin``,
    resampled to ``metres_per_pixel`` at the object's median depth when given.

    A frame with depth gives a :class:`~teachbot.learning.shape3d.DepthRoi`:
    the same crop plus the object's world points (:func:`object_points`), for
    the ensemble's 3-D shape feature."""
    ys, xs = np.nonzero(mask)
    h, w = mask.shape
    y0, y1 = max(int(ys.min()) - margin, 0), min(int(ys.max()) + margin + 1, h)
    x0, x1 = max(int(xs.min()) - margin, 0), min(int(xs.max()) + margin + 1, w)
    image, sub = frame.rgb[y0:y1, x0:x1].copy(), mask[y0:y1, x0:x1].copy()
    if metres_per_pixel is not None and frame.depth is not None:
        depth = float(np.median(frame.depth[mask]))
        scale = depth / frame.intrinsics.fx / metres_per_pixel  # new pixels per old pixel
        size = (max(round(sub.shape[1] * scale), 1), max(round(sub.shape[0] * scale), 1))
        image = cv2.resize(image, size, interpolation=cv2.INTER_AREA if scale < 1
                           else cv2.INTER_LINEAR)
        sub = cv2.resize(sub.astype(np.uint8), size, interpolation=cv2.INTER_NEAREST) > 0
        if not sub.any():
            sub[sub.shape[0] // 2, sub.shape[1] // 2] = True
    if frame.depth is not None:
        return DepthRoi(image=image, mask=sub, points=object_points(frame, mask))
    return RoiPic(image=image, mask=sub)


def locate(robot: Robot, obj: SeenObject, *, params: ViewParams | None = None
           ) -> np.ndarray | None:
    """World centre of the object the head camera sees at ``obj.position`` (None if none)."""
    frame = robot.frame("scene", depth=True)
    k = frame.intrinsics
    pixel = (obj.position[0] * k.width, obj.position[1] * k.height)
    mask = object_mask(frame, pixel=pixel, params=params)
    return None if mask is None else object_centre(frame, mask)


# ---------------------------------------------------------------------------
# Moving


def _to_base(robot: Robot, p_world: np.ndarray) -> np.ndarray:
    return (robot.base_from_world() @ np.r_[p_world[:3], 1.0])[:3]


def _move_joints(robot: Robot, target: dict[str, float], seconds: float,
                 tick: float = 0.02) -> None:
    """Interpolate the servo set points (cosine profile) so the arm moves smoothly."""
    start = robot.joint_targets()
    n = max(1, round(seconds / tick))
    for i in range(1, n + 1):
        s = 0.5 - 0.5 * math.cos(math.pi * i / n)
        robot.set_joint_targets({j: start[j] + s * (target[j] - start[j]) for j in target})
        robot.wait(tick)


def turn_by(robot: Robot, angle: float, speed: float) -> None:
    """Turn the base by ``angle`` radians at ``speed`` rad/s (closed on the base's yaw)."""
    yaw0 = robot.base_pose()[2]
    t_end = robot.time + abs(angle) / speed * 3 + 1.0
    while robot.time < t_end:
        left = math.remainder(yaw0 + angle - robot.base_pose()[2], 2 * math.pi)
        if abs(left) < 0.01:
            break
        robot.drive(0.0, float(np.clip(3.0 * left, -speed, speed)))
        robot.wait(0.02)
    robot.stop()


def drive_by(robot: Robot, distance: float, speed: float) -> None:
    """Drive the base ``distance`` metres (negative: back) at ``speed`` m/s."""
    x0, y0, _ = robot.base_pose()
    t_end = robot.time + abs(distance) / speed * 3 + 1.0
    sign = 1.0 if distance >= 0 else -1.0
    while robot.time < t_end:
        x, y, _ = robot.base_pose()
        left = abs(distance) - math.hypot(x - x0, y - y0)
        if left < 0.004:
            break
        robot.drive(sign * float(np.clip(3.0 * left, 0.03, speed)), 0.0)
        robot.wait(0.02)
    robot.stop()


@dataclass
class _Approach:
    turn: float = 0.0
    forward: float = 0.0


def _approach(robot: Robot, centre_world: np.ndarray, params: ViewParams) -> _Approach:
    """Turn to face the object and drive until it is ``stand_off`` from the arm's yaw axis."""
    g = robot.geometry
    p = _to_base(robot, centre_world)
    bearing = math.atan2(p[1] - g.mount[1], p[0] - g.mount[0])
    radial = math.hypot(p[0] - g.mount[0], p[1] - g.mount[1])
    move = _Approach()
    if abs(bearing) > math.radians(25) or abs(radial - params.stand_off) > params.reach_slack:
        move.turn = math.atan2(p[1], p[0])
        turn_by(robot, move.turn, params.turn_speed)
        p = _to_base(robot, centre_world)
        move.forward = math.hypot(p[0], p[1]) - g.mount[0] - params.stand_off
        drive_by(robot, move.forward, params.drive_speed)
        robot.wait(0.1)
    return move


def _go_back(robot: Robot, move: _Approach, params: ViewParams) -> None:
    if move.forward:
        drive_by(robot, -move.forward, params.drive_speed)
    if move.turn:
        turn_by(robot, -move.turn, params.turn_speed)
    robot.wait(0.1)


def view_pose(robot: Robot, centre_base: np.ndarray, elevation: float, distance: float
              ) -> dict[str, float]:
    """Joint angles putting the arm camera ``distance`` from ``centre_base`` (base
    frame), looking at it along a line of sight of ``elevation`` radians.

    The camera looks along the gripper, whose axis lies in the arm's vertical
    plane through the yaw axis, so the line of sight points away from the
    robot. ValueError when no such pose is within reach and limits.
    """
    g = robot.geometry
    h = np.array([centre_base[0] - g.mount[0], centre_base[1] - g.mount[1], 0.0])
    norm = float(np.linalg.norm(h))
    if norm < 1e-3:
        raise ValueError("object is on the arm's yaw axis")
    h /= norm
    t = math.cos(elevation) * h + np.array([0.0, 0.0, math.sin(elevation)])
    grasp = np.asarray(centre_base, dtype=float) - (distance - CAMERA_TO_GRASP) * t
    return inverse_kinematics(grasp, g, tool_pitch=elevation)


def _touches_border(mask: np.ndarray) -> bool:
    return bool(mask[0].any() or mask[-1].any() or mask[:, 0].any() or mask[:, -1].any())


def _viewpoints(elevations: Sequence[float], distances: Sequence[float]
                ) -> list[tuple[float, float]]:
    return [(math.radians(e), d) for d in distances for e in elevations]


def take_views(
    robot: Robot,
    centre_world: np.ndarray,
    *,
    params: ViewParams | None = None,
    recognise: bool = False,
) -> ViewSet:
    """Look at the object at ``centre_world`` with the arm camera from several viewpoints.

    The base drives within reach if needed (on the approach bearing with the
    most clearance to the other objects the head camera sees) and comes back
    the same way; the arm goes back to its rest pose; viewpoints whose move
    would touch another object are dropped. ``recognise`` takes the
    recognition viewpoints (fewer, other than the teaching ones). The motion
    lives in :func:`teachbot.agent.skills.views.take_views`.
    """
    from teachbot.agent.skills.views import take_views as take_views_clear

    return take_views_clear(robot, centre_world, params=params, recognise=recognise)


# ---------------------------------------------------------------------------
# The appearance port

#: The calibrated "unknown" of the camera ensemble, tuned on evaluation seeds
#: 0-39 (``teachbot evaluate recognition --first 0 --seeds 40``) and checked on
#: 1000-1029: every feature type must find the view near the label's own views
#: (``combine="max"``). The 3-D shape from the depth points (``shape3d``,
#: :mod:`teachbot.learning.shape3d`) carries the "unknown" for objects of the
#: taught colour: 1.6 times its leave-one-out radius (taught views scored at most
#: 0.8 on seeds 1000-1029, untaught ones at least 1.7); colour & texture, at 8
#: times, refuses other colours (they score 29 and more). TinyPic (12 times) and
#: the silhouette (3 times) vary most with the viewpoint and are only backstops
#: (before the 3-D feature they had to carry the unknown and refused taught
#: spheres and prisms). Spreads and radii have floors (one pixel of silhouette
#: size is about 0.03 in its log units, 3-D lengths and shares about the same),
#: so an object whose taught views were all alike is not held to its own
#: quantisation.
CAMERA_NOVELTY = NoveltyParams(
    combine="max",
    margin=1.0,
    weights=(("colour_texture", 1.0), ("tiny_pic", 1.0), ("silhouette", 1.0),
             ("shape3d", 1.0)),
    margins=(("colour_texture", 8.0), ("tiny_pic", 12.0), ("silhouette", 3.0),
             ("shape3d", 1.6)),
    min_spread=(("colour_texture", 0.01), ("tiny_pic", 0.02), ("silhouette", 0.03),
                ("shape3d", 0.03)),
    min_radius=0.6,
)
#: Vote weights g of the camera ensemble's learner types (seed 002 eq. 1): on the
#: tuning seeds the silhouette learners told the same-colour pairs apart in 40/40
#: cases, TinyPic 37/40, colour & texture 30/40 and the ORB keypoint hash 22/40
#: (left out); the 3-D shape learners weigh as much as the silhouette's.
CAMERA_WEIGHTS = {"colour_texture": 0.5, "tiny_pic": 1.0, "silhouette": 2.0, "shape3d": 2.0}


#: Feature types left out when the views have no depth points.
NO_DEPTH = ("shape3d",)


def camera_ensemble() -> HybridEnsemble:
    """The hybrid ensemble for views from the robot's own camera: the seed's
    colour & texture and TinyPic learners plus three silhouette and three 3-D
    shape learners, with :data:`CAMERA_WEIGHTS` and the calibrated "unknown"
    :data:`CAMERA_NOVELTY`."""
    learners = seed_learners(keypoint=0, silhouette=3, shape3d=3, weights=CAMERA_WEIGHTS)
    return HybridEnsemble(learners, novelty=CAMERA_NOVELTY)


@dataclass(frozen=True)
class RecognitionParams:
    """Parameters of :class:`CameraAppearance`.

    Attributes
    ----------
    views : ViewParams
        How views are taken.
    colour_prior : float
        Prior weight of a label never taught with the object's colour (1: no
        prior); the ensemble's vote is multiplied by it, so colour can tip a
        close vote but never overrule a clear one or the "unknown".
    """

    views: ViewParams = field(default_factory=ViewParams)
    colour_prior: float = 0.5

    def __post_init__(self) -> None:
        if not 0.0 <= self.colour_prior <= 1.0:
            raise ValueError(f"colour_prior must be in [0, 1], got {self.colour_prior}")


class CameraAppearance:
    """An :class:`~teachbot.dialogue.ports.AppearancePort` that learns from the
    robot's own camera views and decides with a calibrated "unknown".

    ``learn`` takes :attr:`RecognitionParams.views` views of the object with
    the arm camera (:func:`take_views`) and trains the ensemble on them;
    ``recognise`` takes a few new views and returns ``(label, confidence)``, or
    None when the object is none of the taught ones (or nothing is taught).
    Without a robot (a still image) the perception's RoiPic of the object is
    the one view.

    Parameters
    ----------
    perception : RegionPerception, optional
        Its ``regions`` give the fallback view (``obj.features[0]`` indexes them).
    colours_of : callable, optional
        ``label -> colours`` remembered for the label (the knowledge store);
        the colours the object had when taught here are added.
    path : path, optional
        The appearance file (:func:`teachbot.knowledge.appearance.appearance_path`);
        None keeps the memory in this process.
    robot : Robot, optional
        The body whose cameras and arm take the views.
    params : RecognitionParams, optional
    ensemble_factory : callable
        Builds the empty ensemble (:func:`camera_ensemble`).
    """

    #: Its None means "not one of the taught objects", decided by the ensemble.
    decides_unknown = True

    def __init__(
        self,
        perception: object | None = None,
        *,
        colours_of: Callable[[str], set[str | None]] | None = None,
        path: str | Path | None = None,
        robot: Robot | None = None,
        params: RecognitionParams | None = None,
        ensemble_factory: Callable[[], HybridEnsemble] = camera_ensemble,
    ) -> None:
        self.perception = perception
        self.colours_of = colours_of
        self.robot = robot
        self.params = params or RecognitionParams()
        self.load_error: str | None = None
        self.memory = None
        self.ensemble = ensemble_factory()
        self._taught_colours: dict[str, set[str | None]] = {}
        self._cache: dict[tuple, tuple[str, float] | None] = {}
        self._lessons = 0
        self.last_views: ViewSet | None = None
        if path is not None:
            from teachbot.knowledge.appearance import AppearanceMemory

            try:
                self.memory = AppearanceMemory(path, ensemble_factory=ensemble_factory)
                self.ensemble = self.memory.ensemble
            except ValueError as exc:  # a damaged file: keep it, learn in memory only
                self.load_error = str(exc)
        if self.ensemble.novelty_params is None:
            # a file from before the calibrated "unknown": calibrate on what it stores
            stored = set(self.ensemble.memory) or set(self.ensemble.feature_names)
            weights = tuple(p for p in CAMERA_NOVELTY.weights if p[0] in stored)
            if weights:
                self.ensemble.set_novelty(NoveltyParams(
                    combine=CAMERA_NOVELTY.combine, margin=CAMERA_NOVELTY.margin,
                    weights=weights, margins=CAMERA_NOVELTY.margins))

    @property
    def labels(self) -> list[str]:
        """The objects taught so far."""
        return [str(c) for c in self.ensemble.classes_]

    def _region_view(self, obj: SeenObject) -> list[RoiPic]:
        regions = getattr(self.perception, "regions", None)
        if not obj.features or not regions:
            return []
        index = obj.features[0]
        if isinstance(index, int) and 0 <= index < len(regions):
            return [regions[index].roi]
        return []

    def views_of(self, obj: SeenObject, *, recognise: bool = False) -> list[RoiPic]:
        """Views of ``obj``: the arm camera's when there is a robot, else the perception's."""
        if self.robot is not None:
            centre = locate(self.robot, obj, params=self.params.views)
            if centre is not None:
                self.last_views = take_views(self.robot, centre, params=self.params.views,
                                             recognise=recognise)
                if self.last_views.rois:
                    return self.last_views.rois
        return self._region_view(obj)

    def learn(self, obj: SeenObject, label: str) -> str | None:
        """Take views of ``obj``, teach them as ``label`` and save; the reference
        ``camera:<label>:<views of label>``, or None when no view could be taken."""
        rois = self.views_of(obj)
        if not rois:
            return None
        return self.learn_views(rois, label, colour=obj.colour)

    def learn_views(self, rois: Sequence[RoiPic], label: str, *, colour: str | None = None
                    ) -> str:
        """Teach views already taken as ``label`` (taught with ``colour``) and save;
        the reference ``camera:<label>:<views of label>``."""
        if self.memory is not None:
            self.memory.learn(list(rois), label)
        else:
            self.ensemble.add_object(list(rois), label)
        self._taught_colours.setdefault(label, set()).add(colour)
        self._lessons += 1
        self._cache.clear()
        return f"camera:{label}:{int((self.ensemble.labels == label).sum())}"

    def recognise_views(self, rois: Sequence[RoiPic], *, colour: str | None = None
                        ) -> tuple[str, float] | None:
        """``(label, confidence)`` of views already taken of one object of ``colour``,
        or None: unknown, or nothing taught."""
        if self.ensemble.labels.size == 0 or not rois:
            return None
        # a view without depth (the perception's region) has no 3-D shape to compare
        skip = () if any(getattr(r, "points", None) is not None for r in rois) else NO_DEPTH
        label, conf = self.ensemble.classify_views(list(rois), prior=self._prior(colour),
                                                   skip_features=skip)
        return None if label == UNKNOWN else (label, conf)

    def _prior(self, colour: str | None) -> dict[str, float] | None:
        if colour is None or self.params.colour_prior >= 1.0:
            return None
        prior = {}
        for label in self.labels:
            colours = set(self._taught_colours.get(label, set()))
            if self.colours_of is not None:
                colours |= set(self.colours_of(label))
            colours.discard(None)
            prior[label] = 1.0 if not colours or colour in colours else self.params.colour_prior
        return prior

    def _key(self, obj: SeenObject) -> tuple:
        pose = () if self.robot is None else tuple(round(v, 2) for v in self.robot.base_pose())
        return (obj.id, round(obj.position[0], 2), round(obj.position[1], 2), pose,
                self._lessons)

    def recognise(self, obj: SeenObject) -> tuple[str, float] | None:
        """``(label, confidence)`` of ``obj``, or None: unknown, no view, or nothing taught.

        Answers are remembered per object, robot pose and lesson count (the
        dialogue asks several times in one turn; each look moves the arm)."""
        if self.ensemble.labels.size == 0:
            return None
        key = self._key(obj)
        if key not in self._cache:
            rois = self.views_of(obj, recognise=True)
            # the look moved the arm, not the base: the key before the look still holds
            self._cache[key] = self.recognise_views(rois, colour=obj.colour)
        return self._cache[key]


def camera_appearance_for(
    perception: object,
    store: object,
    db_url: str,
    *,
    robot: Robot | None = None,
    params: RecognitionParams | None = None,
) -> CameraAppearance:
    """The successor of ``controller._ensemble_for``: a :class:`CameraAppearance`
    saved beside a SQLite database (kept in memory for other databases), with
    the colours each label was taught with from the knowledge store.

    Parameters
    ----------
    perception : RegionPerception
    store : KnowledgeStore
        Its ``objects(type=label, include_subtypes=False)`` give the colours.
    db_url : str
    robot : Robot, optional
        The simulated (or real) robot whose arm camera takes the views; None
        for a still image (the perception's RoiPic is the one view).
    """
    from teachbot.knowledge.appearance import appearance_path

    path: Path | None
    try:
        path = appearance_path(db_url)
    except ValueError:  # in-memory or server database: keep the memory in this process
        path = None

    def colours_of(label: str) -> set[str | None]:
        return {o.colour for o in store.objects(type=label, include_subtypes=False)}

    return CameraAppearance(perception, colours_of=colours_of, path=path, robot=robot,
                            params=params)
