"""The robot's persistent memory: a semantic network in any SQLAlchemy database.

:class:`KnowledgeStore` opens (and creates, seeds or upgrades) a database and
offers the questions and the updates the dialogue needs. Reads return small
frozen snapshots (:class:`ConceptInfo`, :class:`ObjectInfo`, :class:`PlaceAnswer`)
so nothing outlives its session. Every update runs in a transaction; wrap
several in ``with store.transaction():`` to make one dialogue step atomic.

SQLite (the default, a file) runs in WAL mode with foreign keys on. Python's
``sqlite3`` module does not open a transaction before DDL, so the engine
emits ``BEGIN`` itself (the SQLAlchemy "pysqlite serializable" recipe): a
schema upgrade is then all-or-nothing like every other step.
"""

from __future__ import annotations

import json
import unicodedata
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from sqlalchemy import Engine, create_engine, delete, event, func, inspect, select, text
from sqlalchemy.engine import make_url
from sqlalchemy.exc import DBAPIError
from sqlalchemy.orm import Session, joinedload, sessionmaker

from teachbot.knowledge import ontology
from teachbot.knowledge.schema import (
    PLACE_LEVELS,
    SCHEMA_VERSION,
    Base,
    Concept,
    ConceptProperty,
    IsA,
    LearningEvent,
    ObjectRecord,
    Place,
    SchemaVersion,
    Word,
    clip_name,
)

_clip = clip_name

EXPORT_FORMAT = "teachbot-memory"
ROOT_CONCEPT = "thing"
_ARABIC_DIACRITICS = {chr(c) for c in range(0x064B, 0x0653)} | {"\u0670", "\u0640"}


def normalise_word(text_: str, language: str) -> str:
    """The form words are stored and looked up in: NFC, trimmed, English case-folded,
    Arabic without diacritics and tatweel, at most ``MAX_NAME`` (200) characters."""
    word = unicodedata.normalize("NFC", text_).strip()
    if language == "ar":
        return _clip("".join(ch for ch in word if ch not in _ARABIC_DIACRITICS))
    return _clip(" ".join(word.casefold().split()))


def _now() -> datetime:
    return datetime.now(UTC)


def _iso(moment: datetime | None) -> str | None:
    if moment is None:
        return None
    if moment.tzinfo is None:  # SQLite hands back naive datetimes: they were stored as UTC
        moment = moment.replace(tzinfo=UTC)
    return moment.isoformat()


def _parse_time(value: Any, what: str) -> datetime | None:
    if value is None:
        return None
    try:
        return datetime.fromisoformat(str(value))
    except ValueError as exc:
        raise ValueError(f"memory import: {what} {value!r} is not an ISO 8601 time") from exc


@dataclass(frozen=True)
class WordInfo:
    text: str
    language: str
    form: str
    is_synonym: bool
    origin: str
    learned_at: str | None
    learned_from: str | None


@dataclass(frozen=True)
class ConceptInfo:
    """A snapshot of one concept with its own arcs."""

    name: str
    kind: str
    origin: str
    parents: tuple[str, ...]
    properties: Mapping[str, tuple[str, ...]]
    words: tuple[WordInfo, ...]

    def names(self, language: str) -> list[str]:
        return [w.text for w in self.words if w.language == language]


@dataclass(frozen=True)
class ObjectInfo:
    """A snapshot of one individual object."""

    id: int
    type: str
    colour: str | None
    shape: str | None
    size: str | None
    appearance_ref: str | None
    place: str | None
    place_source: str | None
    place_at: str | None


@dataclass(frozen=True)
class PlaceAnswer:
    """Where an object is: the innermost place first, and how the robot knows."""

    object: ObjectInfo
    chain: tuple[str, ...]
    source: str | None
    at: str | None


@dataclass
class _Vocab:
    concept: str
    kind: str
    words: list[tuple[str, str, str]]  # (text, language, form)
    parents: list[str] = field(default_factory=list)
    properties: list[tuple[str, str]] = field(default_factory=list)


def _as_list(value: Any) -> list[Any]:
    if value is None:
        return []
    if isinstance(value, str):
        return [value]
    if isinstance(value, Mapping):
        return list(value.items())
    return list(value)


_AR_FORMS = ("masculine", "feminine", "plural", "variant")


def _vocab_entries(vocabulary: Iterable[Any]) -> list[_Vocab]:
    """Read ``VocabularyEntry``-like records (attributes concept, kind, en, ar,
    parents, properties) in a tolerant way: ``en``/``ar`` may be one word, a
    sequence (the first is the base form; Arabic further forms are read as
    masculine, feminine, plural) or a mapping ``form -> word``."""
    entries = []
    for item in vocabulary:
        words: list[tuple[str, str, str]] = []
        for language in ("en", "ar"):
            raw = getattr(item, language, None)
            if isinstance(raw, Mapping):
                for form, value in raw.items():
                    for one in _as_list(value):
                        words.append((str(one), language, str(form)))
                continue
            for index, one in enumerate(_as_list(raw)):
                if language == "ar" and getattr(item, "kind", "") == "colour" and index:
                    form = _AR_FORMS[min(index, len(_AR_FORMS) - 1)]
                elif language == "ar" and getattr(item, "kind", "") == "colour":
                    form = "masculine"
                else:
                    form = "base" if index == 0 else "synonym"
                words.append((str(one), language, form))
        props = []
        for pair in _as_list(getattr(item, "properties", None)):
            key, value = pair
            for one in _as_list(value):
                props.append((str(key), str(one)))
        entries.append(
            _Vocab(
                concept=str(item.concept),
                kind=str(getattr(item, "kind", "type")),
                words=words,
                parents=[str(p) for p in _as_list(getattr(item, "parents", None))],
                properties=props,
            )
        )
    return entries


