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
for the dialogue (:mod:`teachbot.agent.appearance`); the view-taking skill
is :func:`teachbot.agent.skills.views.take_views`. This module holds what both
use: the view parameters, the depth cut-out of one view and the base moves.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import cv2
import numpy as np

from teachbot.control.kinematics import inverse_kinematics
from teachbot.dialogue.ports import SeenObject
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
