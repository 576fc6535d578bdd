"""The motion node: the arm and base (MotionPort) on the bus.

The scripted demo scene's pretend arm (every success ``imagined``), or no arm
for a still image or an empty view.
"""

from __future__ import annotations

import threading
from typing import Any

from teachbot.config import Settings
from teachbot.nodes.base import NodeOptions
from teachbot.nodes.bus import Bus

ACTIONS = ("point_at", "fetch", "grip", "release", "track", "put", "drive", "stop")


def start(bus: Bus, options: NodeOptions, app: Settings, stop: threading.Event) -> Any:
    from teachbot.dialogue.ports import NoMotion

    if options.scene == "demo":
        from teachbot.agent.controller import demo_scene

        return demo_scene()
    return NoMotion()


def handlers(motion: Any) -> dict:
    return {name: getattr(motion, name) for name in ACTIONS if hasattr(motion, name)}
