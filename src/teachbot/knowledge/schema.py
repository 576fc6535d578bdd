"""SQLAlchemy 2 models of the robot's memory (seed 000 §2B, Fig. 14).

The semantic network is stored as plain relational tables so that any
SQLAlchemy URL works (SQLite file by default, PostgreSQL the same):

* ``concepts``: nodes of the network (types, colours, shapes, places, verbs,
  functions ...), each with a ``kind``.
* ``concept_parents``: the *is-a* arcs (apple is-a fruit is-a food).
* ``concept_properties``: property arcs (apple --colour--> red,
  ball --used_for--> play).
* ``words``: the names of a concept in English and Arabic with their form
  (Arabic gender and number forms of colours: أحمر / حمراء), synonyms, and
  words learned in dialogue with when and from whom.
* ``places``: the place hierarchy (room > furniture > spot, Fig. 14.b).
* ``objects``: individual objects the robot has seen or was told about, with
  a reference to their learned appearance and where they were last seen or
  told to be.
* ``learning_events``: an append-only log of what was learned, when and from whom.
* ``policies``: learned tables (the Q-table of the tracking learner) by name,
  as JSON text (added in layout 3).
* ``schema_version``: the layout version, for upgrades (see
  :mod:`teachbot.knowledge.store.migrations`).
"""

from __future__ import annotations

from datetime import datetime

from sqlalchemy import (
    Boolean,
    DateTime,
    ForeignKey,
    Integer,
    String,
    Text,
    UniqueConstraint,
)
from sqlalchemy.orm import DeclarativeBase, Mapped, mapped_column, relationship

#: The layout version these models describe. Version 1 was the flat
#: ``objects(name, colour, shape, place)`` / ``words(word, language, meaning)``
#: layout of the first prototype; version 2 the semantic network; version 3
#: added ``policies``. :mod:`teachbot.knowledge.store.migrations` moves an
#: older database to this layout.
SCHEMA_VERSION = 3

#: What ``Concept.kind`` may be (the vocabulary kinds, plus "thing" for the root).
CONCEPT_KINDS = (
    "thing",
    "type",
    "category",
    "colour",
    "shape",
    "size",
    "place",
    "function",
    "verb",
    "question",
    "answer",
)

#: Where a fact came from.
ORIGINS = ("seed", "dialogue", "import", "upgrade", "perception")

#: Longest name or word stored (the columns are String(200); PostgreSQL enforces it).
MAX_NAME = 200


def clip_name(name: str) -> str:
    """A name as stored and looked up: at most :data:`MAX_NAME` characters."""
    return name[:MAX_NAME].strip()


#: Levels of the place hierarchy, outermost first.
PLACE_LEVELS = ("room", "furniture", "spot")


class Base(DeclarativeBase):
    """Declarative base of the knowledge models."""


class SchemaVersion(Base):
    __tablename__ = "schema_version"

    version: Mapped[int] = mapped_column(Integer, primary_key=True)
    applied_at: Mapped[datetime] = mapped_column(DateTime(timezone=True))
    note: Mapped[str] = mapped_column(Text, default="")


class Concept(Base):
    __tablename__ = "concepts"

    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    name: Mapped[str] = mapped_column(String(200), unique=True, index=True)
    kind: Mapped[str] = mapped_column(String(20), index=True)
    origin: Mapped[str] = mapped_column(String(20), default="seed")
    created_at: Mapped[datetime] = mapped_column(DateTime(timezone=True))
    created_by: Mapped[str | None] = mapped_column(String(200), nullable=True)

    parents: Mapped[list[Concept]] = relationship(
        secondary="concept_parents",
        primaryjoin="Concept.id == IsA.child_id",
        secondaryjoin="Concept.id == IsA.parent_id",
        back_populates="children",
    )
    children: Mapped[list[Concept]] = relationship(
        secondary="concept_parents",
        primaryjoin="Concept.id == IsA.parent_id",
        secondaryjoin="Concept.id == IsA.child_id",
        back_populates="parents",
        viewonly=True,
    )
    properties: Mapped[list[ConceptProperty]] = relationship(
        back_populates="concept", cascade="all, delete-orphan"
    )
    words: Mapped[list[Word]] = relationship(back_populates="concept", cascade="all, delete-orphan")

    def __repr__(self) -> str:
        return f"Concept({self.name!r}, kind={self.kind!r})"


class IsA(Base):
    """An is-a arc: ``child`` is a kind of ``parent``."""

    __tablename__ = "concept_parents"

    child_id: Mapped[int] = mapped_column(
        ForeignKey("concepts.id", ondelete="CASCADE"), primary_key=True
    )
    parent_id: Mapped[int] = mapped_column(
        ForeignKey("concepts.id", ondelete="CASCADE"), primary_key=True, index=True
    )


