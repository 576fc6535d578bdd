"""Remote parts behind the dialogue's own ports: the dialogue node builds the
ordinary Controller over these, so one code path answers in one process and
across machines.

Every proxy notes the parts that did not answer in a shared
:class:`Silence`, so the dialogue node can say "my camera is not answering"
instead of a generic apology.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Any

from teachbot.dialogue.ports import MEMORY_METHODS, SeenObject
from teachbot.nodes.bus import Bus, NodeUnavailable
from teachbot.types import ActionResult, BaseMotion

#: Store methods beyond the dialogue's Memory port that the web panel's memory
#: edits use (through the dialogue node's Controller), served by the knowledge node.
STORE_EXTRAS: tuple[str, ...] = (
    "counts", "forget_object", "rename_object", "forget_word", "rename_word", "load_policy",
)


@dataclass
class Silence:
    """The parts that did not answer during the current turn."""

    parts: list[str] = field(default_factory=list)

    def note(self, exc: NodeUnavailable) -> None:
        if exc.part not in self.parts:
            self.parts.append(exc.part)


class _Remote:
    node = ""

    def __init__(self, bus: Bus, silence: Silence, timeout: float | None = None) -> None:
        self.bus = bus
        self.silence = silence
        self.timeout = timeout

    def _call(self, method: str, *args: Any, **kwargs: Any) -> Any:
        try:
            return self.bus.call(self.node, method, *args, timeout=self.timeout, **kwargs)
        except NodeUnavailable as exc:
            self.silence.note(exc)
            raise


class RemotePerception(_Remote):
    """A :class:`~teachbot.dialogue.ports.PerceptionPort` on the perception node."""

    node = "perception"

    def visible_objects(self) -> list[SeenObject]:
        return list(self._call("visible_objects"))

    @property
    def regions(self) -> list[Any]:
        """The boxes of the last answer's regions (``.bbox`` each), for views."""
        from types import SimpleNamespace

        return [SimpleNamespace(bbox=tuple(box)) for box in self._call("boxes")]

    def current_rgb(self) -> Any:
        """The RGB frame the last answer came from (None for a scene without pixels)."""
        from teachbot.nodes.messages import Frame, image_of

        frame = self.bus.call("camera", "grab")
        if isinstance(frame, Frame):
            return image_of(frame)
        png = (frame or {}).get("png")
        return None if png is None else image_of(Frame(seq=0, stamp=0.0, source="", png=png))


class RemoteMotion(_Remote):
    """A :class:`~teachbot.dialogue.ports.MotionPort` on the motion node.

    Every action names the dialogue's turn (``turn()``), so a stop for this turn
    reaches the skill even when it came before the skill started.
    """

    node = "motion"

    def __init__(self, bus: Bus, silence: Silence, timeout: float | None = None,
                 turn: Any = None) -> None:
        super().__init__(bus, silence, timeout)
        self.turn = turn

    def _call(self, method: str, *args: Any, **kwargs: Any) -> Any:
        if self.turn is not None:
            kwargs["_turn"] = self.turn()
        return super()._call(method, *args, **kwargs)

    def point_at(self, obj: SeenObject) -> ActionResult:
        return self._call("point_at", obj)

    def fetch(self, obj: SeenObject) -> ActionResult:
        return self._call("fetch", obj)

    def grip(self, obj: SeenObject) -> ActionResult:
        return self._call("grip", obj)

    def release(self) -> ActionResult:
        return self._call("release")

    def track(self, obj: SeenObject) -> ActionResult:
        return self._call("track", obj)

    def put(self, place: str, obj: SeenObject | None = None) -> ActionResult:
        return self._call("put", place, obj)

    def drive(self, motion: BaseMotion) -> ActionResult:
        return self._call("drive", motion)

    def stop(self) -> None:
        self._call("stop")


class RemoteAppearance(_Remote):
    """An :class:`~teachbot.dialogue.ports.AppearancePort` on the learning node."""

    node = "learning"
    #: Whether the remote part's None is a calibrated "unknown" (set from its capabilities).
    decides_unknown = False

    def learn(self, obj: SeenObject, label: str) -> str | None:
        return self._call("learn", obj, label)

    def recognise(self, obj: SeenObject) -> tuple[str, float] | None:
        value = self._call("recognise", obj)
        return None if value is None else (str(value[0]), float(value[1]))


class RemoteUnlearning(RemoteAppearance):
    """The same, for a learning node whose part can also forget (``unlearn``)."""

    def unlearn(self, obj: SeenObject, label: str) -> None:
        self._call("unlearn", obj, label)


class RemoteMemory(_Remote):
    """The dialogue's :class:`~teachbot.dialogue.ports.Memory` on the knowledge node.

    :meth:`transaction` opens a transaction on the knowledge node and every
    call inside names it; if the knowledge node restarted meanwhile it refuses
    those calls (``TransactionLost``), so a turn commits whole or not at all.
    """

    node = "knowledge"
    _ids = itertools.count(1)

    def __init__(self, bus: Bus, silence: Silence, timeout: float | None = None) -> None:
        super().__init__(bus, silence, timeout)
        self._txn = 0
        self._depth = 0
        # a fresh base per process: a restarted dialogue never reuses an id
        import os

        self._base = os.getpid() * 1_000_000

    @contextmanager
    def transaction(self) -> Iterator[None]:
        if self._depth:  # nested: join the outer one, as the store does
            self._depth += 1
            try:
                yield
            finally:
                self._depth -= 1
            return
        txn = self._base + next(self._ids)
        self._call("begin", txn)
        self._txn, self._depth = txn, 1
        try:
            yield
        except BaseException:
            self._txn, self._depth = 0, 0
            try:
                self._call("rollback", txn)
            except Exception:  # the node is gone: its transaction died with it
                pass
            raise
        self._txn, self._depth = 0, 0
        self._call("commit", txn)

    def _call(self, method: str, *args: Any, **kwargs: Any) -> Any:
        try:
            return self.bus.call(self.node, method, *args, timeout=self.timeout,
                                 txn=self._txn, **kwargs)
        except NodeUnavailable as exc:
            self.silence.note(exc)
            raise

    def __getattr__(self, name: str) -> Any:
        if name.startswith("_") or name not in MEMORY_METHODS + STORE_EXTRAS:
            raise AttributeError(name)
        return lambda *args, **kwargs: self._call(name, *args, **kwargs)
