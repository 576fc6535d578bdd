"""A camera behind ``cv2.VideoCapture``: a grabber thread that always hands
out the latest frame, reconnects when a device or stream drops, and names the
device in every error.

The source is a device index (``"0"``), a video file (played at its own frame
rate, then ``ended``) or a stream URL (``http://``, ``rtsp://``: reopened when
it stops).
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import cv2
import numpy as np

from teachbot.robot.hardware.settings import CameraSettings

#: How long a stream read may block before it counts as dropped (ms).
_STREAM_TIMEOUT_MS = 3000


class CameraError(RuntimeError):
    """A camera that cannot be opened or gives no frame; the message names the device."""


@dataclass(frozen=True)
class CameraFrame:
    """The latest frame: RGB ``uint8 (H, W, 3)``, its number since start and when
    it arrived (``time.monotonic`` seconds)."""

    rgb: np.ndarray
    seq: int
    stamp: float


def source_kind(device: str) -> str:
    """``"index"``, ``"url"`` or ``"file"`` for a device string.

    Raises
    ------
    CameraError
        For an empty string or a file that does not exist.
    """
    text = str(device).strip()
    if not text:
        raise CameraError("camera device is empty; give an index (0), a video file or a URL")
    if text.isdigit():
        return "index"
    if "://" in text:
        return "url"
    if not Path(text).is_file():
        raise CameraError(
            f"camera {text!r}: no such video file (a camera is an index like 0, "
            "a stream is a URL like http://host/stream.mjpg)"
        )
    return "file"


def open_capture(device: str, settings: CameraSettings) -> Any:
    """Open ``device`` with the resolution and rate of ``settings`` (None when it
    cannot be opened)."""
    kind = source_kind(device)
    if kind == "index":
        cap = cv2.VideoCapture(int(device))
    elif kind == "url":
        params = [cv2.CAP_PROP_OPEN_TIMEOUT_MSEC, _STREAM_TIMEOUT_MS,
                  cv2.CAP_PROP_READ_TIMEOUT_MSEC, _STREAM_TIMEOUT_MS]
        cap = cv2.VideoCapture(device, cv2.CAP_FFMPEG, params)
    else:
        cap = cv2.VideoCapture(device)
    if not cap.isOpened():
        cap.release()
        return None
    if kind == "index":
        if settings.width > 0 and settings.height > 0:
            cap.set(cv2.CAP_PROP_FRAME_WIDTH, settings.width)
            cap.set(cv2.CAP_PROP_FRAME_HEIGHT, settings.height)
        if settings.fps > 0:
            cap.set(cv2.CAP_PROP_FPS, settings.fps)
        cap.set(cv2.CAP_PROP_BUFFERSIZE, 1)  # we want the newest frame, not a queue
    return cap


class Camera:
    """A grabber thread over one capture source.

    Parameters
    ----------
    settings : CameraSettings
    opener : callable, optional
        ``(device, settings) -> capture or None``; a seam for tests of the
        reconnection logic (default :func:`open_capture`).

    Attributes
    ----------
    status : str
        ``"live"``, ``"reconnecting"``, ``"ended"`` (a file played out) or ``"closed"``.
    reconnects : int
        Times the source was reopened after a drop.
    """

    def __init__(
        self,
        settings: CameraSettings | None = None,
        *,
        opener: Callable[[str, CameraSettings], Any] | None = None,
    ) -> None:
        self.settings = settings or CameraSettings()
        self.device = str(self.settings.device).strip()
        self.kind = source_kind(self.device)
        self._open = opener or open_capture
        self._lock = threading.Lock()
        self._new = threading.Condition(self._lock)
        self._latest: CameraFrame | None = None
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self._cap: Any = None
        self.status = "closed"
        self.reconnects = 0
        self.frame_rate = 0.0

    def start(self) -> Camera:
        """Open the source and start grabbing.

        Raises
        ------
        CameraError
            When the source cannot be opened (the message names it).
        """
        cap = self._open(self.device, self.settings)
        if cap is None:
            hint = {"index": "is a camera plugged in, and is it free (not used by "
                             "another program)? try another index",
                    "url": "is the stream running and the URL right?",
                    "file": "is it a video OpenCV can read (mp4, avi, mjpg)?"}[self.kind]
            raise CameraError(f"camera {self.device!r} cannot be opened: {hint}")
        self._cap = cap
        fps = float(cap.get(cv2.CAP_PROP_FPS) or 0.0)
        self.frame_rate = fps if 0.0 < fps < 1000.0 else float(self.settings.fps or 30.0)
        self.status = "live"
        self._thread = threading.Thread(target=self._run, name=f"camera-{self.device}",
                                        daemon=True)
        self._thread.start()
        return self

    def _run(self) -> None:
        period = 1.0 / self.frame_rate if self.kind == "file" else 0.0
        seq = 0
        next_due = time.monotonic()
        while not self._stop.is_set():
            ok, bgr = self._cap.read() if self._cap is not None else (False, None)
            if ok and bgr is not None and bgr.ndim == 3:
                seq += 1
                frame = CameraFrame(cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB), seq, time.monotonic())
                with self._new:
                    self._latest = frame
                    self.status = "live"
                    self._new.notify_all()
                if period:  # a file plays at its own rate, like a camera would
                    next_due += period
                    self._stop.wait(max(0.0, next_due - time.monotonic()))
                continue
            if self.kind == "file":
                self.status = "ended"
                return
            self._reconnect()

    def _reconnect(self) -> None:
        self.status = "reconnecting"
        if self._cap is not None:
            self._cap.release()
            self._cap = None
        while not self._stop.wait(self.settings.reconnect_s):
            cap = self._open(self.device, self.settings)
            if cap is not None:
                self._cap = cap
                self.reconnects += 1
                return

    def latest(self, *, timeout: float = 2.0) -> CameraFrame:
        """The newest frame, waiting up to ``timeout`` s for the first.

        Raises
        ------
        CameraError
            When no frame came at all (the message names the device and its status).
        """
        with self._new:
            if self._latest is None:
                self._new.wait_for(lambda: self._latest is not None, timeout=timeout)
            if self._latest is None:
                raise CameraError(
                    f"camera {self.device!r} gave no frame in {timeout:g} s (status {self.status})"
                )
            return self._latest

    def age(self) -> float:
        """Seconds since the newest frame arrived (inf before the first)."""
        with self._lock:
            return float("inf") if self._latest is None else time.monotonic() - self._latest.stamp

    def close(self) -> None:
        """Stop the thread and release the device (safe to call twice)."""
        self._stop.set()
        if self._thread is not None:
            self._thread.join(timeout=5.0)
            self._thread = None
        if self._cap is not None:
            self._cap.release()
            self._cap = None
        self.status = "closed"

    def __enter__(self) -> Camera:
        return self.start() if self._thread is None else self

    def __exit__(self, *exc: object) -> None:
        self.close()
