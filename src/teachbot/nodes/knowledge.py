"""The knowledge node: the memory (one KnowledgeStore on its database) on the bus.

Every :class:`~teachbot.dialogue.ports.Memory` method is a queryable. A
dialogue turn runs in one transaction: ``begin(txn)`` ... ``commit(txn)``;
calls inside name ``txn``. A transaction this process does not hold (it was
killed and restarted mid-turn) is refused, so a turn commits whole or not at
all; a new ``begin`` rolls back one left open by a dialogue that died.
"""

from __future__ import annotations

import threading
from typing import Any

from teachbot.config import Settings
from teachbot.dialogue.ports import MEMORY_METHODS
from teachbot.nodes.base import NodeOptions
from teachbot.nodes.bus import Bus, TransactionLost
from teachbot.nodes.proxies import STORE_EXTRAS


class SharedMemory:
    """A KnowledgeStore with transactions held across calls."""

    def __init__(self, db_url: str) -> None:
        from teachbot.knowledge.store import KnowledgeStore

        self.db_url = db_url
        self.store = KnowledgeStore(db_url)
        self.txn = 0
        self._context: Any = None

    def begin(self, txn: int) -> bool:
        if self._context is not None:
            self.rollback(self.txn)
        self._context = self.store.transaction()
        self._context.__enter__()
        self.txn = int(txn)
        return True

    def _end(self, txn: int, error: BaseException | None) -> bool:
        if self._context is None or int(txn) != self.txn:
            raise TransactionLost(f"transaction {txn} is not open here")
        context, self._context, self.txn = self._context, None, 0
        if error is None:
            context.__exit__(None, None, None)
        else:
            context.__exit__(type(error), error, None)
        return True

    def commit(self, txn: int) -> bool:
        return self._end(txn, None)

    def rollback(self, txn: int) -> bool:
        try:
            return self._end(txn, RuntimeError("rolled back by the dialogue"))
        except RuntimeError as exc:
            if isinstance(exc, TransactionLost):
                raise
            return True  # the context re-raised our marker: rolled back

    def method(self, name: str):
        function = getattr(self.store, name)

        def call(*args: Any, _txn: int = 0, **kwargs: Any) -> Any:
            if _txn and _txn != self.txn:
                raise TransactionLost(f"transaction {_txn} is not open here (restarted?)")
            return function(*args, **kwargs)

        return call

    def where(self) -> str:
        """The memory's URL, its password masked (``chat --nodes`` says which memory)."""
        import re

        return re.sub(r"(?P<head>[a-z][a-z0-9+.-]*://[^/:@\s]*:)[^@/\s]+@",
                      lambda m: m.group("head") + "***@", self.db_url, flags=re.IGNORECASE)

    def export(self) -> str:
        return self.store.export_json()

    def close(self) -> None:
        if self._context is not None:
            self.rollback(self.txn)
        self.store.close()


def start(bus: Bus, options: NodeOptions, app: Settings, stop: threading.Event) -> SharedMemory:
    return SharedMemory(options.db_url)


def handlers(memory: SharedMemory) -> dict:
    table = {name: memory.method(name) for name in MEMORY_METHODS if name != "transaction"}
    table.update(begin=memory.begin, commit=memory.commit, rollback=memory.rollback,
                 export_json=memory.export, where=memory.where)
    # the web panel's memory edits and the simulated arm's taught tracking policy
    table.update({name: memory.method(name) for name in STORE_EXTRAS})
    return table
