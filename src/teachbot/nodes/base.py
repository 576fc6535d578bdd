"""What every node shares: its options and the way it runs and stops."""

from __future__ import annotations

import importlib
import signal
import threading
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from teachbot.config import Settings
from teachbot.nodes import NODE_NAMES
from teachbot.nodes.bus import Bus, NodeUnavailable
from teachbot.nodes.config import NodesSettings


@dataclass(frozen=True)
class NodeOptions:
    """The options of ``teachbot node`` / ``teachbot up`` (the same as ``teachbot chat``)."""

    db_url: str = "sqlite://"
    scene: str = "none"
    seed: int | None = None
    language: str = "en"
    speaker: str | None = None
    timeout_s: float = 60.0
    mute: bool = False

    def __post_init__(self) -> None:
        if self.language not in ("en", "ar"):
            raise ValueError(f"language must be 'en' or 'ar', got {self.language!r}")
        if self.scene == "camera" or self.scene.startswith("camera:"):
            raise ValueError("--scene camera is not split into nodes yet; the nodes take an "
                             "image file, 'sim', 'demo' or 'none' ('teachbot chat --scene "
                             "camera' runs it in one process)")


def wait_for_node(bus: Bus, node: str, timeout: float) -> None:
    """Block until ``node`` is alive.

    Raises
    ------
    NodeUnavailable
        If it did not come within ``timeout`` seconds.
    """
    if bus.wait_for([node], timeout=timeout):
        raise NodeUnavailable(node, f"not up after {timeout:g} s")


def run_node(name: str, options: NodeOptions, settings: NodesSettings, app: Settings,
             stop: threading.Event | None = None) -> int:
    """Run the node ``name`` until SIGTERM / SIGINT (or ``stop``); exit code.

    Raises
    ------
    ValueError
        For an unknown node name or options the node cannot use.
    """
    if name not in NODE_NAMES:
        raise ValueError(f"unknown node {name!r}; known: {', '.join(NODE_NAMES)}")
    module = importlib.import_module(f"teachbot.nodes.{name}")
    stop = stop or threading.Event()
    bus = Bus(settings, name)

    def _stop(*_: object) -> None:
        stop.set()
        bus.close()  # wakes the serving loop

    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGTERM, _stop)
        signal.signal(signal.SIGINT, _stop)
    part: Callable[[], Any] | None = None
    server: threading.Thread | None = None
    try:
        part = module.start(bus, options, app, stop)
        urgent = getattr(module, "urgent_handlers", None)
        if urgent is not None:
            bus.serve_urgent(urgent(part))
        # Serve on a thread: the main thread waits in Python, where signals are handled
        # (a blocking Zenoh receive would hold SIGTERM off until the next request).
        server = threading.Thread(target=bus.serve, args=(module.handlers(part), stop),
                                  daemon=True)
        server.start()
        while not stop.is_set() and server.is_alive():
            stop.wait(0.2)
    finally:
        close = getattr(part, "close", None)
        if close is not None:
            close()
        bus.close()
        if server is not None:
            # Wait until the serving thread has left Zenoh's receive: a daemon thread still
            # inside it when the interpreter finalises is unwound through Rust frames
            # ("FATAL: exception not rethrown", SIGABRT; seen about 1 exit in 25).
            server.join(timeout=10)
    return 0
