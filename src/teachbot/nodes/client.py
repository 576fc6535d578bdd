"""A client of a running robot: ``teachbot chat --nodes`` and the web server use it."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from teachbot.nodes.bus import Bus, NodeUnavailable
from teachbot.nodes.config import NodesSettings


@dataclass
class RemoteTurn:
    """A turn as the dialogue node sent it: the fields of ``Turn.to_dict()``."""

    data: dict[str, Any] = field(default_factory=dict)

    @property
    def reply(self) -> str:
        return str(self.data.get("reply", ""))

    @property
    def error(self) -> str | None:
        return self.data.get("error")

    def to_dict(self) -> dict[str, Any]:
        return {k: v for k, v in self.data.items() if k != "silent"}

    def __getattr__(self, name: str) -> Any:
        try:
            return self.__dict__["data"][name]
        except KeyError:
            raise AttributeError(name) from None


def export_node_memory(settings: NodesSettings, path: str | None = None, *,
                       wait_s: float = 30.0) -> str:
    """The knowledge node's memory as JSON (``chat --nodes --export``), written
    atomically to ``path`` when given.

    Raises
    ------
    ValueError
        When no knowledge node of the robot answers within ``wait_s``.
    """
    from pathlib import Path

    from teachbot.io_atomic import atomic_write

    with Bus(settings) as bus:
        if bus.wait_for(["knowledge"], timeout=wait_s):
            raise ValueError(f"no knowledge node of robot {settings.robot!r} answered within "
                             f"{wait_s:g} s (is 'teachbot up' running?)")
        text = str(bus.call("knowledge", "export_json", timeout=settings.turn_timeout_s))
    if path is not None:
        atomic_write(Path(path), text)
    return text


def open_remote(environ: Mapping[str, str] | None = None, *, nodes_config: str | None = None,
                wait_s: float = 30.0, **overrides: Any) -> RemoteController:
    """A :class:`RemoteController` on the robot named by the nodes settings
    (``--nodes-config`` file, ``TEACHBOT_NODES_*``, then ``overrides``).

    Raises
    ------
    ValueError
        For bad settings, or when no dialogue node answers within ``wait_s``.
    """
    from teachbot.nodes.config import load_nodes_settings

    return RemoteController(load_nodes_settings(nodes_config, environ=environ, **overrides),
                            wait_s=wait_s)


class RemoteController:
    """The same ``respond(text)``, ``greeting()`` and ``state`` as the one-process
    :class:`~teachbot.agent.controller.Controller`, answered by the dialogue node.

    When the dialogue node itself does not answer, ``respond`` returns a turn
    whose reply says so (the client never hangs past ``turn_timeout_s``).
    """

    def __init__(self, settings: NodesSettings, *, wait_s: float = 30.0) -> None:
        self.settings = settings
        self.bus = Bus(settings)
        if self.bus.wait_for(["dialogue"], timeout=wait_s):
            self.bus.close()
            raise ValueError(f"no dialogue node of robot {settings.robot!r} answered within "
                             f"{wait_s:g} s (is 'teachbot up' running?)")

    def respond(self, text: str) -> RemoteTurn:
        try:
            data = self.bus.call("dialogue", "respond", text,
                                 timeout=self.settings.turn_timeout_s)
        except NodeUnavailable as exc:
            return RemoteTurn({"utterance": text, "reply": "Sorry, my mind is not answering.",
                               "state": "unknown", "error": str(exc), "language": "en"})
        return RemoteTurn(dict(data))

    def greeting(self) -> str:
        return str(self.bus.call("dialogue", "greeting"))

    @property
    def dialogue(self) -> RemoteController:
        """``controller.dialogue.tick()`` as in one process (chat's prompt calls it)."""
        return self

    def tick(self) -> str | None:
        """A note when a question waited too long (None otherwise, or when unreachable)."""
        try:
            return self.bus.call("dialogue", "tick")
        except NodeUnavailable:
            return None

    @property
    def state(self) -> str:
        return str(self.bus.call("dialogue", "state"))

    def cancel(self, reason: str = "stop") -> bool:
        """Stop the skill of the turn running now (the dialogue node's urgent channel:
        answered at once, beside the running turn), as ``Controller.cancel``; False
        when no turn runs or the node is silent."""
        try:
            return bool(self.bus.call("dialogue", "cancel", reason, urgent=True))
        except NodeUnavailable:
            return False

    def truth(self) -> dict | None:
        """The simulator's ground truth since the previous call (``--scene sim``; None
        for other scenes or when the motion node does not answer), as in one process."""
        try:
            return self.bus.call("motion", "truth")
        except NodeUnavailable:
            return None

    def memory_url(self) -> str:
        """The knowledge node's memory URL (password masked).

        Raises
        ------
        NodeUnavailable
            If the knowledge node does not answer.
        """
        return str(self.bus.call("knowledge", "where"))

    def close(self) -> None:
        self.bus.close()

    def __enter__(self) -> RemoteController:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
