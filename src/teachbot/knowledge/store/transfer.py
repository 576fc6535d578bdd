"""Memory export and import as JSON-ready data (``format: teachbot-memory``).

An import is checked whole first (:mod:`.validation`); a refused one changes
nothing. ``replace`` restores an export exactly. A merge adds what the memory
lacks and is idempotent (importing the same export twice changes nothing the
second time):

* concepts already known get the export's missing words, properties and
  is-a arcs (a word learned for a built-in concept is not dropped);
* a single-valued property (colour, shape, size) that conflicts is taken from
  the export only where the memory's value is a seed default; a value the
  memory learned itself is kept and counted under ``conflicts``;
* an object is the same object when type, colour and shape agree (as
  :meth:`KnowledgeStore.record_object` decides); it gets the newer place and
  what it lacked;
* an event is the same event when time, speaker, kind and summary agree;
* a policy is replaced by the export's only if the export's is newer.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from sqlalchemy import delete, select, text
from sqlalchemy.orm import Session, joinedload, selectinload

from teachbot.knowledge import ontology
from teachbot.knowledge.schema import (
    SCHEMA_VERSION,
    Base,
    Concept,
    ConceptProperty,
    IsA,
    LearningEvent,
    ObjectRecord,
    Place,
    Policy,
    Word,
)
from teachbot.knowledge.store import policies
from teachbot.knowledge.store.graph import Clock
from teachbot.knowledge.store.records import EXPORT_FORMAT, ROOT_CONCEPT, iso, parse_time
from teachbot.knowledge.store.validation import (
    READABLE_VERSIONS,
    ConceptIn,
    ExportIn,
    ObjectIn,
    Target,
    validate,
)

__all__ = ["READABLE_VERSIONS", "export_data", "import_data"]


def export_data(session: Session) -> dict[str, Any]:
    """The whole memory as JSON-ready data (see :func:`import_data`)."""
    concepts = []
    query = select(Concept).order_by(Concept.id)
    # one query per relation, not one per concept (an export touches every row)
    query = query.options(
        selectinload(Concept.parents),
        selectinload(Concept.properties),
        selectinload(Concept.words),
    )
    for concept in session.scalars(query):
        concepts.append(
            {
                "name": concept.name,
                "kind": concept.kind,
                "origin": concept.origin,
                "created_at": iso(concept.created_at),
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
                        "learned_at": iso(w.learned_at),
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
        for p in session.scalars(select(Place).options(joinedload(Place.parent)).order_by(Place.id))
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
            "first_seen_at": iso(o.first_seen_at),
            "last_seen_at": iso(o.last_seen_at),
            "place": o.place.name if o.place else None,
            "place_source": o.place_source,
            "place_at": iso(o.place_at),
            "taught_by": o.taught_by,
        }
        for o in session.scalars(
            select(ObjectRecord)
            .options(joinedload(ObjectRecord.concept), joinedload(ObjectRecord.place))
            .order_by(ObjectRecord.id)
        )
    ]
    events = [
        {"at": iso(e.at), "speaker": e.speaker, "kind": e.kind, "summary": e.summary}
        for e in session.scalars(select(LearningEvent).order_by(LearningEvent.id))
    ]
    return {
        "format": EXPORT_FORMAT,
        "schema_version": SCHEMA_VERSION,
        "concepts": concepts,
        "places": places,
        "objects": objects,
        "events": events,
        "policies": policies.export_all(session),
    }


def import_data(
    session: Session, clock: Clock, dialect: str, data: Mapping[str, Any], *, replace: bool
) -> dict[str, int]:
    """Check, then load an export in the open transaction (see the module notes).

    Returns
    -------
    dict
        Counts: ``concepts``, ``words``, ``properties``, ``arcs``, ``places``,
        ``objects`` (added), ``objects_updated``, ``events``, ``policies``,
        ``conflicts`` (learned values kept over the export's).

    Raises
    ------
    KnowledgeStoreError
        Not a teachbot export of a readable version.
    ImportRefused
        The export breaks the rules; the message lists every problem.
    """
    export = validate(data, Target() if replace else Target.read(session))
    if replace:
        for table in reversed(Base.metadata.sorted_tables):
            if table.name != "schema_version":
                session.execute(delete(table))
        session.flush()
    counts = dict.fromkeys(
        (
            "concepts",
            "words",
            "properties",
            "arcs",
            "places",
            "objects",
            "objects_updated",
            "events",
            "policies",
            "conflicts",
        ),
        0,
    )
    ids = _merge_concepts(session, clock, export, counts)
    places = _merge_places(session, export, counts)
    _merge_objects(session, clock, export, ids, places, counts, exact=replace)
    _merge_events(session, clock, export, counts, exact=replace)
    _merge_policies(session, clock, export, counts)
    session.flush()
    if replace and dialect == "postgresql":
        # Explicit object ids do not move PostgreSQL's sequence: do it here.
        session.execute(
            text(
                "SELECT setval(pg_get_serial_sequence('objects', 'id'), "
                "COALESCE(MAX(id), 1)) FROM objects"
            )
        )
    return counts


def _merge_concepts(
    session: Session, clock: Clock, export: ExportIn, counts: dict[str, int]
) -> dict[str, int]:
    ids: dict[str, int] = {
        name: cid for cid, name in session.execute(select(Concept.id, Concept.name))
    }
    for item in export.concepts:
        if item.name in ids:
            continue
        concept = Concept(
            name=item.name,
            kind=item.kind,
            origin=item.origin,
            created_at=parse_time(item.created_at, "created_at") or clock(),
            created_by=item.created_by,
        )
        session.add(concept)
        session.flush()
        ids[concept.name] = concept.id
        counts["concepts"] += 1
    words = set(session.execute(select(Word.text, Word.language, Word.concept_id)).all())
    props: dict[tuple[int, str], list[ConceptProperty]] = {}
    for prop in session.scalars(select(ConceptProperty)):
        props.setdefault((prop.concept_id, prop.key), []).append(prop)
    arcs = set(session.execute(select(IsA.child_id, IsA.parent_id)).all())
    for item in export.concepts:
        cid = ids[item.name]
        for word in item.words:
            if (word.text, word.language, cid) in words:
                continue
            words.add((word.text, word.language, cid))
            session.add(
                Word(
                    text=word.text,
                    language=word.language,
                    concept_id=cid,
                    form=word.form,
                    is_synonym=word.is_synonym,
                    origin=word.origin,
                    learned_at=parse_time(word.learned_at, "learned_at"),
                    learned_from=word.learned_from,
                )
            )
            counts["words"] += 1
        for prop in item.properties:
            _merge_property(session, cid, prop.key, prop.value, prop.origin, props, counts)
        _merge_arcs(session, item, cid, ids, arcs, counts)
    session.flush()
    return ids


def _merge_property(
    session: Session,
    cid: int,
    key: str,
    value: str,
    origin: str,
    props: dict[tuple[int, str], list[ConceptProperty]],
    counts: dict[str, int],
) -> None:
    present = props.setdefault((cid, key), [])
    if any(p.value == value for p in present):
        return
    if key in ontology.SINGLE_VALUED and present:
        if any(p.origin != "seed" for p in present) or origin == "seed":
            counts["conflicts"] += 1  # the memory's own learned value wins
            return
        for old in present:
            session.delete(old)
        present.clear()
    row = ConceptProperty(concept_id=cid, key=key, value=value, origin=origin)
    session.add(row)
    present.append(row)
    counts["properties"] += 1


def _merge_arcs(
    session: Session,
    item: ConceptIn,
    cid: int,
    ids: dict[str, int],
    arcs: set[tuple[int, int]],
    counts: dict[str, int],
) -> None:
    root = ids.get(ROOT_CONCEPT)
    added_real = False
    for parent in item.parents:
        arc = (cid, ids[parent])
        if arc[0] == arc[1] or arc in arcs:
            continue
        arcs.add(arc)
        session.add(IsA(child_id=arc[0], parent_id=arc[1]))
        counts["arcs"] += 1
        added_real = added_real or parent != ROOT_CONCEPT
    if added_real and root is not None and ROOT_CONCEPT not in item.parents and (cid, root) in arcs:
        # As in teaching: a real parent makes the catch-all "thing" arc redundant.
        session.execute(delete(IsA).where(IsA.child_id == cid, IsA.parent_id == root))
        arcs.discard((cid, root))


def _merge_places(session: Session, export: ExportIn, counts: dict[str, int]) -> dict[str, Place]:
    places: dict[str, Place] = {p.name: p for p in session.scalars(select(Place))}
    for item in export.places:
        if item.name not in places:
            place = Place(name=item.name, level=item.level, origin=item.origin)
            session.add(place)
            places[place.name] = place
            counts["places"] += 1
    session.flush()
    for item in export.places:
        if item.parent and places[item.name].parent is None:
            places[item.name].parent = places[item.parent]
    return places


def _object_key(type_id: int, colour: str | None, shape: str | None) -> tuple[Any, ...]:
    return (type_id, colour, shape)


def _newer(a: Any, b: Any) -> bool:
    """True if time ``a`` is later than ``b`` (None is oldest); both as aware times."""
    if a is None:
        return False
    if b is None:
        return True
    return parse_time(iso(a), "time") > parse_time(iso(b), "time")  # type: ignore[operator]


def _update_object(record: ObjectRecord, item: ObjectIn, places: dict[str, Place]) -> bool:
    changed = False
    for what in ("size", "appearance_ref", "taught_by"):
        if getattr(record, what) is None and getattr(item, what) is not None:
            setattr(record, what, getattr(item, what))
            changed = True
    last_seen = parse_time(item.last_seen_at, "last_seen_at")
    if _newer(last_seen, record.last_seen_at):
        record.last_seen_at = last_seen
        changed = True
    place_at = parse_time(item.place_at, "place_at")
    if item.place and (record.place is None or _newer(place_at, record.place_at)):
        record.place = places[item.place]
        record.place_source = item.place_source
        record.place_at = place_at
        changed = True
    return changed


def _merge_objects(
    session: Session,
    clock: Clock,
    export: ExportIn,
    ids: dict[str, int],
    places: dict[str, Place],
    counts: dict[str, int],
    *,
    exact: bool,
) -> None:
    known: dict[tuple[Any, ...], ObjectRecord] = {}
    if not exact:
        for record in session.scalars(
            select(ObjectRecord).options(joinedload(ObjectRecord.place)).order_by(ObjectRecord.id)
        ):
            known.setdefault(_object_key(record.concept_id, record.colour, record.shape), record)
    for item in export.objects:
        key = _object_key(ids[item.type], item.colour, item.shape)
        if key in known:
            if _update_object(known[key], item, places):
                counts["objects_updated"] += 1
            continue
        record = ObjectRecord(
            concept_id=ids[item.type],
            colour=item.colour,
            shape=item.shape,
            size=item.size,
            appearance_ref=item.appearance_ref,
            origin=item.origin,
            first_seen_at=parse_time(item.first_seen_at, "first_seen_at") or clock(),
            last_seen_at=parse_time(item.last_seen_at, "last_seen_at"),
            place=places[item.place] if item.place else None,
            place_source=item.place_source,
            place_at=parse_time(item.place_at, "place_at"),
            taught_by=item.taught_by,
        )
        if exact and item.id is not None:
            record.id = int(item.id)
        session.add(record)
        if not exact:
            known[key] = record
        counts["objects"] += 1


def _merge_events(
    session: Session, clock: Clock, export: ExportIn, counts: dict[str, int], *, exact: bool
) -> None:
    seen: set[tuple[Any, ...]] = set()
    if not exact:
        seen = {
            (iso(at), speaker, kind, summary)
            for at, speaker, kind, summary in session.execute(
                select(
                    LearningEvent.at,
                    LearningEvent.speaker,
                    LearningEvent.kind,
                    LearningEvent.summary,
                )
            )
        }
    for item in export.events:
        at = parse_time(item.at, "event time") or clock()
        key = (iso(at), item.speaker, item.kind, item.summary)
        if not exact and key in seen:
            continue
        seen.add(key)
        session.add(
            LearningEvent(at=at, speaker=item.speaker, kind=item.kind, summary=item.summary)
        )
        counts["events"] += 1


def _merge_policies(
    session: Session, clock: Clock, export: ExportIn, counts: dict[str, int]
) -> None:
    for item in export.policies:
        updated = parse_time(item.updated_at, "updated_at")
        present = session.get(Policy, item.name)
        if present is not None and not _newer(updated, present.updated_at):
            continue
        policies.save(session, clock, item.name, item.table, item.meta, at=updated)
        counts["policies"] += 1
