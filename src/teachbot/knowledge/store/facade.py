"""The :class:`KnowledgeStore` facade: one object with the memory's whole API.

The API comes in three parts, each a small class over the same sessions
(:class:`.core.StoreCore`): :class:`.api_read.ReadingAPI` (questions),
:class:`.api_teach.TeachingAPI` (updates) and :class:`.api_keep.KeepingAPI`
(export, import, salvage, learned tables). Here only opening and closing.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from datetime import datetime
from typing import Any

from sqlalchemy.exc import DBAPIError

from teachbot.knowledge.store import writes
from teachbot.knowledge.store.api_keep import KeepingAPI
from teachbot.knowledge.store.api_read import ReadingAPI
from teachbot.knowledge.store.api_teach import TeachingAPI
from teachbot.knowledge.store.db import Database
from teachbot.knowledge.store.errors import DamagedMemoryError, KnowledgeStoreError
from teachbot.knowledge.store.migrations import migrate
from teachbot.knowledge.store.records import ObjectInfo, now_utc
from teachbot.knowledge.store.seeding import default_vocabulary, seed_entries


class KnowledgeStore(ReadingAPI, TeachingAPI, KeepingAPI):
    """The semantic network and object memory behind one SQLAlchemy URL.

    Parameters
    ----------
    url : str
        Any SQLAlchemy URL; ``sqlite:///path/file.db`` (folder created),
        ``sqlite://`` for memory, ``postgresql+psycopg://...``.
    clock : callable, optional
        Returns the current aware ``datetime`` (default UTC now); injectable for tests.
    vocabulary : iterable, optional
        Starting vocabulary (default
        :data:`teachbot.knowledge.vocabulary.SEED_VOCABULARY`). Missing seed
        concepts and words are added on every open, so a grown vocabulary
        reaches old databases; nothing learned is overwritten.

    Raises
    ------
    KnowledgeStoreError
        (a ``ValueError``) A bad URL, a database with a newer layout, a file
        that is not SQLite; :class:`DamagedMemoryError` for a damaged file,
        :class:`ForeignDatabaseError` for another application's database.
    """

    def __init__(
        self,
        url: str = "sqlite:///var/teachbot.db",
        *,
        clock: Callable[[], datetime] | None = None,
        vocabulary: Iterable[Any] | None = None,
    ) -> None:
        self._db = Database(url)
        self.url = url
        self.engine = self._db.engine
        self.clock = clock or now_utc
        self._vocabulary = seed_entries(
            vocabulary if vocabulary is not None else default_vocabulary()
        )
        self.upgrade_log: list[str] = []
        try:
            with self.transaction() as session:
                self.upgrade_log = migrate(
                    session, self.clock, self._vocabulary, self._db.shown_url
                )
        except DBAPIError as exc:  # unreachable server, unwritable file, not a database ...
            self.engine.dispose()
            message = f"cannot open the knowledge database {self._db.shown_url!r}: {exc.orig}"
            if "malformed" in str(exc.orig):
                raise DamagedMemoryError(message, [str(exc.orig)]) from exc
            raise KnowledgeStoreError(message) from exc
        except BaseException:
            self.engine.dispose()
            raise

    # Forgetting and renaming: one transaction each, logged as a learning event.

    def forget_object(self, object_id: int, *, speaker: str | None = None) -> ObjectInfo:
        """Forget one remembered object (its id in :meth:`objects`).

        Returns
        -------
        ObjectInfo
            The object as it was (its ``appearance_ref`` names the learned
            views beside the memory, which the caller may drop).

        Raises
        ------
        KnowledgeStoreError
            For an id that is not a remembered object (the message lists the known ids).
        """
        with self.transaction() as session:
            return writes.forget_object(session, self.clock, object_id, speaker=speaker)

    def rename_object(self, object_id: int, name: str, *, speaker: str | None = None
                      ) -> ObjectInfo:
        """Call one remembered object a ``name`` (a type; made if the memory lacks it).

        Raises
        ------
        KnowledgeStoreError
            For an unknown id, a name that breaks the name rules or names no kind
            of object, or when another object of that type, colour and shape is
            already remembered.
        """
        with self.transaction() as session:
            return writes.rename_object(session, self.clock, object_id, name, speaker=speaker)

    def forget_word(self, word: str, language: str, *, speaker: str | None = None) -> list[str]:
        """Forget a learned ``word`` of ``language``; returns the concepts it named.

        Raises
        ------
        KnowledgeStoreError
            For a word that was never learned (seed words are refused: they
            would come back at the next open).
        """
        with self.transaction() as session:
            return writes.forget_word(session, self.clock, word, language, speaker=speaker)

    def rename_word(self, word: str, language: str, new: str, *, speaker: str | None = None
                    ) -> list[str]:
        """Spell a learned ``word`` as ``new`` instead; returns the concepts it names."""
        with self.transaction() as session:
            return writes.rename_word(session, self.clock, word, language, new,
                                      speaker=speaker)

    def close(self) -> None:
        """Release the connection pool (the file stays)."""
        self._db.close()

    def __enter__(self) -> KnowledgeStore:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


__all__ = ["KnowledgeStore"]
