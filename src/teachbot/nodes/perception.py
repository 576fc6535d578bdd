"""The perception node: the latest camera frame to the objects in view.

Frames arrive on ``camera/frame`` into a ring of one (a slow perception
skips frames, it never queues them). ``visible_objects`` answers from the
newest frame; with no frame newer than ``stale_s`` it says the camera is
not answering. For ``--scene sim`` it is the one-process depth perception
(:class:`~teachbot.agent.controller.RgbdPerception`) over the simulator's
head frames (:class:`teachbot.nodes.sim.FrameRobot`).
"""

from __future__ import annotations

import threading
import time
from typing import Any

from teachbot.config import Settings
from teachbot.nodes.base import NodeOptions
from teachbot.nodes.bus import Bus, NodeUnavailable
from teachbot.nodes.messages import Frame, decode, from_wire, image_of


class LatestFrame:
    """The newest frame of the stream, decoded on demand."""

    def __init__(self, bus: Bus) -> None:
        self.frame: Frame | None = None
        self.received = 0
        self.arrived = 0.0
        self.lock = threading.Lock()
        self.subscriber = bus.subscribe(self._on_frame, "camera", "frame")

    def _on_frame(self, data: bytes) -> None:
        frame = decode(data, Frame)
        with self.lock:
            self.frame, self.arrived = frame, time.monotonic()
            self.received += 1

    def fresh(self, stale_s: float) -> Frame:
        """The newest frame; raises NodeUnavailable("camera") when there is none fresh."""
        with self.lock:
            frame, arrived = self.frame, self.arrived
        if frame is None or time.monotonic() - arrived > stale_s:
            raise NodeUnavailable("camera", "no fresh frame")
        return frame


class FramePerception:
    """A PerceptionPort over the latest frame: scripted objects, or the vision pipeline."""

    def __init__(self, latest: LatestFrame, stale_s: float, min_area_fraction: float) -> None:
        from teachbot.agent.controller import RegionPerception

        self.latest = latest
        self.stale_s = stale_s
        self.current: Frame | None = None
        self.pixels = RegionPerception(lambda: image_of(self.current),
                                       min_area_fraction=min_area_fraction,
                                       frame_key=lambda: self.current.png)

    @property
    def regions(self) -> list:
        return self.pixels.regions

    def visible_objects(self) -> list:
        self.current = self.latest.fresh(self.stale_s)
        if self.current.png is None:
            return list(from_wire(self.current.objects or []))
        return self.pixels.visible_objects()

    def close(self) -> None:
        self.latest.subscriber.undeclare()


class SimPerception:
    """Depth perception of the simulator's head camera, as ``chat --scene sim``."""

    def __init__(self, bus: Bus, min_area_fraction: float) -> None:
        from teachbot.agent.controller import RgbdPerception
        from teachbot.nodes.sim import FrameRobot

        self.latest = LatestFrame(bus)
        self.robot = FrameRobot(bus, self.latest)
        self.pixels = RgbdPerception(self.robot, min_area_fraction=min_area_fraction)

    @property
    def regions(self) -> list:
        return self.pixels.regions

    def visible_objects(self) -> list:
        return self.pixels.visible_objects()

    def roi(self, index: Any) -> Any:
        """The head camera's view of region ``index`` of the last answer (the
        learning node's view when the arm cannot take one), or None."""
        regions = self.pixels.regions
        if isinstance(index, int) and 0 <= index < len(regions):
            return regions[index].roi
        return None

    def close(self) -> None:
        self.latest.subscriber.undeclare()


def start(bus: Bus, options: NodeOptions, app: Settings,
          stop: threading.Event) -> FramePerception | SimPerception:
    if options.scene == "sim":
        return SimPerception(bus, app.vision.min_area_fraction)
    return FramePerception(LatestFrame(bus), bus.settings.stale_s,
                           app.vision.min_area_fraction)


def handlers(perception: FramePerception | SimPerception) -> dict:
    table = {"visible_objects": perception.visible_objects,
             "frames": lambda: perception.latest.received}
    if isinstance(perception, SimPerception):
        table["roi"] = perception.roi
    table["boxes"] = lambda: [tuple(int(v) for v in r.bbox)
                              for r in (getattr(perception, "regions", None) or [])]
    return table
