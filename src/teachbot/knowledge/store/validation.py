"""The rules a memory import must keep, checked before anything is written.

Each record is converted with a :mod:`msgspec` schema (types, the accepted
kinds, languages, levels and origins, no unknown fields), then the whole
export is checked against the target memory: names are visible, not mere
numbers and at most :data:`~teachbot.knowledge.schema.MAX_NAME` characters
(what the store keeps: anything the robot can hold can be restored, nothing
longer is clipped silently); no duplicates; names of concepts and places are
taken exactly as written (an export holds the stored forms; words are
normalised, as they are looked up); every parent, place and object
type exists; no is-a or place cycle, also together with what the target
already holds. Every problem found is reported, not only the first.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from typing import Any, Literal

import msgspec
from sqlalchemy import select
from sqlalchemy.orm import Session

from teachbot.knowledge.schema import (
    CONCEPT_KINDS,
    MAX_NAME,
    ORIGINS,
    PLACE_LEVELS,
    SCHEMA_VERSION,
    Concept,
    IsA,
    Place,
)
from teachbot.knowledge.store import policies
from teachbot.knowledge.store.errors import ImportRefused, KnowledgeStoreError
from teachbot.knowledge.store.records import (
    EXPORT_FORMAT,
    normalise_word,
    parse_time,
)
from teachbot.knowledge.store.rules import MAX_SLOT, MAX_TAG, MAX_TEXT, name_problem, text_problem

#: Export layouts this program reads (2 lacks ``policies``).
READABLE_VERSIONS = (2, SCHEMA_VERSION)

Kind = Literal[CONCEPT_KINDS]  # type: ignore[valid-type]
Origin = Literal[ORIGINS]  # type: ignore[valid-type]
Level = Literal[PLACE_LEVELS]  # type: ignore[valid-type]
Language = Literal["en", "ar"]
ACCEPTED = {
    "kind": CONCEPT_KINDS,
    "origin": ORIGINS,
    "level": PLACE_LEVELS,
    "language": ("en", "ar"),
    "place_source": ("seen", "told", None),
}


class WordIn(msgspec.Struct, forbid_unknown_fields=True, kw_only=True):
    text: str
    language: Language
    form: str = "base"
    is_synonym: bool = False
    origin: Origin = "import"
    learned_at: str | None = None
    learned_from: str | None = None


class PropertyIn(msgspec.Struct, forbid_unknown_fields=True, kw_only=True):
    key: str
    value: str
    origin: Origin = "import"


class ConceptIn(msgspec.Struct, forbid_unknown_fields=True, kw_only=True):
    name: str
    kind: Kind
    origin: Origin = "import"
    created_at: str | None = None
    created_by: str | None = None
    parents: list[str] = []
    properties: list[PropertyIn] = []
    words: list[WordIn] = []


class PlaceIn(msgspec.Struct, forbid_unknown_fields=True, kw_only=True):
    name: str
    level: Level = "spot"
    origin: Origin = "import"
    parent: str | None = None


class ObjectIn(msgspec.Struct, forbid_unknown_fields=True, kw_only=True):
    id: int | None = None
    type: str
    colour: str | None = None
    shape: str | None = None
    size: str | None = None
    appearance_ref: str | None = None
    origin: Origin = "import"
    first_seen_at: str | None = None
    last_seen_at: str | None = None
    place: str | None = None
    place_source: Literal["seen", "told"] | None = None
    place_at: str | None = None
    taught_by: str | None = None


class EventIn(msgspec.Struct, forbid_unknown_fields=True, kw_only=True):
    at: str | None = None
    speaker: str | None = None
    kind: str
    summary: str


class PolicyIn(msgspec.Struct, forbid_unknown_fields=True, kw_only=True):
    name: str
    table: list[list[float]]
    meta: dict[str, Any] = {}
    updated_at: str | None = None


SECTIONS: dict[str, type[msgspec.Struct]] = {
    "concepts": ConceptIn,
    "places": PlaceIn,
    "objects": ObjectIn,
    "events": EventIn,
    "policies": PolicyIn,
}


@dataclass
class ExportIn:
    """A checked export: typed records with canonical names."""

    concepts: list[ConceptIn] = field(default_factory=list)
    places: list[PlaceIn] = field(default_factory=list)
    objects: list[ObjectIn] = field(default_factory=list)
    events: list[EventIn] = field(default_factory=list)
    policies: list[PolicyIn] = field(default_factory=list)


@dataclass
class Target:
    """What the memory being imported into already holds (empty for a replace)."""

    concepts: set[str] = field(default_factory=set)
    arcs: dict[str, set[str]] = field(default_factory=dict)
    places: set[str] = field(default_factory=set)
    place_parent: dict[str, str] = field(default_factory=dict)

    @classmethod
    def read(cls, session: Session) -> Target:
        names = dict(session.execute(select(Concept.id, Concept.name)).all())
        arcs: dict[str, set[str]] = {}
        for child, parent in session.execute(select(IsA.child_id, IsA.parent_id)):
            if child in names and parent in names:
                arcs.setdefault(names[child], set()).add(names[parent])
        place_names = dict(session.execute(select(Place.id, Place.name)).all())
        parents = {
            place_names[pid]: place_names[parent]
            for pid, parent in session.execute(select(Place.id, Place.parent_id))
            if parent in place_names
        }
        return cls(set(names.values()), arcs, set(place_names.values()), parents)


def _time_problem(value: str | None, what: str) -> str | None:
    try:
        parse_time(value, what)
    except ValueError:
        return f"{what} {value!r} is not an ISO 8601 time (e.g. 2026-01-02T03:04:05+00:00)"
    return None


def _convert(item: Any, cls: type[msgspec.Struct], where: str, problems: list[str]) -> Any:
    try:
        return msgspec.convert(item, cls)
    except msgspec.ValidationError as exc:
        message, _, at = str(exc).partition(" - at `$")
        at = at.rstrip("`")
        problem = f"{where}{at}: {message}"
        leaf = at.rsplit(".", 1)[-1] if at else ""
        if leaf in ACCEPTED:
            problem += f" (accepted: {', '.join(str(a) for a in ACCEPTED[leaf])})"
        problems.append(problem)
        return None


def _find_cycle(edges: Mapping[str, Iterable[str]]) -> list[str] | None:
    """One cycle of the directed graph ``edges`` (as a path a -> ... -> a), or None."""
    state: dict[str, int] = {}  # 1 on the path, 2 done
    for start in list(edges):
        if state.get(start):
            continue
        stack: list[tuple[str, Iterable[str]]] = [(start, iter(edges.get(start, ())))]
        path = [start]
        state[start] = 1
        while stack:
            node, children = stack[-1]
            child = next(iter(children), None)  # type: ignore[call-overload]
            if child is None:
                state[node] = 2
                stack.pop()
                path.pop()
                continue
            if state.get(child) == 1:
                return [*path[path.index(child) :], child]
            if not state.get(child):
                state[child] = 1
                path.append(child)
                stack.append((child, iter(edges.get(child, ()))))
    return None


def _envelope(data: Any) -> None:
    if not isinstance(data, Mapping) or data.get("format") != EXPORT_FORMAT:
        got = data.get("format") if isinstance(data, Mapping) else type(data).__name__
        raise KnowledgeStoreError(
            f"not a teachbot memory export (expected format {EXPORT_FORMAT!r}, got {got!r})"
        )
    if data.get("schema_version") not in READABLE_VERSIONS:
        raise KnowledgeStoreError(
            f"memory export has schema_version {data.get('schema_version')!r}; "
            f"this teachbot reads {READABLE_VERSIONS}"
        )
    unknown = set(data) - {"format", "schema_version", *SECTIONS}
    if unknown:
        raise ImportRefused(
            [f"unknown section(s) {sorted(unknown)} (accepted: {', '.join(SECTIONS)})"]
        )


def _check_concepts(export: ExportIn, target: Target, problems: list[str]) -> None:
    seen: set[str] = set()
    for i, concept in enumerate(export.concepts):
        where = f"concepts[{i}]"
        if problem := name_problem(concept.name, f"{where}.name"):
            problems.append(problem)
            continue
        if concept.name in seen:
            problems.append(f"{where}: concept {concept.name!r} is listed twice")
        seen.add(concept.name)
    known = seen | target.concepts
    for i, concept in enumerate(export.concepts):
        where = f"concepts[{i}] ({concept.name!r})"
        for j, parent in enumerate(concept.parents):
            if problem := name_problem(parent, f"{where}.parents[{j}]"):
                problems.append(problem)
            elif parent not in known:
                problems.append(f"{where}: parent {parent!r} is neither in the export nor known")
        words: set[tuple[str, str]] = set()
        for j, word in enumerate(concept.words):
            if problem := name_problem(word.text, f"{where}.words[{j}].text"):
                problems.append(problem)
                continue
            word.text = normalise_word(word.text, word.language)
            if (word.text, word.language) in words:
                problems.append(
                    f"{where}.words[{j}]: the word {word.text!r} ({word.language}) is listed twice"
                )
            words.add((word.text, word.language))
            for what, value in (("form", word.form), ("learned_from", word.learned_from)):
                limit = MAX_TAG if what == "form" else MAX_NAME
                if problem := text_problem(value, f"{where}.words[{j}].{what}", limit):
                    problems.append(problem)
            if problem := _time_problem(word.learned_at, f"{where}.words[{j}].learned_at"):
                problems.append(problem)
        pairs: set[tuple[str, str]] = set()
        for j, prop in enumerate(concept.properties):
            for what, value, limit in (
                ("key", prop.key, MAX_SLOT),
                ("value", prop.value, MAX_NAME),
            ):
                if not value.strip():
                    problems.append(f"{where}.properties[{j}].{what} is empty")
                elif problem := text_problem(value, f"{where}.properties[{j}].{what}", limit):
                    problems.append(problem)
            if (prop.key, prop.value) in pairs:
                problems.append(f"{where}.properties[{j}]: {prop.key}={prop.value} is listed twice")
            pairs.add((prop.key, prop.value))
        if problem := _time_problem(concept.created_at, f"{where}.created_at"):
            problems.append(problem)
        if problem := text_problem(concept.created_by, f"{where}.created_by", MAX_NAME):
            problems.append(problem)
    arcs = {name: set(parents) for name, parents in target.arcs.items()}
    for concept in export.concepts:
        arcs.setdefault(concept.name, set()).update(p for p in concept.parents if p != concept.name)
    if cycle := _find_cycle(arcs):
        problems.append(
            f"is-a cycle: {' is a '.join(cycle)} (a concept cannot be a kind of itself)"
        )


def _check_places(export: ExportIn, target: Target, problems: list[str]) -> None:
    seen: set[str] = set()
    for i, place in enumerate(export.places):
        if problem := name_problem(place.name, f"places[{i}].name"):
            problems.append(problem)
            continue
        if place.name in seen:
            problems.append(f"places[{i}]: place {place.name!r} is listed twice")
        seen.add(place.name)
    known = seen | target.places
    parents = dict(target.place_parent)
    for i, place in enumerate(export.places):
        if place.parent is None:
            continue
        if problem := name_problem(place.parent, f"places[{i}].parent"):
            problems.append(problem)
            continue
        if place.parent not in known:
            problems.append(
                f"places[{i}] ({place.name!r}): parent place {place.parent!r} is unknown"
            )
        elif place.parent == place.name:
            problems.append(f"places[{i}]: place {place.name!r} cannot be inside itself")
        else:
            parents.setdefault(place.name, place.parent)  # a merge keeps the target's parent
    if cycle := _find_cycle({child: [parent] for child, parent in parents.items()}):
        problems.append(f"place cycle: {' is in '.join(cycle)} (a place cannot contain itself)")


def _check_objects(export: ExportIn, target: Target, problems: list[str]) -> None:
    concepts = target.concepts | {c.name for c in export.concepts}
    places = target.places | {p.name for p in export.places}
    for i, obj in enumerate(export.objects):
        where = f"objects[{i}]"
        if problem := name_problem(obj.type, f"{where}.type"):
            problems.append(problem)
        elif obj.type not in concepts:
            problems.append(f"{where}: object type {obj.type!r} is neither in the export nor known")
        for what in ("colour", "shape", "size"):
            value = getattr(obj, what)
            if value is not None and (
                problem := name_problem(value, f"{where}.{what}", limit=MAX_SLOT)
            ):
                problems.append(problem)
        if obj.place is not None:
            if problem := name_problem(obj.place, f"{where}.place"):
                problems.append(problem)
            elif obj.place not in places:
                problems.append(f"{where}: place {obj.place!r} is not in the export's places")
        for what in ("first_seen_at", "last_seen_at", "place_at"):
            if problem := _time_problem(getattr(obj, what), f"{where}.{what}"):
                problems.append(problem)
        for what in ("appearance_ref", "taught_by"):
            if problem := text_problem(getattr(obj, what), f"{where}.{what}", MAX_NAME):
                problems.append(problem)


def _check_events_and_policies(export: ExportIn, problems: list[str]) -> None:
    for i, event in enumerate(export.events):
        if not event.kind.strip():
            problems.append(f"events[{i}].kind is empty")
        for what, value, limit in (
            ("kind", event.kind, MAX_TAG),
            ("summary", event.summary, MAX_TEXT),
            ("speaker", event.speaker, MAX_NAME),
        ):
            if problem := text_problem(value, f"events[{i}].{what}", limit):
                problems.append(problem)
        if problem := _time_problem(event.at, f"events[{i}].at"):
            problems.append(problem)
    names: set[str] = set()
    for i, policy in enumerate(export.policies):
        try:
            policies.check_name(policy.name)
            policies.check_table(policy.table)
            policies.check_meta(policy.meta)
        except KnowledgeStoreError as exc:
            problems.append(f"policies[{i}]: {exc}")
        if policy.name in names:
            problems.append(f"policies[{i}]: policy {policy.name!r} is listed twice")
        names.add(policy.name)
        if problem := _time_problem(policy.updated_at, f"policies[{i}].updated_at"):
            problems.append(problem)


def validate(data: Any, target: Target) -> ExportIn:
    """The checked export, or :class:`ImportRefused` listing every problem.

    Raises
    ------
    KnowledgeStoreError
        Not a teachbot export, or an unknown layout version.
    ImportRefused
        Any record breaks a rule (all problems are listed).
    """
    _envelope(data)
    problems: list[str] = []
    export = ExportIn()
    for section, cls in SECTIONS.items():
        items = data.get(section, [])
        if not isinstance(items, list):
            problems.append(f"{section} must be a list, got {type(items).__name__}")
            continue
        for i, item in enumerate(items):
            converted = _convert(item, cls, f"{section}[{i}]", problems)
            if converted is not None:
                getattr(export, section).append(converted)
    if problems:  # names and links are only checked on well-typed records
        raise ImportRefused(
            problems, note="names, links and cycles are checked once every record is well-formed"
        )
    _check_concepts(export, target, problems)
    _check_places(export, target, problems)
    _check_objects(export, target, problems)
    _check_events_and_policies(export, problems)
    if problems:
        raise ImportRefused(problems)
    return export
