"""The camera node: publishes frames on ``camera/frame`` at ``frame_hz``.

A still image goes out as PNG bytes; the scripted demo scene (no pixels)
goes out as the objects it shows, so the chain camera -> perception is the
same in both. For ``--scene sim`` the camera is fed by the motion node, which
owns the simulator (:class:`SimCamera`, see :mod:`teachbot.nodes.sim`).
"""

from __future__ import annotations

import threading
import time
from typing import Any

from teachbot.config import Settings
from teachbot.nodes.base import NodeOptions
from teachbot.nodes.bus import Bus, NodeUnavailable
from teachbot.nodes.messages import Frame, encode, to_wire


class Camera:
    """Publishes one scene's frames until closed."""

    def __init__(self, bus: Bus, options: NodeOptions, app: Settings,
                 stop: threading.Event) -> None:
        self.bus = bus
        self.stop = stop
        self.png: bytes | None = None
        self.objects: list[Any] | None = None
        self.source = options.scene
        if options.scene == "demo":
            from teachbot.agent.controller import demo_scene

            self.objects = to_wire(demo_scene().objects)
        elif options.scene in ("none", ""):
            self.objects = []
        else:
            import cv2

            from teachbot.vision.image import read_image

            image = read_image(options.scene, max_side=640)
            ok, buffer = cv2.imencode(".png", image[:, :, ::-1])
            if not ok:
                raise ValueError(f"could not encode {options.scene!r} as PNG")
            self.png = buffer.tobytes()
        self.seq = 0
        self.publisher = bus.publisher("camera", "frame")
        self.thread = threading.Thread(target=self._loop, daemon=True)
        self.thread.start()

    def frame(self) -> Frame:
        self.seq += 1
        return Frame(seq=self.seq, stamp=time.time(), source=self.source, png=self.png,
                     objects=self.objects)

    def close(self) -> None:
        """Wait for the publishing thread (the node is stopping: ``stop`` is set)."""
        self.stop.set()
        self.thread.join(timeout=5)

    def _loop(self) -> None:
        period = 1.0 / self.bus.settings.frame_hz
        while not self.stop.is_set():
            try:
                self.publisher.put(encode(self.frame()))
            except Exception:  # the session closed under us: we are stopping
                return
            self.stop.wait(period)


def start(bus: Bus, options: NodeOptions, app: Settings,
          stop: threading.Event) -> Camera | SimCamera:
    if options.scene == "sim":
        return SimCamera(bus, stop)
    return Camera(bus, options, app, stop)


def handlers(camera: Camera | SimCamera) -> dict:
    if isinstance(camera, SimCamera):
        return {"grab": camera.grab}
    return {"grab": lambda: {"seq": camera.seq, "png": camera.png, "objects": camera.objects}}


class SimCamera:
    """The simulator's head and arm cameras, asked from the motion node.

    At ``frame_hz`` it asks ``motion/call/frame`` for a frame newer than the
    one it holds and publishes the newest on ``camera/frame`` (head) and
    ``camera/arm/frame`` (arm). ``grab(since)`` asks at once, so a caller
    never gets a frame older than the last action; it returns None when
    ``since`` is still the newest (nothing to send).
    """

    CAMERAS = (("scene", ("camera", "frame")), ("arm", ("camera", "arm", "frame")))

    def __init__(self, bus: Bus, stop: threading.Event) -> None:
        self.bus = bus
        self.stop = stop
        self.latest: dict[str, Frame] = {}
        self.published = 0
        self.lock = threading.Lock()
        self.publishers = {name: bus.publisher(*key) for name, key in self.CAMERAS}
        self.thread = threading.Thread(target=self._loop, daemon=True)
        self.thread.start()

    @property
    def seq(self) -> int:
        frame = self.latest.get("scene")
        return 0 if frame is None else frame.seq

    def _refresh(self, camera: str) -> Frame | None:
        held = self.latest.get(camera)
        new = self.bus.call("motion", "frame", camera,
                            since=None if held is None else held.stamp)
        with self.lock:
            if new is not None and (camera not in self.latest
                                    or new.stamp >= self.latest[camera].stamp):
                self.latest[camera] = new
            return self.latest.get(camera)

    def close(self) -> None:
        """Wait for the polling thread to leave Zenoh (it may be inside a call)."""
        self.stop.set()
        self.thread.join(timeout=self.bus.settings.timeout_s + 5)

    def grab(self, since: float | None = None) -> Frame | None:
        frame = self._refresh("scene")
        if frame is None:
            raise NodeUnavailable("camera", "no frame from the simulator yet")
        return None if since is not None and float(since) == frame.stamp else frame

    def _loop(self) -> None:
        period = 1.0 / self.bus.settings.frame_hz
        while not self.stop.is_set():
            for camera, _key in self.CAMERAS:
                try:
                    frame = self._refresh(camera)
                except NodeUnavailable:  # the motion node is busy with a skill, or down
                    frame = self.latest.get(camera)
                except Exception:  # the session closed under us: we are stopping
                    return
                if frame is not None:
                    try:
                        self.publishers[camera].put(encode(frame))
                        self.published += 1
                    except Exception:
                        return
            self.bus.detail = f"published {self.published} frame(s)"
            self.stop.wait(period)
