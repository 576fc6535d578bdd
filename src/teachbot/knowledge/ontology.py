"""Inference over the semantic network: is-a inheritance and place chains.

Seed 000 §2B (Fig. 14.a): "the object ontology provides inheritance
information and defines properties that can be associated with objects".
These functions answer "is an apple food?" (:func:`is_a`), "what fruit do
you know?" (:func:`descendants`) and "what colour is an apple?"
(:func:`inherited_properties`) from the stored arcs. The network is small (a
few hundred concepts), so each call reads the is-a arcs once and walks them in
memory, which is faster than a recursive SQL query and works on every backend.
"""

from __future__ import annotations

from collections import deque

from sqlalchemy import select
from sqlalchemy.orm import Session

from teachbot.knowledge.schema import Concept, ConceptProperty, IsA, Place

#: Properties that hold one value: a nearer definition hides an inherited one
#: (an apple's own colour wins over "fruit" colours). Others accumulate.
SINGLE_VALUED = frozenset({"colour", "shape", "size", "level"})


def _arcs(session: Session) -> tuple[dict[int, list[int]], dict[int, str], dict[str, int]]:
    names = dict(session.execute(select(Concept.id, Concept.name)).all())
    parents: dict[int, list[int]] = {}
    for child, parent in session.execute(select(IsA.child_id, IsA.parent_id)).all():
        parents.setdefault(child, []).append(parent)
    ids = {name: cid for cid, name in names.items()}
    return parents, names, ids


def ancestors(session: Session, name: str) -> list[str]:
    """All concepts ``name`` is a kind of, nearest first (breadth-first), without itself.

    Returns an empty list for an unknown name. Cycles (a user may teach
    "a toy is a ball" after "a ball is a toy") are walked once.
    """
    parents, names, ids = _arcs(session)
    start = ids.get(name)
    if start is None:
        return []
    seen = {start}
    order: list[str] = []
    queue = deque(parents.get(start, []))
    while queue:
        cid = queue.popleft()
        if cid in seen:
            continue
        seen.add(cid)
        order.append(names[cid])
        queue.extend(parents.get(cid, []))
    return order


def is_a(session: Session, name: str, category: str) -> bool:
    """True if ``name`` is ``category`` or inherits from it ("is an apple food?")."""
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
    parents, names, ids = _arcs(session)
    root = ids.get(category)
    if root is None:
        return []
    children: dict[int, list[int]] = {}
    for child, plist in parents.items():
        for parent in plist:
            children.setdefault(parent, []).append(child)
    seen = {root}
    queue = deque(children.get(root, []))
    found: list[int] = []
    while queue:
        cid = queue.popleft()
        if cid in seen:
            continue
        seen.add(cid)
        found.append(cid)
        queue.extend(children.get(cid, []))
    if kinds is not None:
        kind_of = dict(
            session.execute(select(Concept.id, Concept.kind).where(Concept.id.in_(found))).all()
        )
        found = [cid for cid in found if kind_of.get(cid) in kinds]
    return sorted(names[cid] for cid in found)


def inherited_properties(session: Session, name: str) -> dict[str, list[str]]:
    """Properties of ``name`` including those inherited along is-a arcs.

    Single-valued keys (:data:`SINGLE_VALUED`) take the nearest definition;
    others (``used_for`` ...) collect values from the concept and all its
    ancestors, nearest first, without repeats.
    """
    chain = [name, *ancestors(session, name)]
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
    place = session.scalar(select(Place).where(Place.name == name))
    chain: list[str] = []
    seen: set[int] = set()
    while place is not None and place.id not in seen:
        seen.add(place.id)
        chain.append(place.name)
        place = place.parent
    return chain
