"""The learning node: the appearance memory (learn / recognise / unlearn).

For the scripted demo scene it is the colour-and-shape signature memory of
one-process chat; on start it relearns every signature the knowledge node
remembers, so a restart resumes from the memory. For an image it is seed
002's hybrid ensemble, saved beside the database file, over the same frames
and vision pipeline as the perception node (same frame, same regions).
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
    from teachbot.dialogue.ports import SignatureAppearance

    if options.scene in ("demo", "none", ""):
        appearance = SignatureAppearance()
        wait_for_node(bus, "knowledge", bus.settings.turn_timeout_s)
        count = relearn_signatures(appearance, bus.call("knowledge", "objects"))
        bus.detail = f"relearned {count} signature(s) from the memory"
        return appearance
    from teachbot.agent.controller import EnsembleAppearance
    from teachbot.nodes.perception import FramePerception, LatestFrame

    perception = FramePerception(LatestFrame(bus), bus.settings.stale_s,
                                 app.vision.min_area_fraction)
    path = None
    try:
        from teachbot.knowledge.appearance import appearance_path

        path = appearance_path(options.db_url)
    except (ImportError, ValueError):
        path = None

    def colours_of(label: str) -> set:
        found = bus.call("knowledge", "objects", type=label, include_subtypes=False)
        return {o.colour for o in found}

    ensemble = EnsembleAppearance(perception.pixels, colours_of=colours_of, path=path)

    class FrameEnsemble:
        """Refresh the regions from the newest frame before each answer."""

        def learn(self, obj: Any, label: str) -> Any:
            perception.visible_objects()
            return ensemble.learn(obj, label)

        def recognise(self, obj: Any) -> Any:
            perception.visible_objects()
            return ensemble.recognise(obj)

        def close(self) -> None:
            perception.close()

    return FrameEnsemble()


def handlers(appearance: Any) -> dict:
    table = {"learn": appearance.learn, "recognise": appearance.recognise,
             "capabilities": lambda: sorted(
                 n for n in ("learn", "recognise", "unlearn") if hasattr(appearance, n))}
    if hasattr(appearance, "unlearn"):
        table["unlearn"] = appearance.unlearn
    return table