def _default_vocabulary() -> list[Any]:
    from teachbot.knowledge.vocabulary import SEED_VOCABULARY

    return list(SEED_VOCABULARY)


def _install_sqlite_behaviour(engine: Engine) -> None:
    @event.listens_for(engine, "connect")
    def _on_connect(dbapi_connection: Any, _record: Any) -> None:
        # We emit BEGIN ourselves (below), so DDL is transactional too.
        dbapi_connection.isolation_level = None
        cursor = dbapi_connection.cursor()
        cursor.execute("PRAGMA foreign_keys=ON")
        cursor.execute("PRAGMA journal_mode=WAL")
        cursor.execute("PRAGMA busy_timeout=5000")
        cursor.close()

    @event.listens_for(engine, "begin")
    def _on_begin(connection: Any) -> None:
        # A step that may write takes the write lock at once (IMMEDIATE): a
        # deferred transaction that reads first and writes later fails with
        # "database is locked" at once, without waiting, when another process
        # wrote in between (SQLite's WAL snapshot rule).
        immediate = connection.get_execution_options().get("teachbot_write", False)
        connection.exec_driver_sql("BEGIN IMMEDIATE" if immediate else "BEGIN")


def _prepare_sqlite_path(url: str) -> None:
    parsed = make_url(url)
    database = parsed.database
    if parsed.get_backend_name() != "sqlite" or not database or database == ":memory:":
        return
    if database.startswith("file:"):
        return
    Path(database).expanduser().parent.mkdir(parents=True, exist_ok=True)


# --------------------------------------------------------------------------- schema versions


def detect_version(session: Session) -> int:
    """The layout version of the database behind ``session``.

    0: empty; 1: the first prototype's flat layout (tables ``objects`` with a
    ``name`` column and ``words`` with a ``meaning`` column, optionally a
    ``schema_version`` row 1); otherwise the highest ``schema_version`` row.
    """
    inspector = inspect(session.connection())
    tables = set(inspector.get_table_names())
    if "schema_version" in tables:
        version = session.execute(text("SELECT MAX(version) FROM schema_version")).scalar()
        if version is not None and int(version) >= 2:
            return int(version)
    if "objects" in tables:
        columns = {c["name"] for c in inspector.get_columns("objects")}
        if "name" in columns and "concept_id" not in columns:
            return 1
    if "schema_version" in tables:
        version = session.execute(text("SELECT MAX(version) FROM schema_version")).scalar()
        return int(version or 0)
    return 0


