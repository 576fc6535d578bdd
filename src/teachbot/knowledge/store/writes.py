"""Updates of the network and the object memory, each inside an open session.

The facade wraps every call in a transaction; here a function only changes
rows and logs what it learned.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from sqlalchemy import delete, select
from sqlalchemy.orm import Session

from teachbot.knowledge import ontology
from teachbot.knowledge.schema import (
    PLACE_LEVELS,
    ConceptProperty,
    IsA,
    ObjectRecord,
    Word,
    clip_name,
)
from teachbot.knowledge.store import queries
from teachbot.knowledge.store.errors import KnowledgeStoreError
from teachbot.knowledge.store.graph import (
    Clock,
    add_word_row,
    ensure_concept,
    ensure_place,
    find_concept,
    log_event,
    object_info,
)
from teachbot.knowledge.store.records import (
    ROOT_CONCEPT,
    ObjectInfo,
    as_list,
    canonical_name,
    normalise_word,
)
from teachbot.knowledge.store.rules import (
    MAX_SLOT,
    MAX_TAG,
    require_kind,
    require_name,
    require_origin,
    require_text,
)

LANGUAGES = ("en", "ar")


def _link_parent(
    session: Session, clock: Clock, concept, parent_name: str, origin: str, speaker: str | None
) -> None:
    parent = ensure_concept(
        session,
        clock,
        canonical_name(parent_name),
        kind="category",
        origin=origin,
        speaker=speaker,
    )
    if parent.id == concept.id or session.get(IsA, (concept.id, parent.id)) is not None:
        return
    if concept.name in ontology.ancestors(session, parent.name):
        raise KnowledgeStoreError(
            f"{parent.name!r} is already a kind of {concept.name!r}; "
            f"'{concept.name} is a {parent.name}' would be a cycle"
        )
    session.add(IsA(child_id=concept.id, parent_id=parent.id))
    # A real parent makes the catch-all "thing" arc redundant.
    if parent.name != ROOT_CONCEPT:
        root = find_concept(session, ROOT_CONCEPT)
        if root is not None:
            session.execute(delete(IsA).where(IsA.child_id == concept.id, IsA.parent_id == root.id))
    session.flush()


def _set_property(session: Session, concept_id: int, key: str, value: str, origin: str) -> bool:
    exists = session.scalar(
        select(ConceptProperty.id).where(
            ConceptProperty.concept_id == concept_id,
            ConceptProperty.key == key,
            ConceptProperty.value == value,
        )
    )
    if exists is not None:
        return False
    if key in ontology.SINGLE_VALUED:
        session.execute(
            delete(ConceptProperty).where(
                ConceptProperty.concept_id == concept_id, ConceptProperty.key == key
            )
        )
    session.add(ConceptProperty(concept_id=concept_id, key=key, value=value, origin=origin))
    return True


def add_concept(
    session: Session,
    clock: Clock,
    name: str,
    *,
    kind: str,
    parents: Sequence[str],
    properties: Mapping[str, str | Sequence[str]] | None,
    words: Sequence[tuple[str, str]],
    speaker: str | None,
    origin: str,
) -> bool:
    """See :meth:`KnowledgeStore.add_concept`."""
    name = canonical_name(name)
    if not name:
        raise KnowledgeStoreError(
            "concept name must contain a visible character, got an empty name"
        )
    require_name(name, "concept name")
    require_kind(kind)
    require_origin(origin)
    require_text(speaker, "speaker")
    for parent_name in parents:
        require_name(canonical_name(parent_name), "parent name")
    for key, values in (properties or {}).items():
        require_name(key, "property key", limit=MAX_SLOT)
        for value in as_list(values):
            require_text(None if value is None else str(value), f"value of {key}")
    for word, language in words:
        if language not in LANGUAGES:
            raise KnowledgeStoreError(f"language must be 'en' or 'ar', got {language!r}")
        if normalise_word(word, language):
            require_name(normalise_word(word, language), "word")
    is_new = find_concept(session, name) is None
    concept = ensure_concept(session, clock, name, kind=kind, origin=origin, speaker=speaker)
    for parent_name in parents:
        _link_parent(session, clock, concept, parent_name, origin, speaker)
    added_props = []
    for key, values in (properties or {}).items():
        for value in as_list(values):
            if value is None or str(value) == "":
                continue
            if _set_property(session, concept.id, key, str(value), origin):
                added_props.append(f"{key}={value}")
    for word, language in words:
        add_word_row(
            session,
            clock,
            word,
            language,
            concept,
            synonym=False,
            origin=origin,
            speaker=speaker,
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
        log_event(session, clock, "concept", "; ".join(parts), speaker)
    return is_new


def add_word(
    session: Session,
    clock: Clock,
    word: str,
    language: str,
    concept: str,
    *,
    form: str,
    speaker: str | None,
    origin: str,
) -> bool:
    """See :meth:`KnowledgeStore.add_word`."""
    if language not in LANGUAGES:
        raise KnowledgeStoreError(f"language must be 'en' or 'ar', got {language!r}")
    if not normalise_word(word, language):
        raise KnowledgeStoreError(f"word must contain a visible character, got {word!r}")
    require_name(normalise_word(word, language), "word")
    require_text(form, "word form", MAX_TAG)
    require_origin(origin)
    require_text(speaker, "speaker")
    target = find_concept(session, concept)
    if target is None:
        raise KnowledgeStoreError(f"unknown concept {concept!r}; add it with add_concept first")
    added = add_word_row(
        session,
        clock,
        word,
        language,
        target,
        form=form,
        synonym=form == "synonym",
        origin=origin,
        speaker=speaker,
    )
    if added and origin == "dialogue":
        stored = normalise_word(word, language)
        log_event(session, clock, "word", f"'{stored}' ({language}) means {concept}", speaker)
    return added


def add_place(
    session: Session,
    clock: Clock,
    name: str,
    *,
    parent: str | None,
    level: str | None,
    speaker: str | None,
) -> None:
    """See :meth:`KnowledgeStore.add_place`."""
    if level is not None and level not in PLACE_LEVELS:
        raise KnowledgeStoreError(f"place level must be one of {PLACE_LEVELS}, got {level!r}")
    require_name(clip_name(name), "place name")
    require_name(None if parent is None else clip_name(parent), "containing place")
    require_text(speaker, "speaker")
    place = ensure_place(session, name)
    if level is not None:
        place.level = level
    if parent is not None and parent != name:
        container = ensure_place(session, parent)
        if place.name in ontology.place_chain(session, parent):
            raise KnowledgeStoreError(
                f"{parent!r} is already inside {name!r}; that would be a cycle"
            )
        place.parent = container
        log_event(session, clock, "place", f"{name} is in {parent}", speaker)
    session.flush()


def _looks(colour: str | None, shape: str | None) -> str:
    looks = ", ".join(x for x in (colour, shape) if x)
    return f" ({looks})" if looks else ""


def record_object(
    session: Session,
    clock: Clock,
    type: str,
    *,
    colour: str | None,
    shape: str | None,
    size: str | None,
    appearance_ref: str | None,
    place: str | None,
    place_source: str,
    speaker: str | None,
    origin: str,
) -> int:
    """See :meth:`KnowledgeStore.record_object`."""
    if place_source not in ("seen", "told"):
        raise KnowledgeStoreError(f"place_source must be 'seen' or 'told', got {place_source!r}")
    require_name(clip_name(type), "object type")
    for what, value in (("colour", colour), ("shape", shape), ("size", size)):
        require_name(value, what, limit=MAX_SLOT)
    require_name(None if place is None else clip_name(place), "place name")
    require_text(appearance_ref, "appearance_ref")
    require_origin(origin)
    require_text(speaker, "speaker")
    concept = ensure_concept(session, clock, type, kind="type", origin=origin, speaker=speaker)
    now = clock()
    record = session.scalar(
        select(ObjectRecord).where(
            ObjectRecord.concept_id == concept.id,
            ObjectRecord.colour.is_(None) if colour is None else ObjectRecord.colour == colour,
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
        summary = f"object: {type}{_looks(colour, shape)}"
    else:
        summary = f"seen again: {type}{_looks(colour, shape)}"
    record.last_seen_at = now
    if size is not None:
        record.size = size
    if appearance_ref is not None:
        record.appearance_ref = appearance_ref
    if place is not None:
        record.place = ensure_place(session, place)
        record.place_source = place_source
        record.place_at = now
        summary += f" at {place}"
    session.flush()
    log_event(session, clock, "object", summary, speaker)
    return record.id


def set_place(
    session: Session,
    clock: Clock,
    place: str,
    *,
    type: str | None,
    colour: str | None,
    shape: str | None,
    container: str | None,
    source: str,
    speaker: str | None,
) -> int:
    """See :meth:`KnowledgeStore.set_place`."""
    if type is None and colour is None and shape is None:
        raise KnowledgeStoreError("set_place needs at least one of type, colour, shape; got none")
    require_name(clip_name(place), "place name")
    if source not in ("seen", "told"):
        raise KnowledgeStoreError(f"place source must be 'seen' or 'told', got {source!r}")
    if container is not None:
        add_place(session, clock, place, parent=container, level=None, speaker=speaker)
    matches = queries.objects(session, type=type, colour=colour, shape=shape, include_subtypes=True)
    if matches:
        record = session.get(ObjectRecord, matches[0].id)
        assert record is not None
        record.place = ensure_place(session, place)
        record.place_source = source
        record.place_at = clock()
        session.flush()
        log_event(
            session, clock, "place", f"{record.concept.name} is at {place} ({source})", speaker
        )
        return record.id
    return record_object(
        session,
        clock,
        type or ROOT_CONCEPT,
        colour=colour,
        shape=shape,
        size=None,
        appearance_ref=None,
        place=place,
        place_source=source,
        speaker=speaker,
        origin="dialogue",
    )


def _object_record(session: Session, object_id: int) -> ObjectRecord:
    if isinstance(object_id, bool) or not isinstance(object_id, int):
        raise KnowledgeStoreError(f"object id must be an integer, got {object_id!r}")
    record = session.get(ObjectRecord, object_id)
    if record is None:
        known = sorted(session.scalars(select(ObjectRecord.id)))
        raise KnowledgeStoreError(
            f"no remembered object with id {object_id}; known ids: {known or 'none'}"
        )
    return record


def forget_object(session: Session, clock: Clock, object_id: int, *, speaker: str | None
                  ) -> ObjectInfo:
    """See :meth:`KnowledgeStore.forget_object`."""
    require_text(speaker, "speaker")
    record = _object_record(session, object_id)
    info = object_info(record)
    session.delete(record)
    session.flush()
    log_event(session, clock, "forget",
              f"forgot object: {info.type}{_looks(info.colour, info.shape)}", speaker)
    return info


def rename_object(session: Session, clock: Clock, object_id: int, name: str, *,
                  speaker: str | None) -> ObjectInfo:
    """See :meth:`KnowledgeStore.rename_object`."""
    require_text(speaker, "speaker")
    name = canonical_name(name)
    require_name(clip_name(name), "object type")
    record = _object_record(session, object_id)
    old = record.concept.name
    concept = ensure_concept(session, clock, name, kind="type", origin="dialogue",
                             speaker=speaker)
    if concept.kind not in ("type", "category"):
        raise KnowledgeStoreError(
            f"{name!r} is a {concept.kind}, not a kind of object; an object can be "
            "called by a type or category name only"
        )
    clash = session.scalar(select(ObjectRecord.id).where(
        ObjectRecord.id != record.id,
        ObjectRecord.concept_id == concept.id,
        ObjectRecord.colour.is_(None) if record.colour is None
        else ObjectRecord.colour == record.colour,
        ObjectRecord.shape.is_(None) if record.shape is None
        else ObjectRecord.shape == record.shape,
    ))
    if clash is not None:
        # two records of one type, colour and shape would be one object to record_object
        raise KnowledgeStoreError(
            f"object {clash} is already a {name}{_looks(record.colour, record.shape)}; "
            "forget one of them first"
        )
    record.concept = concept
    session.flush()
    log_event(session, clock, "rename",
              f"object {record.id}: {old} is now called {name}", speaker)
    return object_info(record)


def _learned_word(session: Session, word: str, language: str) -> list[Word]:
    if language not in LANGUAGES:
        raise KnowledgeStoreError(f"language must be 'en' or 'ar', got {language!r}")
    stored = normalise_word(word, language)
    if not stored:
        raise KnowledgeStoreError(f"word must contain a visible character, got {word!r}")
    rows = list(session.scalars(select(Word).where(Word.text == stored,
                                                   Word.language == language)))
    learned = [w for w in rows if w.origin != "seed"]
    if not learned:
        if rows:
            raise KnowledgeStoreError(
                f"'{stored}' ({language}) is a word the robot was built with, not one it "
                "learned; only learned words can be forgotten or renamed"
            )
        raise KnowledgeStoreError(f"no learned word '{stored}' ({language})")
    return learned


def forget_word(session: Session, clock: Clock, word: str, language: str, *,
                speaker: str | None) -> list[str]:
    """See :meth:`KnowledgeStore.forget_word`."""
    require_text(speaker, "speaker")
    rows = _learned_word(session, word, language)
    concepts = sorted(w.concept.name for w in rows)
    text = rows[0].text
    for row in rows:
        session.delete(row)
    session.flush()
    log_event(session, clock, "forget",
              f"forgot word '{text}' ({language}) for {', '.join(concepts)}", speaker)
    return concepts


def rename_word(session: Session, clock: Clock, word: str, language: str, new: str, *,
                speaker: str | None) -> list[str]:
    """See :meth:`KnowledgeStore.rename_word`."""
    require_text(speaker, "speaker")
    rows = _learned_word(session, word, language)
    stored = normalise_word(new, language)
    if not stored:
        raise KnowledgeStoreError(f"new word must contain a visible character, got {new!r}")
    require_name(stored, "word")
    old = rows[0].text
    concepts = []
    for row in rows:
        taken = session.scalar(select(Word.id).where(
            Word.text == stored, Word.language == language, Word.concept_id == row.concept_id))
        if taken is not None and taken != row.id:
            session.delete(row)  # the new word already names this concept
        else:
            row.text = stored
        concepts.append(row.concept.name)
    session.flush()
    log_event(session, clock, "rename",
              f"word '{old}' ({language}) is now "
              f"'{stored}' for {', '.join(sorted(concepts))}", speaker)
    return sorted(concepts)
