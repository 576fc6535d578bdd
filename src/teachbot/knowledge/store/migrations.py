"""Layout versions: detecting them and moving an older database forward.

Version 1 was the first prototype's flat ``objects``/``words`` layout,
version 2 the semantic network, version 3 adds ``policies``. Every upgrade
runs in the open transaction, so it is all-or-nothing.
"""

from __future__ import annotations

from sqlalchemy import inspect, text
from sqlalchemy.orm import Session

from teachbot.knowledge.schema import SCHEMA_VERSION, Base, ObjectRecord, SchemaVersion
from teachbot.knowledge.store.db import foreign_message, is_teachbot
from teachbot.knowledge.store.errors import ForeignDatabaseError, KnowledgeStoreError
from teachbot.knowledge.store.graph import Clock, add_word_row, ensure_concept, ensure_place
from teachbot.knowledge.store.records import normalise_word
from teachbot.knowledge.store.seeding import SeedEntry, seed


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


def migrate(
    session: Session, clock: Clock, vocabulary: list[SeedEntry], shown_url: str
) -> list[str]:
    """Create, upgrade and seed the database in the open transaction.

    Returns
    -------
    list of str
        What was done ("created layout 3", "upgraded 1 -> 2 ..."); empty if nothing.

    Raises
    ------
    ForeignDatabaseError
        The database holds tables and none is teachbot's (nothing is added).
    KnowledgeStoreError
        The layout is newer than this program knows.
    """
    log: list[str] = []
    inspector = inspect(session.connection())
    tables = set(inspector.get_table_names())
    columns = (
        {c["name"] for c in inspector.get_columns("objects")} if "objects" in tables else set()
    )
    if not is_teachbot(tables, columns):
        raise ForeignDatabaseError(foreign_message(shown_url, tables))
    version = detect_version(session)
    if version > SCHEMA_VERSION:
        raise KnowledgeStoreError(
            f"database {shown_url} has layout version {version}; this teachbot "
            f"knows versions up to {SCHEMA_VERSION}"
        )
    if version == 0:
        Base.metadata.create_all(session.connection())
        session.add(SchemaVersion(version=SCHEMA_VERSION, applied_at=clock(), note="created"))
        log.append(f"created layout {SCHEMA_VERSION}")
    if version == 1:
        log.append(upgrade_1_to_2(session, clock, vocabulary))
        version = 2
    if version == 2:
        log.append(upgrade_2_to_3(session, clock))
    seed(session, clock, vocabulary)
    return log


def upgrade_2_to_3(session: Session, clock: Clock) -> str:
    """Add the ``policies`` table (learned Q-tables kept with the memory)."""
    Base.metadata.create_all(session.connection())  # creates only what is missing
    session.add(SchemaVersion(version=3, applied_at=clock(), note="upgraded from 2: policies"))
    session.flush()
    return "upgraded 2 -> 3 (policies table)"


def upgrade_1_to_2(session: Session, clock: Clock, vocabulary: list[SeedEntry]) -> str:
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
    seed(session, clock, vocabulary)
    now = clock()
    objects = session.execute(
        text("SELECT id, name, colour, shape, place FROM legacy_objects_v1 ORDER BY id")
    ).all()
    for _oid, name, colour, shape, place in objects:
        type_name = normalise_word(str(name), "en")
        if not type_name:
            continue
        concept = ensure_concept(session, clock, type_name, kind="type", origin="upgrade")
        record = ObjectRecord(
            concept_id=concept.id,
            colour=colour or None,
            shape=shape or None,
            origin="upgrade",
            first_seen_at=now,
        )
        if place:
            record.place = ensure_place(session, normalise_word(str(place), "en"))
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
        concept = ensure_concept(
            session, clock, normalise_word(str(meaning), "en"), kind="type", origin="upgrade"
        )
        add_word_row(session, clock, str(word), language, concept, origin="upgrade", synonym=True)
    session.execute(text("DROP TABLE legacy_objects_v1"))
    if has_words:
        session.execute(text("DROP TABLE legacy_words_v1"))
    note = f"upgraded from 1: {len(objects)} objects, {len(words)} words"
    session.add(SchemaVersion(version=2, applied_at=now, note=note))
    session.flush()
    return f"upgraded 1 -> 2 ({len(objects)} objects, {len(words)} words)"