def create_version_1_layout(session: Session) -> None:
    """Create the first prototype's flat layout (for upgrade tests and tools)."""
    session.execute(text("CREATE TABLE schema_version (version INTEGER PRIMARY KEY)"))
    session.execute(text("INSERT INTO schema_version (version) VALUES (1)"))
    session.execute(
        text(
            "CREATE TABLE objects (id INTEGER PRIMARY KEY, name TEXT NOT NULL, "
            "colour TEXT, shape TEXT, place TEXT)"
        )
    )
    session.execute(
        text(
            "CREATE TABLE words (word TEXT NOT NULL, language TEXT NOT NULL, meaning TEXT NOT NULL)"
        )
    )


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
    ValueError
        If the database has a newer layout than this program knows.
    """

    def __init__(
        self,
        url: str = "sqlite:///var/teachbot.db",
        *,
        clock: Callable[[], datetime] | None = None,
        vocabulary: Iterable[Any] | None = None,
    ) -> None:
        if not isinstance(url, str) or not url:
            raise ValueError(f"database URL must be a non-empty string, got {url!r}")
        self.url = url
        self.clock = clock or _now
        _prepare_sqlite_path(url)
        try:
            self.engine = create_engine(url)
        except Exception as exc:  # sqlalchemy.exc.ArgumentError, missing driver ...
            raise ValueError(f"cannot use database URL {url!r}: {exc}") from exc
        if self.engine.dialect.name == "sqlite":
            _install_sqlite_behaviour(self.engine)
        self._sessions = sessionmaker(self.engine, expire_on_commit=False)
        self._active: Session | None = None
        self._vocabulary = _vocab_entries(
            vocabulary if vocabulary is not None else _default_vocabulary()
        )
        self.upgrade_log: list[str] = []
        try:
            self._open()
        except DBAPIError as exc:  # unreachable server, unwritable file, not a database ...
            self.engine.dispose()
            raise ValueError(
                f"cannot open the knowledge database {make_url(url).render_as_string()!r}: "
                f"{exc.orig}"
            ) from exc

    # ------------------------------------------------------------------ sessions

    @contextmanager
    def transaction(self) -> Iterator[Session]:
        """One atomic step: every update inside commits together or not at all.

        Nested calls join the outer transaction.
        """
        if self._active is not None:
            yield self._active
            return
        session = self._sessions()
        self._active = session
        try:
            with session.begin():
                session.connection(execution_options={"teachbot_write": True})
                yield session
        finally:
            self._active = None
            session.close()

    @contextmanager
    def _read(self) -> Iterator[Session]:
        if self._active is not None:
            yield self._active
            return
        with self._sessions() as session:
            yield session

    def close(self) -> None:
        """Release the connection pool (the file stays)."""
        self.engine.dispose()

    def __enter__(self) -> KnowledgeStore:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # ------------------------------------------------------------------ open / upgrade

    def _open(self) -> None:
        with self.transaction() as session:
            version = detect_version(session)
            if version > SCHEMA_VERSION:
                raise ValueError(
                    f"database {self.url} has layout version {version}; this teachbot "
                    f"knows versions up to {SCHEMA_VERSION}"
                )
            if version == 0:
                Base.metadata.create_all(session.connection())
                session.add(
                    SchemaVersion(version=SCHEMA_VERSION, applied_at=self.clock(), note="created")
                )
                self.upgrade_log.append(f"created layout {SCHEMA_VERSION}")
            elif version == 1:
                self._upgrade_1_to_2(session)
            self._seed(session)

    def _upgrade_1_to_2(self, session: Session) -> None:
        """Move the flat prototype layout into the semantic network, in the open transaction."""
        conn = session.connection()
        tables = set(inspect(conn).get_table_names())
        session.execute(text("ALTER TABLE objects RENAME TO legacy_objects_v1"))
        has_words = "words" in tables
        if has_words:
            session.execute(text("ALTER TABLE words RENAME TO legacy_words_v1"))
        if "schema_version" in tables:
            session.execute(text("DROP TABLE schema_version"))
        Base.metadata.create_all(conn)
        self._seed(session)
        now = self.clock()
        objects = session.execute(
            text("SELECT id, name, colour, shape, place FROM legacy_objects_v1 ORDER BY id")
        ).all()
        for _oid, name, colour, shape, place in objects:
            type_name = normalise_word(str(name), "en")
            if not type_name:
                continue
            concept = self._ensure_concept(session, type_name, kind="type", origin="upgrade")
            record = ObjectRecord(
                concept_id=concept.id,
                colour=colour or None,
                shape=shape or None,
                origin="upgrade",
                first_seen_at=now,
            )
            if place:
                record.place = self._ensure_place(session, normalise_word(str(place), "en"))
                record.place_source = "told"
                record.place_at = now
            session.add(record)
        words = (
            session.execute(text("SELECT word, language, meaning FROM legacy_words_v1")).all()
            if has_words
            else []
        )
        for word, language, meaning in words:
            language = language if language in ("en", "ar") else "en"
            concept = self._ensure_concept(
                session, normalise_word(str(meaning), "en"), kind="type", origin="upgrade"
            )
            self._add_word(session, str(word), language, concept, origin="upgrade", synonym=True)
        session.execute(text("DROP TABLE legacy_objects_v1"))
        if has_words:
            session.execute(text("DROP TABLE legacy_words_v1"))
        session.add(
            SchemaVersion(
                version=2,
                applied_at=now,
                note=f"upgraded from 1: {len(objects)} objects, {len(words)} words",
            )
        )
        session.flush()
        self.upgrade_log.append(f"upgraded 1 -> 2 ({len(objects)} objects, {len(words)} words)")

    def _seed(self, session: Session) -> None:
        existing = {name: cid for cid, name in session.execute(select(Concept.id, Concept.name))}
        now = self.clock()
        fresh = [v for v in self._vocabulary if v.concept not in existing]
        for vocab in fresh:
            concept = Concept(name=vocab.concept, kind=vocab.kind, origin="seed", created_at=now)
            session.add(concept)
            session.flush()
            existing[vocab.concept] = concept.id
        if ROOT_CONCEPT not in existing:
            root = Concept(name=ROOT_CONCEPT, kind="category", origin="seed", created_at=now)
            session.add(root)
            session.flush()
            existing[ROOT_CONCEPT] = root.id
        by_name = {v.concept: v for v in fresh}
        known_words = set(session.execute(select(Word.text, Word.language, Word.concept_id)).all())
        for vocab in self._vocabulary:
            # Seed words an older vocabulary lacked reach old databases too.
            cid = existing[vocab.concept]
            for word, language, form in vocab.words:
                stored = normalise_word(word, language)
                if stored and (stored, language, cid) not in known_words:
                    known_words.add((stored, language, cid))
                    session.add(
                        Word(
                            text=stored,
                            language=language,
                            concept_id=cid,
                            form=form,
                            is_synonym=form == "synonym",
                            origin="seed",
                        )
                    )
        for vocab in fresh:
            cid = existing[vocab.concept]
            for parent in vocab.parents or (
                [ROOT_CONCEPT] if vocab.kind in ("type", "category") else []
            ):
                if parent not in existing:
                    extra = Concept(name=parent, kind="category", origin="seed", created_at=now)
                    session.add(extra)
                    session.flush()
                    existing[parent] = extra.id
                    session.add(IsA(child_id=extra.id, parent_id=existing[ROOT_CONCEPT]))
                if existing[parent] != cid:
                    session.add(IsA(child_id=cid, parent_id=existing[parent]))
            for key, value in dict.fromkeys(vocab.properties):
                session.add(ConceptProperty(concept_id=cid, key=key, value=value, origin="seed"))
        session.flush()
        for vocab in fresh:
            if vocab.kind == "place":
                self._ensure_place(session, vocab.concept, origin="seed", by_name=by_name)
        session.flush()

    # ------------------------------------------------------------------ internal helpers

    def _concept(self, session: Session, name: str) -> Concept | None:
        return session.scalar(select(Concept).where(Concept.name == _clip(name)))

    def _ensure_concept(
        self,
        session: Session,
        name: str,
        *,
        kind: str = "type",
        origin: str = "dialogue",
        speaker: str | None = None,
    ) -> Concept:
        name = _clip(name)
        concept = self._concept(session, name)
        if concept is not None:
            return concept
        concept = Concept(
            name=name, kind=kind, origin=origin, created_at=self.clock(), created_by=speaker
        )
        session.add(concept)
        session.flush()
        if kind in ("type", "category") and name != ROOT_CONCEPT:
            root = self._ensure_concept(session, ROOT_CONCEPT, kind="category", origin="seed")
            session.add(IsA(child_id=concept.id, parent_id=root.id))
            session.flush()
        return concept

    def _add_word(
        self,
        session: Session,
        word: str,
        language: str,
        concept: Concept,
        *,
        form: str = "base",
        synonym: bool = True,
        origin: str = "dialogue",
        speaker: str | None = None,
    ) -> bool:
        stored = normalise_word(word, language)
        if not stored:
            return False
        exists = session.scalar(
            select(Word.id).where(
                Word.text == stored, Word.language == language, Word.concept_id == concept.id
            )
        )
        if exists is not None:
            return False
        session.add(
            Word(
                text=stored,
                language=language,
                concept_id=concept.id,
                form=form,
                is_synonym=synonym,
                origin=origin,
                learned_at=self.clock() if origin == "dialogue" else None,
                learned_from=speaker,
            )
        )
        session.flush()
        return True

    def _level_for(self, session: Session, name: str, by_name: Mapping[str, _Vocab] | None) -> str:
        vocab = (by_name or {}).get(name)
        props = dict(vocab.properties) if vocab else {}
        if props.get("level") in PLACE_LEVELS:
            return props["level"]
        lineage = set(ontology.ancestors(session, name)) | set(vocab.parents if vocab else [])
        for level in PLACE_LEVELS:
            if level in lineage:
                return level
        return "spot"

    def _ensure_place(
        self,
        session: Session,
        name: str,
        *,
        origin: str = "dialogue",
        by_name: Mapping[str, _Vocab] | None = None,
    ) -> Place:
        name = _clip(name)
        place = session.scalar(select(Place).where(Place.name == name))
        if place is None:
            place = Place(name=name, level=self._level_for(session, name, by_name), origin=origin)
            session.add(place)
            session.flush()
        return place

    def _log(self, session: Session, kind: str, summary: str, speaker: str | None) -> None:
        session.add(LearningEvent(at=self.clock(), speaker=speaker, kind=kind, summary=summary))
        session.flush()

    @staticmethod
    def _object_info(record: ObjectRecord) -> ObjectInfo:
        return ObjectInfo(
            id=record.id,
            type=record.concept.name,
            colour=record.colour,
            shape=record.shape,
            size=record.size,
            appearance_ref=record.appearance_ref,
            place=record.place.name if record.place else None,
            place_source=record.place_source,
            place_at=_iso(record.place_at),
        )

    # ------------------------------------------------------------------ reading

    def version(self) -> int:
        """The layout version of the open database."""
        with self._read() as session:
            return detect_version(session)

    def has_concept(self, name: str) -> bool:
        with self._read() as session:
            return self._concept(session, name) is not None

    def concept(self, name: str) -> ConceptInfo | None:
        """A snapshot of one concept, or None if unknown."""
        with self._read() as session:
            concept = self._concept(session, name)
            if concept is None:
                return None
            props: dict[str, list[str]] = {}
            for prop in concept.properties:
                props.setdefault(prop.key, []).append(prop.value)
            return ConceptInfo(
                name=concept.name,
                kind=concept.kind,
                origin=concept.origin,
                parents=tuple(sorted(p.name for p in concept.parents)),
                properties={k: tuple(v) for k, v in props.items()},
                words=tuple(
                    WordInfo(
                        w.text,
                        w.language,
                        w.form,
                        w.is_synonym,
                        w.origin,
                        _iso(w.learned_at),
                        w.learned_from,
                    )
                    for w in sorted(concept.words, key=lambda w: w.id)
                ),
            )

    def kind_of(self, name: str) -> str | None:
        """The kind of a concept ("type", "colour", "place" ...), or None if unknown."""
        with self._read() as session:
            return session.scalar(select(Concept.kind).where(Concept.name == _clip(name)))

    def concepts(self, *, kind: str | None = None) -> list[str]:
        """Names of all concepts (of one kind), sorted."""
        with self._read() as session:
            query = select(Concept.name).order_by(Concept.name)
            if kind is not None:
                query = query.where(Concept.kind == kind)
            return list(session.scalars(query))

    def concept_for_word(self, word: str, language: str) -> str | None:
        """The concept a word names (base names before synonyms), or None."""
        stored = normalise_word(word, language)
        with self._read() as session:
            row = session.execute(
                select(Concept.name)
                .join(Word, Word.concept_id == Concept.id)
                .where(Word.text == stored, Word.language == language)
                .order_by(Word.is_synonym, Word.id)
            ).first()
            return row[0] if row else None

    def word_for(self, concept: str, language: str, *, form: str | None = None) -> str | None:
        """The name of ``concept`` in ``language``: the requested form if stored,
        else the base (non-synonym) name, else any name."""
        with self._read() as session:
            rows = session.execute(
                select(Word.text, Word.form, Word.is_synonym)
                .join(Concept, Concept.id == Word.concept_id)
                .where(Concept.name == _clip(concept), Word.language == language)
                .order_by(Word.id)
            ).all()
        if not rows:
            return None
        if form is not None:
            for word, word_form, _syn in rows:
                if word_form == form:
                    return word
        for word, _form, synonym in rows:
            if not synonym:
                return word
        return rows[0][0]

    def learned_words(self) -> list[tuple[str, str, str]]:
        """``(word, language, concept)`` for every word not from the seed vocabulary
        (what :class:`teachbot.language.Lexicon` takes on top of the seed)."""
        with self._read() as session:
            rows = session.execute(
                select(Word.text, Word.language, Concept.name)
                .join(Concept, Concept.id == Word.concept_id)
                .where(Word.origin != "seed")
                .order_by(Word.id)
            ).all()
        return [tuple(row) for row in rows]  # type: ignore[misc]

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
            return [
                (p.name, p.level, p.parent.name if p.parent else None)
                for p in session.scalars(select(Place).order_by(Place.name))
            ]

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
            query = select(ObjectRecord).options(
                joinedload(ObjectRecord.concept), joinedload(ObjectRecord.place)
            )
            if type is not None:
                names = [_clip(type)]
                if include_subtypes:
                    names += ontology.descendants(session, type)
                query = query.join(Concept, Concept.id == ObjectRecord.concept_id).where(
                    Concept.name.in_(names)
                )
            if colour is not None:
                query = query.where(ObjectRecord.colour == colour)
            if shape is not None:
                query = query.where(ObjectRecord.shape == shape)
            records = session.scalars(query).all()
            infos = [self._object_info(r) for r in records]
        return sorted(infos, key=lambda o: (o.place_at or "", o.id), reverse=True)

    def objects_at(self, place: str) -> list[ObjectInfo]:
        """Remembered objects at ``place`` or at any place inside it ("what is in the
        kitchen?" finds the ball on the table in the kitchen), most recent first."""
        with self._read() as session:
            parents = dict(session.execute(select(Place.id, Place.parent_id)).all())
            root = session.scalar(select(Place.id).where(Place.name == _clip(place)))
            if root is None:
                return []
            inside = {root}
            changed = True
            while changed:  # places are few: a fixpoint over the parent links
                changed = False
                for pid, parent in parents.items():
                    if parent in inside and pid not in inside:
                        inside.add(pid)
                        changed = True
            records = session.scalars(
                select(ObjectRecord)
                .options(joinedload(ObjectRecord.concept), joinedload(ObjectRecord.place))
                .where(ObjectRecord.place_id.in_(inside))
            ).all()
            infos = [self._object_info(r) for r in records]
        return sorted(infos, key=lambda o: (o.place_at or "", o.id), reverse=True)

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
            rows = session.execute(
                select(LearningEvent.id, LearningEvent.kind, LearningEvent.summary)
                .where(LearningEvent.id > event_id)
                .order_by(LearningEvent.id)
            ).all()
        return [tuple(r) for r in rows]  # type: ignore[misc]

    def last_event_id(self) -> int:
        with self._read() as session:
            return int(session.scalar(select(func.max(LearningEvent.id))) or 0)

    def counts(self) -> dict[str, int]:
        """Row counts per table (for reports and consistency tests)."""
        with self._read() as session:
            return {
                table.name: int(session.scalar(select(func.count()).select_from(table)) or 0)
                for table in Base.metadata.sorted_tables
            }

    def check_integrity(self) -> list[str]:
        """Problems found by the database's own checks (empty when consistent).

        SQLite: ``PRAGMA integrity_check`` and ``PRAGMA foreign_key_check``;
        every backend: is-a arcs and words point at existing concepts.
        """
        problems: list[str] = []
        with self._read() as session:
            if self.engine.dialect.name == "sqlite":
                result = [r[0] for r in session.execute(text("PRAGMA integrity_check"))]
                if result != ["ok"]:
                    problems.extend(f"integrity_check: {r}" for r in result)
                problems.extend(
                    f"foreign_key_check: {tuple(r)}"
                    for r in session.execute(text("PRAGMA foreign_key_check"))
                )
            ids = set(session.scalars(select(Concept.id)))
            for child, parent in session.execute(select(IsA.child_id, IsA.parent_id)):
                if child not in ids or parent not in ids:
                    problems.append(f"is-a arc {child}->{parent} points at a missing concept")
        return problems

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
        properties : mapping
            ``key -> value`` or ``key -> [values]`` (colour, shape, size, used_for ...).
        words : sequence of (word, language)
            Names to store as learned words.

        Returns
        -------
        bool
            True if the concept was new.
        """
        name = (
            normalise_word(name, "en")
            if name.isascii()
            else _clip(unicodedata.normalize("NFC", name).strip())
        )
        if not name:
            raise ValueError("concept name must contain a visible character, got an empty name")
        with self.transaction() as session:
            is_new = self._concept(session, name) is None
            concept = self._ensure_concept(session, name, kind=kind, origin=origin, speaker=speaker)
            for parent_name in parents:
                parent = self._ensure_concept(
                    session, parent_name, kind="category", origin=origin, speaker=speaker
                )
                if parent.id == concept.id:
                    continue
                linked = session.get(IsA, (concept.id, parent.id))
                if linked is None:
                    session.add(IsA(child_id=concept.id, parent_id=parent.id))
                    # A real parent makes the catch-all "thing" arc redundant.
                    if parent.name != ROOT_CONCEPT:
                        root = self._concept(session, ROOT_CONCEPT)
                        if root is not None:
                            session.execute(
                                delete(IsA).where(
                                    IsA.child_id == concept.id, IsA.parent_id == root.id
                                )
                            )
            added_props = []
            for key, values in (properties or {}).items():
                for value in _as_list(values):
                    if value is None or str(value) == "":
                        continue
                    exists = session.scalar(
                        select(ConceptProperty.id).where(
                            ConceptProperty.concept_id == concept.id,
                            ConceptProperty.key == key,
                            ConceptProperty.value == str(value),
                        )
                    )
                    if exists is None:
                        if key in ontology.SINGLE_VALUED:
                            session.execute(
                                delete(ConceptProperty).where(
                                    ConceptProperty.concept_id == concept.id,
                                    ConceptProperty.key == key,
                                )
                            )
                        session.add(
                            ConceptProperty(
                                concept_id=concept.id, key=key, value=str(value), origin=origin
                            )
                        )
                        added_props.append(f"{key}={value}")
            for word, language in words:
                self._add_word(
                    session, word, language, concept, synonym=False, origin=origin, speaker=speaker
                )
            session.flush()
            parts = []
            if is_new:
                parts.append(f"new concept {name} ({kind})")
            if parents:
                parts.append(f"{name} is a {', '.join(parents)}")
            if added_props:
                parts.append(f"{name}: {', '.join(added_props)}")
            if parts and origin == "dialogue":
                self._log(session, "concept", "; ".join(parts), speaker)
        return is_new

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
        if language not in ("en", "ar"):
            raise ValueError(f"language must be 'en' or 'ar', got {language!r}")
        if not normalise_word(word, language):
            raise ValueError(f"word must contain a visible character, got {word!r}")
        with self.transaction() as session:
            target = self._concept(session, concept)
            if target is None:
                raise ValueError(f"unknown concept {concept!r}; add it with add_concept first")
            added = self._add_word(
                session,
                word,
                language,
                target,
                form=form,
                synonym=form == "synonym",
                origin=origin,
                speaker=speaker,
            )
            if added and origin == "dialogue":
                self._log(
                    session,
                    "word",
                    f"'{normalise_word(word, language)}' ({language}) means {concept}",
                    speaker,
                )
        return added

    def add_place(
        self,
        name: str,
        *,
        parent: str | None = None,
        level: str | None = None,
        speaker: str | None = None,
    ) -> None:
        """Add a place or file it under a containing place ("the table is in the kitchen")."""
        if level is not None and level not in PLACE_LEVELS:
            raise ValueError(f"place level must be one of {PLACE_LEVELS}, got {level!r}")
        with self.transaction() as session:
            place = self._ensure_place(session, name)
            if level is not None:
                place.level = level
            if parent is not None and parent != name:
                container = self._ensure_place(session, parent)
                if name in ontology.place_chain(session, parent):
                    raise ValueError(
                        f"{parent!r} is already inside {name!r}; that would be a cycle"
                    )
                place.parent = container
                self._log(session, "place", f"{name} is in {parent}", speaker)
            session.flush()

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
        if place_source not in ("seen", "told"):
            raise ValueError(f"place_source must be 'seen' or 'told', got {place_source!r}")
        with self.transaction() as session:
            concept = self._ensure_concept(
                session, type, kind="type", origin=origin, speaker=speaker
            )
            now = self.clock()
            record = session.scalar(
                select(ObjectRecord).where(
                    ObjectRecord.concept_id == concept.id,
                    ObjectRecord.colour.is_(None)
                    if colour is None
                    else ObjectRecord.colour == colour,
                    ObjectRecord.shape.is_(None) if shape is None else ObjectRecord.shape == shape,
                )
            )
            if record is None:
                record = ObjectRecord(
                    concept_id=concept.id,
                    colour=colour,
                    shape=shape,
                    size=size,
                    origin=origin,
                    first_seen_at=now,
                    taught_by=speaker,
                )
                session.add(record)
                looks = ", ".join(x for x in (colour, shape) if x)
                summary = f"object: {type}" + (f" ({looks})" if looks else "")
            else:
                looks = ", ".join(x for x in (colour, shape) if x)
                summary = f"seen again: {type}" + (f" ({looks})" if looks else "")
            record.last_seen_at = now
            if size is not None:
                record.size = size
            if appearance_ref is not None:
                record.appearance_ref = appearance_ref
            if place is not None:
                record.place = self._ensure_place(session, place)
                record.place_source = place_source
                record.place_at = now
                summary += f" at {place}"
            session.flush()
            self._log(session, "object", summary, speaker)
            return record.id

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
        if type is None and colour is None and shape is None:
            raise ValueError("set_place needs at least one of type, colour, shape; got none")
        with self.transaction() as session:
            if container is not None:
                self.add_place(place, parent=container, speaker=speaker)
            matches = self.objects(type=type, colour=colour, shape=shape)
            if matches:
                record = session.get(ObjectRecord, matches[0].id)
                assert record is not None
                record.place = self._ensure_place(session, place)
                record.place_source = source
                record.place_at = self.clock()
                session.flush()
                self._log(
                    session, "place", f"{record.concept.name} is at {place} ({source})", speaker
                )
                return record.id
            return self.record_object(
                type or ROOT_CONCEPT,
                colour=colour,
                shape=shape,
                place=place,
                place_source=source,
                speaker=speaker,
            )

    # ------------------------------------------------------------------ export / import

    def export_data(self) -> dict[str, Any]:
        """The whole memory as JSON-ready data (see :meth:`import_data`)."""
        with self._read() as session:
            concepts = []
            for concept in session.scalars(select(Concept).order_by(Concept.id)):
                concepts.append(
                    {
                        "name": concept.name,
                        "kind": concept.kind,
                        "origin": concept.origin,
                        "created_at": _iso(concept.created_at),
                        "created_by": concept.created_by,
                        "parents": sorted(p.name for p in concept.parents),
                        "properties": [
                            {"key": p.key, "value": p.value, "origin": p.origin}
                            for p in sorted(concept.properties, key=lambda p: p.id)
                        ],
                        "words": [
                            {
                                "text": w.text,
                                "language": w.language,
                                "form": w.form,
                                "is_synonym": w.is_synonym,
                                "origin": w.origin,
                                "learned_at": _iso(w.learned_at),
                                "learned_from": w.learned_from,
                            }
                            for w in sorted(concept.words, key=lambda w: w.id)
                        ],
                    }
                )
            places = [
                {
                    "name": p.name,
                    "level": p.level,
                    "origin": p.origin,
                    "parent": p.parent.name if p.parent else None,
                }
                for p in session.scalars(select(Place).order_by(Place.id))
            ]
            objects = [
                {
                    "id": o.id,
                    "type": o.concept.name,
                    "colour": o.colour,
                    "shape": o.shape,
                    "size": o.size,
                    "appearance_ref": o.appearance_ref,
                    "origin": o.origin,
                    "first_seen_at": _iso(o.first_seen_at),
                    "last_seen_at": _iso(o.last_seen_at),
                    "place": o.place.name if o.place else None,
                    "place_source": o.place_source,
                    "place_at": _iso(o.place_at),
                    "taught_by": o.taught_by,
                }
                for o in session.scalars(select(ObjectRecord).order_by(ObjectRecord.id))
            ]
            events = [
                {"at": _iso(e.at), "speaker": e.speaker, "kind": e.kind, "summary": e.summary}
                for e in session.scalars(select(LearningEvent).order_by(LearningEvent.id))
            ]
        return {
            "format": EXPORT_FORMAT,
            "schema_version": SCHEMA_VERSION,
            "concepts": concepts,
            "places": places,
            "objects": objects,
            "events": events,
        }

    def export_json(self, path: str | Path | None = None) -> str:
        """The whole memory as a JSON text; also written to ``path`` if given."""
        payload = json.dumps(self.export_data(), ensure_ascii=False, indent=1)
        if path is not None:
            Path(path).write_text(payload, encoding="utf-8")
        return payload

    def import_data(self, data: Mapping[str, Any], *, replace: bool = False) -> dict[str, int]:
        """Load an export. ``replace`` empties the memory first (an exact restore);
        otherwise the export is merged in (nothing present is changed or removed).

        Returns counts of what was added. The whole import is one transaction.

        Raises
        ------
        ValueError
            If ``data`` is not a teachbot memory export of a known version.
        """
        if not isinstance(data, Mapping) or data.get("format") != EXPORT_FORMAT:
            raise ValueError(
                f"not a teachbot memory export (expected format {EXPORT_FORMAT!r}, got "
                f"{data.get('format') if isinstance(data, Mapping) else type(data).__name__!r})"
            )
        if data.get("schema_version") not in (SCHEMA_VERSION,):
            raise ValueError(
                f"memory export has schema_version {data.get('schema_version')!r}; "
                f"this teachbot reads {SCHEMA_VERSION}"
            )
        added = {"concepts": 0, "words": 0, "places": 0, "objects": 0, "events": 0}
        try:
            with self.transaction() as session:
                if replace:
                    for table in reversed(Base.metadata.sorted_tables):
                        if table.name != "schema_version":
                            session.execute(delete(table))
                ids: dict[str, int] = dict(
                    (name, cid) for cid, name in session.execute(select(Concept.id, Concept.name))
                )
                for item in data.get("concepts", []):
                    if item["name"] in ids:
                        continue
                    concept = Concept(
                        name=item["name"],
                        kind=item["kind"],
                        origin=item.get("origin", "import"),
                        created_at=_parse_time(item.get("created_at"), "created_at")
                        or self.clock(),
                        created_by=item.get("created_by"),
                    )
                    session.add(concept)
                    session.flush()
                    ids[concept.name] = concept.id
                    added["concepts"] += 1
                    for prop in item.get("properties", []):
                        session.add(
                            ConceptProperty(
                                concept_id=concept.id,
                                key=prop["key"],
                                value=prop["value"],
                                origin=prop.get("origin", "import"),
                            )
                        )
                    for word in item.get("words", []):
                        session.add(
                            Word(
                                text=word["text"],
                                language=word["language"],
                                concept_id=concept.id,
                                form=word.get("form", "base"),
                                is_synonym=bool(word.get("is_synonym")),
                                origin=word.get("origin", "import"),
                                learned_at=_parse_time(word.get("learned_at"), "learned_at"),
                                learned_from=word.get("learned_from"),
                            )
                        )
                        added["words"] += 1
                session.flush()
                arcs = set(session.execute(select(IsA.child_id, IsA.parent_id)).all())
                for item in data.get("concepts", []):
                    for parent in item.get("parents", []):
                        if parent not in ids:
                            raise ValueError(
                                f"memory import: parent {parent!r} of "
                                f"{item['name']!r} is not in the export"
                            )
                        arc = (ids[item["name"]], ids[parent])
                        if arc not in arcs:
                            arcs.add(arc)
                            session.add(IsA(child_id=arc[0], parent_id=arc[1]))
                places: dict[str, Place] = {p.name: p for p in session.scalars(select(Place))}
                for item in data.get("places", []):
                    if item["name"] not in places:
                        place = Place(
                            name=item["name"],
                            level=item.get("level", "spot"),
                            origin=item.get("origin", "import"),
                        )
                        session.add(place)
                        places[place.name] = place
                        added["places"] += 1
                session.flush()
                for item in data.get("places", []):
                    if item.get("parent") and places[item["name"]].parent is None:
                        places[item["name"]].parent = places[item["parent"]]
                for item in data.get("objects", []):
                    if item["type"] not in ids:
                        raise ValueError(
                            f"memory import: object type {item['type']!r} is not in the export"
                        )
                    record = ObjectRecord(
                        concept_id=ids[item["type"]],
                        colour=item.get("colour"),
                        shape=item.get("shape"),
                        size=item.get("size"),
                        appearance_ref=item.get("appearance_ref"),
                        origin=item.get("origin", "import"),
                        first_seen_at=_parse_time(item.get("first_seen_at"), "first_seen_at")
                        or self.clock(),
                        last_seen_at=_parse_time(item.get("last_seen_at"), "last_seen_at"),
                        place=places.get(item["place"]) if item.get("place") else None,
                        place_source=item.get("place_source"),
                        place_at=_parse_time(item.get("place_at"), "place_at"),
                        taught_by=item.get("taught_by"),
                    )
                    if replace and item.get("id") is not None:
                        record.id = int(item["id"])
                    session.add(record)
                    added["objects"] += 1
                for item in data.get("events", []):
                    session.add(
                        LearningEvent(
                            at=_parse_time(item.get("at"), "event time") or self.clock(),
                            speaker=item.get("speaker"),
                            kind=item["kind"],
                            summary=item["summary"],
                        )
                    )
                    added["events"] += 1
                session.flush()
                if replace and self.engine.dialect.name == "postgresql":
                    # Explicit object ids do not move PostgreSQL's sequence: do it here.
                    session.execute(
                        text(
                            "SELECT setval(pg_get_serial_sequence('objects', 'id'), "
                            "COALESCE(MAX(id), 1)) FROM objects"
                        )
                    )
        except (KeyError, TypeError) as exc:
            raise ValueError(
                f"memory import: malformed export ({type(exc).__name__}: {exc})"
            ) from exc
        return added

    def import_json(self, source: str | Path, *, replace: bool = False) -> dict[str, int]:
        """:meth:`import_data` from a JSON text or a path to a JSON file."""
        raw = str(source)
        if not raw.lstrip().startswith("{"):
            raw = Path(source).read_text(encoding="utf-8")
        try:
            data = json.loads(raw)
        except json.JSONDecodeError as exc:
            raise ValueError(f"memory import: not valid JSON ({exc})") from exc
        return self.import_data(data, replace=replace)
