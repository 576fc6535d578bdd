"""Inference over the semantic network: is-a inheritance and place chains.

Seed 000 §2B (Fig. 14.a): "the object ontology provides inheritance
information and defines properties that can be associated with objects".
These functions answer "is an apple food?" (:func:`is_a`), "what fruit do
you know?" (:func:`descendants`) and "what colour is an apple?"
(:func:`inherited_properties`) from the stored arcs, with recursive SQL
queries that SQLite and PostgreSQL both run.
"""

from __future__ import annotations

from sqlalchemy import select, text
from sqlalchemy.orm import Session

from teachbot.knowledge.schema import Concept, ConceptProperty, Place, clip_name

#: Properties that hold one value: a nearer definition hides an inherited one
#: (an apple's own colour wins over "fruit" colours). Others accumulate.
SINGLE_VALUED = frozenset({"colour", "shape", "size", "level"})


#: Deepest is-a chain followed; also what stops a cycle a user taught
#: ("a toy is a ball" after "a ball is a toy").
MAX_DEPTH = 32

_ANCESTORS = text(
    """
    WITH RECURSIVE up(id, depth) AS (
        SELECT p.parent_id, 1 FROM concept_parents p
        JOIN concepts c ON c.id = p.child_id WHERE c.name = :name
        UNION
        SELECT p.parent_id, up.depth + 1 FROM concept_parents p
        JOIN up ON p.child_id = up.id WHERE up.depth < :max_depth
    )
    SELECT c.name, MIN(up.depth) AS depth FROM up JOIN concepts c ON c.id = up.id
    WHERE c.name != :name
    GROUP BY c.name ORDER BY depth, c.name
    """
)

_DESCENDANTS = text(
    """
    WITH RECURSIVE down(id, depth) AS (
        SELECT p.child_id, 1 FROM concept_parents p
        JOIN concepts c ON c.id = p.parent_id WHERE c.name = :name
        UNION
        SELECT p.child_id, down.depth + 1 FROM concept_parents p
        JOIN down ON p.parent_id = down.id WHERE down.depth < :max_depth
    )
    SELECT DISTINCT c.name, c.kind FROM down JOIN concepts c ON c.id = down.id
    WHERE c.name != :name ORDER BY c.name
    """
)


def ancestors(session: Session, name: str) -> list[str]:
    """All concepts ``name`` is a kind of, nearest first, without itself.

    One recursive SQL query (``WITH RECURSIVE``, on SQLite and PostgreSQL
    alike); measured faster than reading all arcs and walking them in Python
    (``benchmarks/bench_knowledge.py``). Returns ``[]`` for an unknown name;
    cycles are cut at :data:`MAX_DEPTH`.
    """
    rows = session.execute(_ANCESTORS, {"name": clip_name(name), "max_depth": MAX_DEPTH}).all()
    return [row[0] for row in rows]


def is_a(session: Session, name: str, category: str) -> bool:
    """True if ``name`` is ``category`` or inherits from it ("is an apple food?")."""
    name, category = clip_name(name), clip_name(category)
    return name == category or category in ancestors(session, name)


def descendants(
    session: Session, category: str, *, kinds: tuple[str, ...] | None = None
) -> list[str]:
    """All concepts that are a kind of ``category`` ("what fruit do you know?").

    Parameters
    ----------
    category : str
        Canonical concept name.
    kinds : tuple of str, optional
        Keep only concepts of these kinds (e.g. ``("type",)``); default all.

    Returns
    -------
    list of str
        Sorted names, ``category`` itself excluded.
    """
    rows = session.execute(
        _DESCENDANTS, {"name": clip_name(category), "max_depth": MAX_DEPTH}
    ).all()
    return [name for name, kind in rows if kinds is None or kind in kinds]


def inherited_properties(session: Session, name: str) -> dict[str, list[str]]:
    """Properties of ``name`` including those inherited along is-a arcs.

    Single-valued keys (:data:`SINGLE_VALUED`) take the nearest definition;
    others (``used_for`` ...) collect values from the concept and all its
    ancestors, nearest first, without repeats.
    """
    chain = [clip_name(name), *ancestors(session, name)]
    rows = session.execute(
        select(Concept.name, ConceptProperty.key, ConceptProperty.value)
        .join(ConceptProperty, ConceptProperty.concept_id == Concept.id)
        .where(Concept.name.in_(chain))
        .order_by(ConceptProperty.id)
    ).all()
    by_concept: dict[str, list[tuple[str, str]]] = {}
    for cname, key, value in rows:
        by_concept.setdefault(cname, []).append((key, value))
    result: dict[str, list[str]] = {}
    for cname in chain:
        own: dict[str, list[str]] = {}
        for key, value in by_concept.get(cname, []):
            own.setdefault(key, []).append(value)
        for key, values in own.items():
            if key in SINGLE_VALUED:
                result.setdefault(key, values)
            else:
                bucket = result.setdefault(key, [])
                bucket.extend(v for v in values if v not in bucket)
    return result


def place_chain(session: Session, name: str) -> list[str]:
    """A place and the places that contain it, innermost first (spot, furniture, room).

    Returns ``[]`` for an unknown place; a containment cycle is cut where it repeats.
    """
    place = session.scalar(select(Place).where(Place.name == clip_name(name)))
    chain: list[str] = []
    seen: set[int] = set()
    while place is not None and place.id not in seen:
        seen.add(place.id)
        chain.append(place.name)
        place = place.parent
    return chain
