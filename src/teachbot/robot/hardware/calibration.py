"""OpenCV chessboard calibration of a camera, stored as JSON and turned into the
intrinsics the geometry step uses (the focal length of seed 001 eq. 24-25).

Print a chessboard, hold it in 10-20 poses in front of the camera, save the
frames, then ``calibrate_chessboard(frames)`` and ``save_calibration``; give the
file as ``[camera] calibration``.
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterable
from dataclasses import asdict, dataclass
from pathlib import Path

import cv2
import numpy as np

from teachbot.io_atomic import atomic_write
from teachbot.robot.base import CameraIntrinsics


@dataclass(frozen=True)
class Calibration:
    """A calibrated pinhole camera.

    Attributes
    ----------
    fx, fy, cx, cy : float
        Pixels, at ``width`` x ``height``.
    width, height : int
    distortion : tuple of float
        OpenCV's ``(k1, k2, p1, p2, k3)``.
    rms : float
        Reprojection error of the fit, pixels.
    views : int
        Chessboard views the fit used.
    """

    fx: float
    fy: float
    cx: float
    cy: float
    width: int
    height: int
    distortion: tuple[float, ...] = (0.0, 0.0, 0.0, 0.0, 0.0)
    rms: float = 0.0
    views: int = 0

    def intrinsics(self, width: int | None = None, height: int | None = None) -> CameraIntrinsics:
        """The intrinsics scaled to a frame of ``width`` x ``height`` (default: as calibrated)."""
        w = self.width if width is None else int(width)
        h = self.height if height is None else int(height)
        sx, sy = w / self.width, h / self.height
        return CameraIntrinsics(self.fx * sx, self.fy * sy, self.cx * sx, self.cy * sy, w, h)


def intrinsics_from_fov(fov_deg: float, width: int, height: int) -> CameraIntrinsics:
    """Square-pixel intrinsics from a horizontal field of view (no calibration)."""
    if not 0.0 < fov_deg < 180.0:
        raise ValueError(f"fov_deg must be in (0, 180), got {fov_deg}")
    f = 0.5 * width / math.tan(math.radians(fov_deg) / 2.0)
    return CameraIntrinsics(f, f, (width - 1) / 2.0, (height - 1) / 2.0, int(width), int(height))


def find_corners(rgb: np.ndarray, pattern: tuple[int, int]) -> np.ndarray | None:
    """Sub-pixel inner corners of a ``pattern`` (columns, rows) chessboard, or None."""
    grey = cv2.cvtColor(rgb, cv2.COLOR_RGB2GRAY) if rgb.ndim == 3 else rgb
    found, corners = cv2.findChessboardCorners(grey, pattern)
    if not found:
        return None
    criteria = (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 30, 1e-3)
    return cv2.cornerSubPix(grey, corners, (5, 5), (-1, -1), criteria)


def calibrate_chessboard(
    frames: Iterable[np.ndarray], *, pattern: tuple[int, int] = (9, 6), square: float = 0.025,
    min_views: int = 3,
) -> Calibration:
    """Calibrate from frames showing a chessboard of ``pattern`` inner corners.

    Raises
    ------
    ValueError
        When fewer than ``min_views`` frames show the whole board, or frames differ in size.
    """
    cols, rows = pattern
    board = np.zeros((cols * rows, 3), np.float32)
    board[:, :2] = np.mgrid[0:cols, 0:rows].T.reshape(-1, 2) * square
    object_points, image_points, size = [], [], None
    for rgb in frames:
        h, w = rgb.shape[:2]
        if size is not None and size != (w, h):
            raise ValueError(f"frames differ in size: {size} and {(w, h)}")
        size = (w, h)
        corners = find_corners(rgb, pattern)
        if corners is not None:
            object_points.append(board)
            image_points.append(corners)
    if len(image_points) < min_views:
        raise ValueError(
            f"the chessboard ({cols}x{rows} inner corners) was found in {len(image_points)} "
            f"frame(s); at least {min_views} are needed: show the whole board, in several poses"
        )
    rms, k, dist, _, _ = cv2.calibrateCamera(object_points, image_points, size, None, None)
    return Calibration(float(k[0, 0]), float(k[1, 1]), float(k[0, 2]), float(k[1, 2]),
                       int(size[0]), int(size[1]), tuple(float(d) for d in dist.ravel()[:5]),
                       float(rms), len(image_points))


def save_calibration(calibration: Calibration, path: str | Path) -> None:
    """Write ``calibration`` as JSON (atomically)."""
    atomic_write(Path(path), json.dumps(asdict(calibration), indent=2))


def load_calibration(path: str | Path) -> Calibration:
    """Read a calibration JSON; ValueError says what is wrong with it."""
    p = Path(path)
    try:
        data = json.loads(p.read_text(encoding="utf-8"))
    except OSError as exc:
        raise ValueError(f"camera calibration {p} cannot be read: {exc}") from exc
    except json.JSONDecodeError as exc:
        raise ValueError(f"camera calibration {p} is not JSON: {exc}") from exc
    try:
        data["distortion"] = tuple(data.get("distortion", ()))
        cal = Calibration(**data)
    except TypeError as exc:
        raise ValueError(f"camera calibration {p} has wrong fields: {exc}") from exc
    if min(cal.fx, cal.fy, cal.width, cal.height) <= 0:
        raise ValueError(f"camera calibration {p}: focal lengths and size must be positive")
    return cal
