"""A live camera as the scene: a person holds objects up to it and teaches,
asks what they are, their colour, or what the robot sees.

``--scene camera`` (the device of the settings, default index 0),
``camera:1`` (another index), ``camera:PATH`` (a video file) and
``camera:URL`` (a stream). Perception runs the same region pipeline as an
image scene on the newest frame; there is no arm, so every motion request is
an honest ``ActionResult(ok=False, cause="no_arm")``.

When the camera drops, the last frame counts for ``stale_s`` seconds; after
that nothing is in view and :attr:`CameraPerception.problem` says why (the
grabber keeps trying to reconnect a device or a stream). A video file that
played out stays on its last frame.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace
from typing import Any

import numpy as np

from teachbot.agent.perception import RegionPerception
from teachbot.dialogue.ports import NoMotion, SeenObject
from teachbot.robot.base import CameraIntrinsics, Frame
from teachbot.robot.hardware.calibration import intrinsics_from_fov, load_calibration
from teachbot.robot.hardware.camera import Camera, CameraError
from teachbot.robot.hardware.settings import CameraSettings

#: The scene names accepted, for error messages.
ACCEPTED = "'camera', 'camera:INDEX', 'camera:PATH' (a video file) or 'camera:URL' (a stream)"


def camera_settings_for(spec: str, settings: Any = None) -> CameraSettings:
    """The camera settings of a ``--scene camera[:SOURCE]`` spec.

    Raises
    ------
    ValueError
        When ``spec`` is not a camera scene (the message lists the accepted forms).
    """
    base = getattr(settings, "camera", None) or CameraSettings()
    text = str(spec).strip()
    head, sep, source = text.partition(":")
    if head != "camera" or (sep and not source.strip()):
        raise ValueError(f"a camera scene is {ACCEPTED}; got {spec!r}")
    return replace(base, device=source.strip()) if sep else base


class CameraPerception(RegionPerception):
    """A :class:`~teachbot.dialogue.ports.PerceptionPort` over a :class:`Camera`.

    Parameters
    ----------
    camera : Camera
        Started.
    min_area_fraction : float
        Smallest object as a share of the frame.
    stale_s : float
        How long the last frame stands for the view after the camera stops.
    intrinsics : CameraIntrinsics, optional
        Calibrated intrinsics (default: from the settings' field of view).
    """

    def __init__(
        self,
        camera: Camera,
        *,
        min_area_fraction: float = 0.002,
        stale_s: float = 2.0,
        intrinsics: CameraIntrinsics | None = None,
    ) -> None:
        super().__init__(self._rgb, min_area_fraction=min_area_fraction,
                         frame_key=self._seq)
        self.camera = camera
        self.stale_s = float(stale_s)
        self._intrinsics = intrinsics
        self.problem: str | None = None

    def _rgb(self) -> np.ndarray:
        return self.camera.latest().rgb

    def _seq(self) -> int:
        try:
            return self.camera.latest(timeout=0.0).seq
        except CameraError:
            return -1

    def current_rgb(self) -> np.ndarray | None:
        """The newest frame (for a web page to show), None when there is none."""
        try:
            return self.camera.latest(timeout=0.5).rgb
        except CameraError:
            return None

    def light_level(self) -> float | None:
        """Mean brightness of the newest frame in [0, 1] (None without a frame), for
        :func:`teachbot.robot.hardware.base_link.lamp_decision` (seed 001 §IV.C)."""
        rgb = self.current_rgb()
        return None if rgb is None else float(rgb.max(axis=2).mean()) / 255.0

    def visible_objects(self) -> list[SeenObject]:
        age = self.camera.age()
        # a video file that played out stays on its last frame, like a still image
        if age > self.stale_s and self.camera.status != "ended":
            self.problem = (
                f"camera {self.camera.device!r} gives no picture "
                f"({self.camera.status}, last frame {age:.1f} s ago)"
                if age != float("inf") else
                f"camera {self.camera.device!r} has given no picture yet ({self.camera.status})"
            )
            self.regions = []
            return []
        self.problem = None
        return super().visible_objects()

    def frame(self) -> Frame:
        """The newest frame as a robot :class:`~teachbot.robot.base.Frame` (no depth,
        camera at the world origin) with the calibrated intrinsics, for geometry."""
        latest = self.camera.latest()
        h, w = latest.rgb.shape[:2]
        k = self._intrinsics
        if k is None or (k.width, k.height) != (w, h):
            k = intrinsics_from_fov(self.camera.settings.fov_deg, w, h) if k is None else \
                CameraIntrinsics(k.fx * w / k.width, k.fy * h / k.height,
                                 k.cx * w / k.width, k.cy * h / k.height, w, h)
        return Frame("scene", latest.rgb, None, k, np.eye(4), latest.stamp)


def open_camera_scene(
    spec: str, settings: Any = None
) -> tuple[CameraPerception, NoMotion, list[Callable[[], None]]]:
    """Open a camera scene: ``(perception, motion, closers)``.

    Parameters
    ----------
    spec : str
        ``camera``, ``camera:INDEX``, ``camera:PATH`` or ``camera:URL``.
    settings : Settings, optional
        Its ``camera`` section (a :class:`CameraSettings`) and ``vision.min_area_fraction``
        are used when present.

    Raises
    ------
    ValueError
        For a spec that is not a camera scene, a camera that cannot be opened
        (the message names the device) or an unreadable calibration file.
    """
    cam_settings = camera_settings_for(spec, settings)
    intrinsics = None
    if cam_settings.calibration:
        intrinsics = load_calibration(cam_settings.calibration).intrinsics()
    try:
        camera = Camera(cam_settings)
    except CameraError as exc:
        raise ValueError(str(exc)) from exc
    try:
        camera.start()
        camera.latest(timeout=5.0)
    except CameraError as exc:
        camera.close()
        raise ValueError(str(exc)) from exc
    vision = getattr(settings, "vision", None)
    min_area = max(0.002, float(getattr(vision, "min_area_fraction", 0.002)))
    perception = CameraPerception(camera, min_area_fraction=min_area, intrinsics=intrinsics,
                                  stale_s=cam_settings.stale_s)
    return perception, NoMotion(), [camera.close]
