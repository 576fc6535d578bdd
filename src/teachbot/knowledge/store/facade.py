"""The :class:`KnowledgeStore` facade: one object with the memory's whole API.

Each method opens a read session or a transaction (:mod:`.db`) and hands it to
a function of :mod:`.queries`, :mod:`.writes`, :mod:`.transfer` or
:mod:`.policies`; nothing else lives here.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Iterable, Mapping, Sequence
from contextlib import AbstractContextManager
from datetime import datetime
from pathlib import Path
from typing import Any

from sqlalchemy.exc import DBAPIError
from sqlalchemy.orm import Session

from teachbot.io_atomic import atomic_write
from teachbot.knowledge import ontology
from teachbot.knowledge.store import policies, queries, salvage, transfer, writes
from teachbot.knowledge.store.db import Database, parse_url, shown, sqlite_file
from teachbot.knowledge.store.errors import DamagedMemoryError, KnowledgeStoreError
from teachbot.knowledge.store.graph import find_concept
from teachbot.knowledge.store.migrations import detect_version, migrate
from teachbot.knowledge.store.records import (
    ConceptInfo,
    ObjectInfo,
    PlaceAnswer,
    now_utc,
)
from teachbot.knowledge.store.seeding import default_vocabulary, seed_entries


class KnowledgeStore:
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

    # ------------------------------------------------------------------ sessions

    def transaction(self) -> AbstractContextManager[Session]:
        """One atomic step: every update inside commits together or not at all.

        Nested calls join the outer transaction.
        """
        return self._db.transaction()

    def _read(self) -> AbstractContextManager[Session]:
        return self._db.read()

    def close(self) -> None:
        """Release the connection pool (the file stays)."""
        self._db.close()

    def __enter__(self) -> KnowledgeStore:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # ------------------------------------------------------------------ reading

    def version(self) -> int:
        """The layout version of the open database."""
        with self._read() as session:
            return detect_version(session)

    def has_concept(self, name: str) -> bool:
        with self._read() as session:
            return find_concept(session, name) is not None

    def concept(self, name: str) -> ConceptInfo | None:
        """A snapshot of one concept, or None if unknown."""
        with self._read() as session:
            return queries.concept_info(session, name)

    def kind_of(self, name: str) -> str | None:
        """The kind of a concept ("type", "colour", "place" ...), or None if unknown."""
        with self._read() as session:
            return queries.kind_of(session, name)

    def concepts(self, *, kind: str | None = None) -> list[str]:
        """Names of all concepts (of one kind), sorted."""
        with self._read() as session:
            return queries.concept_names(session, kind)

    def concept_for_word(self, word: str, language: str) -> str | None:
        """The concept a word names (base names before synonyms), or None."""
        with self._read() as session:
            return queries.concept_for_word(session, word, language)

    def word_for(self, concept: str, language: str, *, form: str | None = None) -> str | None:
        """The name of ``concept`` in ``language``: the requested form if stored,
        else the base (non-synonym) name, else any name."""
        with self._read() as session:
            return queries.word_for(session, concept, language, form)

    def learned_words(self) -> list[tuple[str, str, str]]:
        """``(word, language, concept)`` for every word not from the seed vocabulary
        (what :class:`teachbot.language.Lexicon` takes on top of the seed)."""
        with self._read() as session:
            return queries.learned_words(session)

    def ancestors(self, name: str) -> list[str]:
        with self._read() as session:
            return ontology.ancestors(session, name)

    def is_a(self, name: str, category: str) -> bool:
        """Inheritance question: "is an apple food?"."""
        with self._read() as session:
            return ontology.is_a(session, name, category)

    def kinds_of(
        self, category: str, *, kinds: tuple[str, ...] | None = ("type", "category")
    ) -> list[str]:
        """ "What fruit do you know?": every concept below ``category``."""
        with self._read() as session:
            return ontology.descendants(session, category, kinds=kinds)

    def properties(self, name: str) -> dict[str, list[str]]:
        """Own and inherited properties of a concept (see :func:`ontology.inherited_properties`)."""
        with self._read() as session:
            return ontology.inherited_properties(session, name)

    def place_chain(self, name: str) -> list[str]:
        with self._read() as session:
            return ontology.place_chain(session, name)

    def places(self) -> list[tuple[str, str, str | None]]:
        """``(name, level, parent)`` of every known place."""
        with self._read() as session:
            return queries.places(session)

    def objects(
        self,
        *,
        type: str | None = None,
        colour: str | None = None,
        shape: str | None = None,
        include_subtypes: bool = True,
    ) -> list[ObjectInfo]:
        """Individual objects matching the given slots, most recently placed first.

        ``type`` matches the concept and, with ``include_subtypes``, every
        concept below it ("a fruit" finds the apple).
        """
        with self._read() as session:
            return queries.objects(
                session,
                type=type,
                colour=colour,
                shape=shape,
                include_subtypes=include_subtypes,
            )

    def objects_at(self, place: str) -> list[ObjectInfo]:
        """Remembered objects at ``place`` or at any place inside it ("what is in the
        kitchen?" finds the ball on the table in the kitchen), most recent first."""
        with self._read() as session:
            return queries.objects_at(session, place)

    def where_is(
        self,
        *,
        type: str | None = None,
        colour: str | None = None,
        shape: str | None = None,
    ) -> PlaceAnswer | None:
        """Where the best matching object was last seen or told to be, or None."""
        for info in self.objects(type=type, colour=colour, shape=shape):
            if info.place is not None:
                return PlaceAnswer(
                    object=info,
                    chain=tuple(self.place_chain(info.place)),
                    source=info.place_source,
                    at=info.place_at,
                )
        return None

    def events_since(self, event_id: int = 0) -> list[tuple[int, str, str]]:
        """``(id, kind, summary)`` of learning events after ``event_id``."""
        with self._read() as session:
            return queries.events_since(session, event_id)

    def last_event_id(self) -> int:
        with self._read() as session:
            return queries.last_event_id(session)

    def counts(self) -> dict[str, int]:
        """Row counts per table (for reports and consistency tests)."""
        with self._read() as session:
            return queries.counts(session)

    def check_integrity(self) -> list[str]:
        """Problems found by the database's own checks (empty when consistent).

        SQLite: ``PRAGMA integrity_check`` and ``PRAGMA foreign_key_check``;
        every backend: is-a arcs and words point at existing concepts.
        """
        with self._read() as session:
            return queries.integrity_problems(session, self._db.dialect)

    # ------------------------------------------------------------------ updating

    def add_concept(
        self,
        name: str,
        *,
        kind: str = "type",
        parents: Sequence[str] = (),
        properties: Mapping[str, str | Sequence[str]] | None = None,
        words: Sequence[tuple[str, str]] = (),
        speaker: str | None = None,
        origin: str = "dialogue",
    ) -> bool:
        """Add (or extend) a concept: is-a parents, properties and names.

        Parameters
        ----------
        name : str
            Canonical name (English lemma for types).
        parents : sequence of str
            Concepts it is a kind of; unknown parents are created as categories.
            A parent that is already below ``name`` is refused (a cycle).
        properties : mapping
            ``key -> value`` or ``key -> [values]`` (colour, shape, size, used_for ...).
        words : sequence of (word, language)
            Names to store as learned words.

        Returns
        -------
        bool
            True if the concept was new.
        """
        with self.transaction() as session:
            return writes.add_concept(
                session,
                self.clock,
                name,
                kind=kind,
                parents=parents,
                properties=properties,
                words=words,
                speaker=speaker,
                origin=origin,
            )

    def add_word(
        self,
        word: str,
        language: str,
        concept: str,
        *,
        form: str = "synonym",
        speaker: str | None = None,
        origin: str = "dialogue",
    ) -> bool:
        """Store ``word`` (in ``language``) as a name of ``concept``; True if new.

        Raises
        ------
        ValueError
            For an unknown language or concept, or an empty word.
        """
        with self.transaction() as session:
            return writes.add_word(
                session,
                self.clock,
                word,
                language,
                concept,
                form=form,
                speaker=speaker,
                origin=origin,
            )

    def add_place(
        self,
        name: str,
        *,
        parent: str | None = None,
        level: str | None = None,
        speaker: str | None = None,
    ) -> None:
        """Add a place or file it under a containing place ("the table is in the kitchen")."""
        with self.transaction() as session:
            writes.add_place(session, self.clock, name, parent=parent, level=level, speaker=speaker)

    def record_object(
        self,
        type: str,
        *,
        colour: str | None = None,
        shape: str | None = None,
        size: str | None = None,
        appearance_ref: str | None = None,
        place: str | None = None,
        place_source: str = "seen",
        speaker: str | None = None,
        origin: str = "dialogue",
    ) -> int:
        """Remember one individual object (the one in view when taught). Returns its id.

        An object of the same type, colour and shape already stored is updated
        (seen again) rather than duplicated.
        """
        with self.transaction() as session:
            return writes.record_object(
                session,
                self.clock,
                type,
                colour=colour,
                shape=shape,
                size=size,
                appearance_ref=appearance_ref,
                place=place,
                place_source=place_source,
                speaker=speaker,
                origin=origin,
            )

    def set_place(
        self,
        place: str,
        *,
        type: str | None = None,
        colour: str | None = None,
        shape: str | None = None,
        container: str | None = None,
        source: str = "told",
        speaker: str | None = None,
    ) -> int:
        """Store where an object is ("the ball is in the kitchen"); returns the object id.

        The best matching remembered object is moved; if none matches, a new
        object of that type is remembered there. ``container`` files the
        place under a larger one ("on the table in the kitchen").
        """
        with self.transaction() as session:
            return writes.set_place(
                session,
                self.clock,
                place,
                type=type,
                colour=colour,
                shape=shape,
                container=container,
                source=source,
                speaker=speaker,
            )

    # ------------------------------------------------------------------ export / import

    def export_data(self) -> dict[str, Any]:
        """The whole memory as JSON-ready data (see :meth:`import_data`)."""
        with self._read() as session:
            return transfer.export_data(session)

    def export_json(self, path: str | Path | None = None) -> str:
        """The whole memory as a JSON text; also written to ``path`` if given.

        The file is replaced atomically (:func:`teachbot.io_atomic.atomic_write`):
        a failed write leaves an older backup at ``path`` intact.
        """
        payload = json.dumps(self.export_data(), ensure_ascii=False, indent=1)
        if path is not None:
            atomic_write(path, payload)
        return payload

    def import_data(self, data: Mapping[str, Any], *, replace: bool = False) -> dict[str, int]:
        """Load an export. ``replace`` empties the memory first (an exact restore);
        otherwise the export is merged in: what the memory lacks is added,
        importing the same export again changes nothing (see :mod:`.transfer`).

        Returns counts of what was added. The whole import is one transaction.

        Raises
        ------
        KnowledgeStoreError
            If ``data`` is not a teachbot memory export of a known version.
        ImportRefused
            If any record breaks the rules (all are listed); nothing is changed.
        """
        with self.transaction() as session:
            return transfer.import_data(
                session, self.clock, self._db.dialect, data, replace=replace
            )

    @staticmethod
    def salvage_export(url: str, path: str | Path) -> dict[str, Any]:
        """Write what is readable of a damaged SQLite memory to ``path`` as an export.

        The database is only read (read-only ``sqlite3``, no upgrade, no seeding);
        the export is written atomically. Import it into a new memory with
        :meth:`import_json`.

        Returns
        -------
        dict
            ``read`` (rows per table), ``unreadable`` (tables whose scan hit damage,
            with the error), ``dropped`` (rows pointing at lost rows).

        Raises
        ------
        KnowledgeStoreError
            Not an SQLite file URL, or nothing at all is readable.
        """
        file = sqlite_file(parse_url(url))
        if file is None:
            raise KnowledgeStoreError(
                f"salvage reads SQLite memory files only, got {shown(url)!r}; "
                "for a server database use its own dump tool"
            )
        data, report = salvage.read_damaged(file)
        atomic_write(path, json.dumps(data, ensure_ascii=False, indent=1))
        return report.to_dict()

    def save_policy(
        self,
        name: str,
        table: list[list[float]],
        meta: dict[str, Any] | None = None,
    ) -> None:
        """Keep a learned table (e.g. the tracking Q-table) under ``name``; replaces
        an older one. Exports carry it.

        Raises
        ------
        KnowledgeStoreError
            An empty name, a table that is not rows of finite numbers, meta that is
            not plain JSON data.
        """
        with self.transaction() as session:
            policies.save(session, self.clock, name, table, meta)

    def load_policy(self, name: str) -> tuple[list[list[float]], dict[str, Any]] | None:
        """The table and meta saved under ``name``, or None."""
        with self._read() as session:
            return policies.load(session, name)

    def import_json(self, source: str | Path, *, replace: bool = False) -> dict[str, int]:
        """:meth:`import_data` from a JSON text or a path to a JSON file."""
        raw = str(source)
        if not raw.lstrip().startswith("{"):
            raw = Path(source).read_text(encoding="utf-8")
        try:
            data = json.loads(raw)
        except json.JSONDecodeError as exc:
            raise KnowledgeStoreError(f"memory import: not valid JSON ({exc})") from exc
        return self.import_data(data, replace=replace)


__all__ = ["KnowledgeStore"]
