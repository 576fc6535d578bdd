"""Low-level steps on the network inside an open session: find or create a
concept, a word, a place; log an event. Seeding, migrations, writes and
imports all build on these, so a concept is made the same way everywhere."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from datetime import datetime

from sqlalchemy import select
from sqlalchemy.orm import Session

from teachbot.knowledge import ontology
from teachbot.knowledge.schema import (
    PLACE_LEVELS,
    Concept,
    IsA,
    LearningEvent,
    ObjectRecord,
    Place,
    Word,
    clip_name,
)
from teachbot.knowledge.store.records import ROOT_CONCEPT, ObjectInfo, iso, normalise_word

Clock = Callable[[], datetime]


def find_concept(session: Session, name: str) -> Concept | None:
    return session.scalar(select(Concept).where(Concept.name == clip_name(name)))


def ensure_concept(
    session: Session,
    clock: Clock,
    name: str,
    *,
    kind: str = "type",
    origin: str = "dialogue",
    speaker: str | None = None,
) -> Concept:
    """The concept ``name``, created (under the root for types) if missing."""
    name = clip_name(name)
    concept = find_concept(session, name)
    if concept is not None:
        return concept
    concept = Concept(name=name, kind=kind, origin=origin, created_at=clock(), created_by=speaker)
    session.add(concept)
    session.flush()
    if kind in ("type", "category") and name != ROOT_CONCEPT:
        root = ensure_concept(session, clock, ROOT_CONCEPT, kind="category", origin="seed")
        session.add(IsA(child_id=concept.id, parent_id=root.id))
        session.flush()
    return concept


def add_word_row(
    session: Session,
    clock: Clock,
    word: str,
    language: str,
    concept: Concept,
    *,
    form: str = "base",
    synonym: bool = True,
    origin: str = "dialogue",
    speaker: str | None = None,
) -> bool:
    """Store one name of ``concept``; False if empty or already there."""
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
            learned_at=clock() if origin == "dialogue" else None,
            learned_from=speaker,
        )
    )
    session.flush()
    return True


def level_for(
    session: Session, name: str, vocab_parents: Mapping[str, tuple[str, list[str]]] | None
) -> str:
    """The level (room, furniture, spot) a new place gets from its lineage.

    ``vocab_parents`` maps a seed concept to ``(level property or "", parents)``.
    """
    level, parents = (vocab_parents or {}).get(name, ("", []))
    if level in PLACE_LEVELS:
        return level
    lineage = set(ontology.ancestors(session, name)) | set(parents)
    for candidate in PLACE_LEVELS:
        if candidate in lineage:
            return candidate
    return "spot"


def ensure_place(
    session: Session,
    name: str,
    *,
    origin: str = "dialogue",
    vocab_parents: Mapping[str, tuple[str, list[str]]] | None = None,
) -> Place:
    name = clip_name(name)
    place = session.scalar(select(Place).where(Place.name == name))
    if place is None:
        place = Place(name=name, level=level_for(session, name, vocab_parents), origin=origin)
        session.add(place)
        session.flush()
    return place


def log_event(session: Session, clock: Clock, kind: str, summary: str, speaker: str | None) -> None:
    session.add(LearningEvent(at=clock(), speaker=speaker, kind=kind, summary=summary))
    session.flush()


def object_info(record: ObjectRecord) -> ObjectInfo:
    return ObjectInfo(
        id=record.id,
        type=record.concept.name,
        colour=record.colour,
        shape=record.shape,
        size=record.size,
        appearance_ref=record.appearance_ref,
        place=record.place.name if record.place else None,
        place_source=record.place_source,
        place_at=iso(record.place_at),
    )
