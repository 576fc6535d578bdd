"""The camera node: publishes frames on ``camera/frame`` at ``frame_hz``.

A still image goes out as PNG bytes; the scripted demo scene (no pixels)
goes out as the objects it shows, so the chain camera -> perception is the
same in both.
"""

from __future__ import annotations

import threading
import time
from typing import Any

from teachbot.config import Settings
from teachbot.nodes.base import NodeOptions
from teachbot.nodes.bus import Bus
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

    def _loop(self) -> None:
        period = 1.0 / self.bus.settings.frame_hz
        while not self.stop.is_set():
            try:
                self.publisher.put(encode(self.frame()))
            except Exception:  # the session closed under us: we are stopping
                return
            self.stop.wait(period)


def start(bus: Bus, options: NodeOptions, app: Settings, stop: threading.Event) -> Camera:
    return Camera(bus, options, app, stop)


def handlers(camera: Camera) -> dict:
    return {"grab": lambda: {"seq": camera.seq, "png": camera.png, "objects": camera.objects}}
