"""Memory export and import as JSON-ready data (``format: teachbot-memory``)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from sqlalchemy import delete, select, text
from sqlalchemy.orm import Session

from teachbot.knowledge.schema import (
    SCHEMA_VERSION,
    Base,
    Concept,
    ConceptProperty,
    IsA,
    LearningEvent,
    ObjectRecord,
    Place,
    Word,
)
from teachbot.knowledge.store.graph import Clock
from teachbot.knowledge.store.records import EXPORT_FORMAT, iso, parse_time

#: Export layouts this program reads (2 lacks ``policies``).
READABLE_VERSIONS = (2, SCHEMA_VERSION)


def export_data(session: Session) -> dict[str, Any]:
    """The whole memory as JSON-ready data (see :meth:`import_data`)."""
    concepts = []
    for concept in session.scalars(select(Concept).order_by(Concept.id)):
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
            "first_seen_at": iso(o.first_seen_at),
            "last_seen_at": iso(o.last_seen_at),
            "place": o.place.name if o.place else None,
            "place_source": o.place_source,
            "place_at": iso(o.place_at),
            "taught_by": o.taught_by,
        }
        for o in session.scalars(select(ObjectRecord).order_by(ObjectRecord.id))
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
    }


def import_data(
    session: Session, clock: Clock, dialect: str, data: Mapping[str, Any], *, replace: bool
) -> dict[str, int]:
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
    if data.get("schema_version") not in READABLE_VERSIONS:
        raise ValueError(
            f"memory export has schema_version {data.get('schema_version')!r}; "
            f"this teachbot reads {READABLE_VERSIONS}"
        )
    added = {"concepts": 0, "words": 0, "places": 0, "objects": 0, "events": 0}
    try:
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
                created_at=parse_time(item.get("created_at"), "created_at") or clock(),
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
                        learned_at=parse_time(word.get("learned_at"), "learned_at"),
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
                        f"memory import: parent {parent!r} of {item['name']!r} is not in the export"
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
                first_seen_at=parse_time(item.get("first_seen_at"), "first_seen_at") or clock(),
                last_seen_at=parse_time(item.get("last_seen_at"), "last_seen_at"),
                place=places.get(item["place"]) if item.get("place") else None,
                place_source=item.get("place_source"),
                place_at=parse_time(item.get("place_at"), "place_at"),
                taught_by=item.get("taught_by"),
            )
            if replace and item.get("id") is not None:
                record.id = int(item["id"])
            session.add(record)
            added["objects"] += 1
        for item in data.get("events", []):
            session.add(
                LearningEvent(
                    at=parse_time(item.get("at"), "event time") or clock(),
                    speaker=item.get("speaker"),
                    kind=item["kind"],
                    summary=item["summary"],
                )
            )
            added["events"] += 1
        session.flush()
        if replace and dialect == "postgresql":
            # Explicit object ids do not move PostgreSQL's sequence: do it here.
            session.execute(
                text(
                    "SELECT setval(pg_get_serial_sequence('objects', 'id'), "
                    "COALESCE(MAX(id), 1)) FROM objects"
                )
            )
    except (KeyError, TypeError) as exc:
        raise ValueError(f"memory import: malformed export ({type(exc).__name__}: {exc})") from exc
    return added
