"""Geometry: object size from its edge contour, distance from the camera
geometry of seed 001 eq. (24)-(25), and pinhole back-projection.

Camera frame convention (OpenCV): x right, y down, z forward along the
optical axis; pixel ``(u, v)`` with ``u`` to the right and ``v`` down.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import cast

import cv2
import numpy as np

from teachbot.types import RoiPic


@dataclass(frozen=True)
class Intrinsics:
    """Pinhole intrinsics in pixels."""

    fx: float
    fy: float
    cx: float
    cy: float

    @classmethod
    def from_fovy(cls, fovy_deg: float, width: int, height: int) -> Intrinsics:
        """Square pixels, principal point at the image centre, vertical field of view
        ``fovy_deg`` (MuJoCo cameras are specified this way)."""
        if not 0.0 < fovy_deg < 180.0:
            raise ValueError(f"fovy must be in (0, 180) degrees, got {fovy_deg}")
        f = 0.5 * height / math.tan(math.radians(fovy_deg) / 2.0)
        return cls(fx=f, fy=f, cx=(width - 1) / 2.0, cy=(height - 1) / 2.0)


def edge_size(roi: RoiPic, *, high: float = 100.0) -> tuple[int, int]:
    """Width and height in pixels of an object from its Canny edge contour
    (seed 001 §IV.C steps 7-8).

    The crop is smoothed and Canny'd (low threshold 0.4 * high); edge pixels
    of the object (its mask dilated by one pixel, so the outline counts) give
    the extent. Falls back to the mask's extent when no edge is found (a flat
    object on an identical background).
    """
    grey = cv2.cvtColor(roi.image, cv2.COLOR_RGB2GRAY)
    grey = cv2.GaussianBlur(grey, (0, 0), 1.0) if min(grey.shape) >= 3 else grey
    edges = cv2.Canny(grey, 0.4 * high, high) > 0
    near = cv2.dilate(roi.mask.astype(np.uint8), np.ones((3, 3), np.uint8)) > 0
    ys, xs = np.nonzero(edges & near)
    if xs.size == 0:
        ys, xs = np.nonzero(roi.mask)
    if xs.size == 0:
        return 0, 0
    return int(xs.max() - xs.min() + 1), int(ys.max() - ys.min() + 1)


def distance_from_height(*, camera_height: float, object_height: float, tilt_rad: float) -> float:
    """Ground distance to an object by seed 001 eq. (24)-(25).

    ``BC = (H - h) / tan(alpha)``: a camera at height ``H`` looking down at
    angle ``alpha`` below the horizontal sees the top of an object of height
    ``h`` on its optical axis at ground distance ``BC`` (= ``ED``, eq. 25).
    """
    if not 0.0 < tilt_rad < math.pi / 2:
        raise ValueError(f"tilt must be in (0, pi/2) radians, got {tilt_rad}")
    if object_height >= camera_height:
        raise ValueError(
            f"object height {object_height} must be below the camera height {camera_height}"
        )
    return (camera_height - object_height) / math.tan(tilt_rad)


def backproject(u: float, v: float, depth: float, k: Intrinsics) -> np.ndarray:
    """3-D point in the camera frame of pixel ``(u, v)`` seen at ``depth`` along z."""
    if not depth > 0 or not math.isfinite(depth):
        raise ValueError(f"depth must be a positive finite number, got {depth}")
    return np.array([(u - k.cx) * depth / k.fx, (v - k.cy) * depth / k.fy, depth])


def pixel_ray(u: float, v: float, k: Intrinsics) -> np.ndarray:
    """Unit direction, camera frame, of the ray through pixel ``(u, v)``."""
    d = np.array([(u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0])
    return cast(np.ndarray, d / np.linalg.norm(d))


def backproject_to_plane(
    u: float,
    v: float,
    k: Intrinsics,
    *,
    rotation: np.ndarray,
    position: np.ndarray,
    plane_normal: np.ndarray = np.array([0.0, 0.0, 1.0]),  # noqa: B008
    plane_offset: float = 0.0,
) -> np.ndarray:
    """World point where the ray of pixel ``(u, v)`` meets the plane ``n . X = d``.

    Parameters
    ----------
    rotation : (3, 3) array
        Camera-to-world rotation (columns: camera x, y, z axes in world).
    position : (3,) array
        Camera centre in world coordinates.
    plane_normal, plane_offset :
        The plane, world coordinates (default: the floor z = 0; a table top
        at height t is ``plane_offset=t``).

    Raises
    ------
    ValueError
        If the ray is parallel to the plane or the plane is behind the camera.
    """
    ray = np.asarray(rotation, dtype=float) @ pixel_ray(u, v, k)
    n = np.asarray(plane_normal, dtype=float)
    c = np.asarray(position, dtype=float)
    denom = float(n @ ray)
    if abs(denom) < 1e-12:
        raise ValueError("the pixel's ray is parallel to the plane")
    t = (plane_offset - float(n @ c)) / denom
    if t <= 0:
        raise ValueError("the plane is behind the camera along this pixel's ray")
    return cast(np.ndarray, c + t * ray)


def metric_size(pixels: float, depth: float, focal_px: float) -> float:
    """Size in metres of ``pixels`` seen at ``depth`` metres with a focal length in pixels."""
    if focal_px <= 0:
        raise ValueError(f"focal length must be positive, got {focal_px}")
    return pixels * depth / focal_px
