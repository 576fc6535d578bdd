"""The base every part of the :class:`~teachbot.knowledge.store.KnowledgeStore`
API stands on: the database and the clock, a transaction and a read session."""

from __future__ import annotations

from contextlib import AbstractContextManager

from sqlalchemy.orm import Session

from teachbot.knowledge.store.db import Database
from teachbot.knowledge.store.graph import Clock


class StoreCore:
    """Sessions of the store (the facade's parts inherit them)."""

    _db: Database
    clock: Clock

    def transaction(self) -> AbstractContextManager[Session]:
        """One atomic step: every update inside commits together or not at all.

        Nested calls join the outer transaction.
        """
        return self._db.transaction()

    def _read(self) -> AbstractContextManager[Session]:
        return self._db.read()
