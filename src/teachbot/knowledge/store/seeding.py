"""Seeding the network from the starting vocabulary (on every open).

Missing seed concepts and words are added, so a grown vocabulary reaches old
databases; nothing learned is overwritten.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from typing import Any

from sqlalchemy import select
from sqlalchemy.orm import Session

from teachbot.knowledge.schema import Concept, ConceptProperty, IsA, Word
from teachbot.knowledge.store.graph import Clock, ensure_place
from teachbot.knowledge.store.records import ROOT_CONCEPT, as_list, normalise_word

_AR_FORMS = ("masculine", "feminine", "plural", "variant")


@dataclass
class SeedEntry:
    """One vocabulary entry as the store reads it."""

    concept: str
    kind: str
    words: list[tuple[str, str, str]]  # (text, language, form)
    parents: list[str] = field(default_factory=list)
    properties: list[tuple[str, str]] = field(default_factory=list)


def seed_entries(vocabulary: Iterable[Any]) -> list[SeedEntry]:
    """Read ``VocabularyEntry``-like records (attributes concept, kind, en, ar,
    parents, properties) in a tolerant way: ``en``/``ar`` may be one word, a
    sequence (the first is the base form; Arabic further forms are read as
    masculine, feminine, plural) or a mapping ``form -> word``."""
    entries = []
    for item in vocabulary:
        words: list[tuple[str, str, str]] = []
        for language in ("en", "ar"):
            raw = getattr(item, language, None)
            if isinstance(raw, Mapping):
                for form, value in raw.items():
                    for one in as_list(value):
                        words.append((str(one), language, str(form)))
                continue
            for index, one in enumerate(as_list(raw)):
                if language == "ar" and getattr(item, "kind", "") == "colour" and index:
                    form = _AR_FORMS[min(index, len(_AR_FORMS) - 1)]
                elif language == "ar" and getattr(item, "kind", "") == "colour":
                    form = "masculine"
                else:
                    form = "base" if index == 0 else "synonym"
                words.append((str(one), language, form))
        props = []
        for pair in as_list(getattr(item, "properties", None)):
            key, value = pair
            for one in as_list(value):
                props.append((str(key), str(one)))
        entries.append(
            SeedEntry(
                concept=str(item.concept),
                kind=str(getattr(item, "kind", "type")),
                words=words,
                parents=[str(p) for p in as_list(getattr(item, "parents", None))],
                properties=props,
            )
        )
    return entries


def default_vocabulary() -> list[Any]:
    from teachbot.knowledge.vocabulary import SEED_VOCABULARY

    return list(SEED_VOCABULARY)


def seed(session: Session, clock: Clock, vocabulary: list[SeedEntry]) -> None:
    """Add what of ``vocabulary`` the database lacks, in the open transaction."""
    existing = {name: cid for cid, name in session.execute(select(Concept.id, Concept.name))}
    now = clock()
    fresh = [v for v in vocabulary if v.concept not in existing]
    for vocab in fresh:
        concept = Concept(name=vocab.concept, kind=vocab.kind, origin="seed", created_at=now)
        session.add(concept)
        session.flush()
        existing[vocab.concept] = concept.id
    if ROOT_CONCEPT not in existing:
        root = Concept(name=ROOT_CONCEPT, kind="category", origin="seed", created_at=now)
        session.add(root)
        session.flush()
        existing[ROOT_CONCEPT] = root.id
    known_words = set(session.execute(select(Word.text, Word.language, Word.concept_id)).all())
    for vocab in vocabulary:
        # Seed words an older vocabulary lacked reach old databases too.
        cid = existing[vocab.concept]
        for word, language, form in vocab.words:
            stored = normalise_word(word, language)
            if stored and (stored, language, cid) not in known_words:
                known_words.add((stored, language, cid))
                session.add(
                    Word(
                        text=stored,
                        language=language,
                        concept_id=cid,
                        form=form,
                        is_synonym=form == "synonym",
                        origin="seed",
                    )
                )
    for vocab in fresh:
        cid = existing[vocab.concept]
        for parent in vocab.parents or (
            [ROOT_CONCEPT] if vocab.kind in ("type", "category") else []
        ):
            if parent not in existing:
                extra = Concept(name=parent, kind="category", origin="seed", created_at=now)
                session.add(extra)
                session.flush()
                existing[parent] = extra.id
                session.add(IsA(child_id=extra.id, parent_id=existing[ROOT_CONCEPT]))
            if existing[parent] != cid:
                session.add(IsA(child_id=cid, parent_id=existing[parent]))
        for key, value in dict.fromkeys(vocab.properties):
            session.add(ConceptProperty(concept_id=cid, key=key, value=value, origin="seed"))
    session.flush()
    lineage = {v.concept: (dict(v.properties).get("level", ""), v.parents) for v in fresh}
    for vocab in fresh:
        if vocab.kind == "place":
            ensure_place(session, vocab.concept, origin="seed", vocab_parents=lineage)
    session.flush()
