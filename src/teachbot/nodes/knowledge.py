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


def _on_store_thread(method: Any) -> Any:
    """Run ``method`` on the store's own thread (see :class:`SharedMemory`)."""
    import functools

    @functools.wraps(method)
    def run(self: SharedMemory, *args: Any, **kwargs: Any) -> Any:
        return self.on_thread(method, self, *args, **kwargs)

    return run


class SharedMemory:
    """A KnowledgeStore with transactions held across calls.

    Every use of the store runs on one thread of its own, the one that opened
    it: an in-memory SQLite (``sqlite://``) lives in the connection of the
    thread that made it, and the node serves calls on another thread.
    """

    def __init__(self, db_url: str) -> None:
        from concurrent.futures import ThreadPoolExecutor

        from teachbot.knowledge.store import KnowledgeStore

        self.db_url = db_url
        self._pool = ThreadPoolExecutor(1, thread_name_prefix="knowledge")
        self._worker = self._pool.submit(threading.get_ident).result()
        self.store = self.on_thread(KnowledgeStore, db_url)  # its errors surface here
        self.txn = 0
        self._context: Any = None

    def on_thread(self, function: Any, *args: Any, **kwargs: Any) -> Any:
        """``function(*args, **kwargs)`` on the store's thread; its value or its error."""
        if threading.get_ident() == self._worker:
            return function(*args, **kwargs)
        return self._pool.submit(function, *args, **kwargs).result()

    @_on_store_thread
    def begin(self, txn: int) -> bool:
        if self._context is not None:
            self.rollback(self.txn)
        self._context = self.store.transaction()
        self._context.__enter__()
        self.txn = int(txn)
        return True

    @_on_store_thread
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
            return self.on_thread(function, *args, **kwargs)

        return call

    def where(self) -> str:
        """The memory's URL, its password masked (``chat --nodes`` says which memory)."""
        import re

        return re.sub(r"(?P<head>[a-z][a-z0-9+.-]*://[^/:@\s]*:)[^@/\s]+@",
                      lambda m: m.group("head") + "***@", self.db_url, flags=re.IGNORECASE)

    def export(self) -> str:
        return self.on_thread(self.store.export_json)

    def close(self) -> None:
        if self._context is not None:
            self.rollback(self.txn)
        self.on_thread(self.store.close)
        self._pool.shutdown(wait=True)


def start(bus: Bus, options: NodeOptions, app: Settings, stop: threading.Event) -> SharedMemory:
    return SharedMemory(options.db_url)


def handlers(memory: SharedMemory) -> dict:
    table = {name: memory.method(name) for name in MEMORY_METHODS if name != "transaction"}
    table.update(begin=memory.begin, commit=memory.commit, rollback=memory.rollback,
                 export_json=memory.export, where=memory.where)
    # the web panel's memory edits and the simulated arm's taught tracking policy
    table.update({name: memory.method(name) for name in STORE_EXTRAS})
    return table
