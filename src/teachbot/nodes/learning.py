"""The learning node: the appearance memory (learn / recognise / unlearn).

For the scripted demo scene it is the colour-and-shape signature memory of
one-process chat; on start it relearns every signature the knowledge node
remembers, so a restart resumes from the memory. For an image it is the
camera appearance of one-process chat (:func:`teachbot.agent.appearance.camera_appearance_for`,
seed 002's ensemble saved beside the database file), over the same frames
and vision pipeline as the perception node (same frame, same regions). For
``--scene sim`` it is the same ensemble, its views taken by the motion node's
arm (:func:`teachbot.nodes.sim.remote_views_appearance`).
"""

from __future__ import annotations

import threading
from typing import Any

from teachbot.config import Settings
from teachbot.nodes.base import NodeOptions, wait_for_node
from teachbot.nodes.bus import Bus


def relearn_signatures(appearance: Any, objects: list) -> int:
    """Teach ``appearance`` every remembered object whose look is a signature; how many."""
    from teachbot.dialogue.ports import SeenObject

    taught = 0
    for obj in reversed(objects):  # oldest first, as they were taught
        if (obj.appearance_ref or "").startswith("signature:"):
            appearance.learn(SeenObject(id="memory", colour=obj.colour, shape=obj.shape),
                             obj.type)
            taught += 1
    return taught


def start(bus: Bus, options: NodeOptions, app: Settings, stop: threading.Event) -> Any:
    from teachbot.agent.controller import demo_scene
    from teachbot.dialogue.ports import SignatureAppearance

    if options.scene == "sim":
        from teachbot.nodes.sim import remote_views_appearance

        wait_for_node(bus, "knowledge", bus.settings.turn_timeout_s)
        bus.detail = "camera ensemble; views by the motion node's arm"
        return remote_views_appearance(bus, options.db_url, bus.settings.motion_timeout_s)
    if options.scene in ("demo", "none", ""):
        # the demo scene learns as in one process (the scene's own signature memory)
        appearance = demo_scene() if options.scene == "demo" else SignatureAppearance()
        wait_for_node(bus, "knowledge", bus.settings.turn_timeout_s)
        count = relearn_signatures(appearance, bus.call("knowledge", "objects"))
        bus.detail = f"relearned {count} signature(s) from the memory"
        return appearance
    from teachbot.agent.appearance import camera_appearance_for
    from teachbot.nodes.perception import FramePerception, LatestFrame

    perception = FramePerception(LatestFrame(bus), bus.settings.stale_s,
                                 app.vision.min_area_fraction)

    class BusObjects:
        """The one store method the camera appearance reads, from the knowledge node."""

        def objects(self, **slots: Any) -> list:
            return bus.call("knowledge", "objects", **slots)

    return FrameAppearance(perception,
                           camera_appearance_for(perception.pixels, BusObjects(), options.db_url))


class FrameAppearance:
    """The camera appearance of one-process chat, its regions refreshed from the
    newest frame before each answer (the perception node computes the same ones)."""

    def __init__(self, perception: Any, appearance: Any) -> None:
        self.perception = perception
        self.appearance = appearance
        self.decides_unknown = bool(getattr(appearance, "decides_unknown", False))
        if hasattr(appearance, "unlearn"):
            self.unlearn = self._unlearn

    def learn(self, obj: Any, label: str) -> Any:
        self.perception.visible_objects()
        return self.appearance.learn(obj, label)

    def recognise(self, obj: Any) -> Any:
        self.perception.visible_objects()
        return self.appearance.recognise(obj)

    def _unlearn(self, obj: Any, label: str) -> Any:
        self.perception.visible_objects()
        return self.appearance.unlearn(obj, label)

    def close(self) -> None:
        self.perception.close()


def handlers(appearance: Any) -> dict:
    table = {"learn": appearance.learn, "recognise": appearance.recognise,
             "capabilities": lambda: {
                 "methods": sorted(n for n in ("learn", "recognise", "unlearn")
                                   if hasattr(appearance, n)),
                 "decides_unknown": bool(getattr(appearance, "decides_unknown", False)),
                 # its answers move the simulated arm: callers wait as for a skill
                 "moves": getattr(appearance, "robot", None) is not None}}
    if hasattr(appearance, "unlearn"):
        table["unlearn"] = appearance.unlearn
    return table
