"""Read questions on an open session; each returns plain values or snapshots."""

from __future__ import annotations

from sqlalchemy import func, select, text
from sqlalchemy.orm import Session, joinedload

from teachbot.knowledge import ontology
from teachbot.knowledge.schema import (
    Base,
    Concept,
    IsA,
    LearningEvent,
    ObjectRecord,
    Place,
    Word,
    clip_name,
)
from teachbot.knowledge.store.graph import find_concept, object_info
from teachbot.knowledge.store.records import ConceptInfo, ObjectInfo, WordInfo, iso, normalise_word


def concept_info(session: Session, name: str) -> ConceptInfo | None:
    concept = find_concept(session, name)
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
                iso(w.learned_at),
                w.learned_from,
            )
            for w in sorted(concept.words, key=lambda w: w.id)
        ),
    )


def kind_of(session: Session, name: str) -> str | None:
    return session.scalar(select(Concept.kind).where(Concept.name == clip_name(name)))


def concept_names(session: Session, kind: str | None) -> list[str]:
    query = select(Concept.name).order_by(Concept.name)
    if kind is not None:
        query = query.where(Concept.kind == kind)
    return list(session.scalars(query))


def concept_for_word(session: Session, word: str, language: str) -> str | None:
    row = session.execute(
        select(Concept.name)
        .join(Word, Word.concept_id == Concept.id)
        .where(Word.text == normalise_word(word, language), Word.language == language)
        .order_by(Word.is_synonym, Word.id)
    ).first()
    return row[0] if row else None


def word_for(session: Session, concept: str, language: str, form: str | None) -> str | None:
    rows = session.execute(
        select(Word.text, Word.form, Word.is_synonym)
        .join(Concept, Concept.id == Word.concept_id)
        .where(Concept.name == clip_name(concept), Word.language == language)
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


def learned_words(session: Session) -> list[tuple[str, str, str]]:
    rows = session.execute(
        select(Word.text, Word.language, Concept.name)
        .join(Concept, Concept.id == Word.concept_id)
        .where(Word.origin != "seed")
        .order_by(Word.id)
    ).all()
    return [(str(a), str(b), str(c)) for a, b, c in rows]


def places(session: Session) -> list[tuple[str, str, str | None]]:
    return [
        (p.name, p.level, p.parent.name if p.parent else None)
        for p in session.scalars(select(Place).order_by(Place.name))
    ]


def _recent_first(infos: list[ObjectInfo]) -> list[ObjectInfo]:
    return sorted(infos, key=lambda o: (o.place_at or "", o.id), reverse=True)


def objects(
    session: Session,
    *,
    type: str | None,
    colour: str | None,
    shape: str | None,
    include_subtypes: bool,
) -> list[ObjectInfo]:
    query = select(ObjectRecord).options(
        joinedload(ObjectRecord.concept), joinedload(ObjectRecord.place)
    )
    if type is not None:
        names = [clip_name(type)]
        if include_subtypes:
            names += ontology.descendants(session, type)
        query = query.join(Concept, Concept.id == ObjectRecord.concept_id).where(
            Concept.name.in_(names)
        )
    if colour is not None:
        query = query.where(ObjectRecord.colour == colour)
    if shape is not None:
        query = query.where(ObjectRecord.shape == shape)
    return _recent_first([object_info(r) for r in session.scalars(query).all()])


def objects_at(session: Session, place: str) -> list[ObjectInfo]:
    parents = dict(session.execute(select(Place.id, Place.parent_id)).all())
    root = session.scalar(select(Place.id).where(Place.name == clip_name(place)))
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
    return _recent_first([object_info(r) for r in records])


def events_since(session: Session, event_id: int) -> list[tuple[int, str, str]]:
    rows = session.execute(
        select(LearningEvent.id, LearningEvent.kind, LearningEvent.summary)
        .where(LearningEvent.id > event_id)
        .order_by(LearningEvent.id)
    ).all()
    return [(int(a), str(b), str(c)) for a, b, c in rows]


def last_event_id(session: Session) -> int:
    return int(session.scalar(select(func.max(LearningEvent.id))) or 0)


def counts(session: Session) -> dict[str, int]:
    return {
        table.name: int(session.scalar(select(func.count()).select_from(table)) or 0)
        for table in Base.metadata.sorted_tables
    }


def integrity_problems(session: Session, dialect: str) -> list[str]:
    """SQLite: ``PRAGMA integrity_check`` and ``foreign_key_check``; every backend:
    is-a arcs point at existing concepts."""
    problems: list[str] = []
    if dialect == "sqlite":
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