class ConceptProperty(Base):
    """A property arc: ``concept --key--> value`` (colour, shape, size, used_for ...)."""

    __tablename__ = "concept_properties"
    __table_args__ = (UniqueConstraint("concept_id", "key", "value"),)

    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    concept_id: Mapped[int] = mapped_column(
        ForeignKey("concepts.id", ondelete="CASCADE"), index=True
    )
    key: Mapped[str] = mapped_column(String(50))
    value: Mapped[str] = mapped_column(String(200))
    origin: Mapped[str] = mapped_column(String(20), default="seed")

    concept: Mapped[Concept] = relationship(back_populates="properties")


class Word(Base):
    """A surface word naming a concept in one language."""

    __tablename__ = "words"
    __table_args__ = (UniqueConstraint("text", "language", "concept_id"),)

    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    text: Mapped[str] = mapped_column(String(200), index=True)
    language: Mapped[str] = mapped_column(String(5))
    concept_id: Mapped[int] = mapped_column(
        ForeignKey("concepts.id", ondelete="CASCADE"), index=True
    )
    #: "base", "masculine", "feminine", "plural", "dual" ... (Arabic forms).
    form: Mapped[str] = mapped_column(String(20), default="base")
    is_synonym: Mapped[bool] = mapped_column(Boolean, default=False)
    origin: Mapped[str] = mapped_column(String(20), default="seed")
    learned_at: Mapped[datetime | None] = mapped_column(DateTime(timezone=True), nullable=True)
    learned_from: Mapped[str | None] = mapped_column(String(200), nullable=True)

    concept: Mapped[Concept] = relationship(back_populates="words")


class Place(Base):
    """A node of the place hierarchy (room > furniture > spot)."""

    __tablename__ = "places"

    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    name: Mapped[str] = mapped_column(String(200), unique=True, index=True)
    level: Mapped[str] = mapped_column(String(20), default="spot")
    parent_id: Mapped[int | None] = mapped_column(
        ForeignKey("places.id", ondelete="SET NULL"), nullable=True
    )
    origin: Mapped[str] = mapped_column(String(20), default="dialogue")

    parent: Mapped[Place | None] = relationship(remote_side=[id])


class ObjectRecord(Base):
    """An individual object the robot has seen or was told about."""

    __tablename__ = "objects"

    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    concept_id: Mapped[int] = mapped_column(
        ForeignKey("concepts.id", ondelete="CASCADE"), index=True
    )
    colour: Mapped[str | None] = mapped_column(String(50), nullable=True)
    shape: Mapped[str | None] = mapped_column(String(50), nullable=True)
    size: Mapped[str | None] = mapped_column(String(50), nullable=True)
    #: A key into the learned-appearance store beside the database
    #: (:mod:`teachbot.knowledge.appearance`), or None if never seen.
    appearance_ref: Mapped[str | None] = mapped_column(String(200), nullable=True)
    origin: Mapped[str] = mapped_column(String(20), default="dialogue")
    first_seen_at: Mapped[datetime] = mapped_column(DateTime(timezone=True))
    last_seen_at: Mapped[datetime | None] = mapped_column(DateTime(timezone=True), nullable=True)
    place_id: Mapped[int | None] = mapped_column(
        ForeignKey("places.id", ondelete="SET NULL"), nullable=True
    )
    #: "seen" (by the camera) or "told" (by a person).
    place_source: Mapped[str | None] = mapped_column(String(10), nullable=True)
    place_at: Mapped[datetime | None] = mapped_column(DateTime(timezone=True), nullable=True)
    taught_by: Mapped[str | None] = mapped_column(String(200), nullable=True)

    concept: Mapped[Concept] = relationship()
    place: Mapped[Place | None] = relationship()


class LearningEvent(Base):
    """Append-only log: what was learned, when and from whom."""

    __tablename__ = "learning_events"

    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    at: Mapped[datetime] = mapped_column(DateTime(timezone=True))
    speaker: Mapped[str | None] = mapped_column(String(200), nullable=True)
    kind: Mapped[str] = mapped_column(String(20))
    summary: Mapped[str] = mapped_column(Text)


class Policy(Base):
    """A learned table (e.g. the tracking Q-table) kept with the memory, by name."""

    __tablename__ = "policies"

    name: Mapped[str] = mapped_column(String(64), primary_key=True)
    #: JSON: a list of rows of numbers.
    table_json: Mapped[str] = mapped_column(Text)
    #: JSON object: what the caller wants to keep beside it (rates, episodes ...).
    meta_json: Mapped[str] = mapped_column(Text, default="{}")
    updated_at: Mapped[datetime] = mapped_column(DateTime(timezone=True))
