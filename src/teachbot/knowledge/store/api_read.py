"""The reading half of the :class:`~teachbot.knowledge.store.KnowledgeStore` API:
each method opens a read session and asks :mod:`.queries` or the ontology."""

from __future__ import annotations

from teachbot.knowledge import ontology
from teachbot.knowledge.store import queries
from teachbot.knowledge.store.core import StoreCore
from teachbot.knowledge.store.graph import find_concept
from teachbot.knowledge.store.migrations import detect_version
from teachbot.knowledge.store.records import ConceptInfo, ObjectInfo, PlaceAnswer


class ReadingAPI(StoreCore):
    """Questions to the memory; every answer is a plain value or a frozen snapshot."""

    def version(self) -> int:
        """The layout version of the open database."""
        with self._read() as session:
            return detect_version(session)

    def has_concept(self, name: str) -> bool:
        with self._read() as session:
            return find_concept(session, name) is not None

    def concept(self, name: str) -> ConceptInfo | None:
        """A snapshot of one concept, or None if unknown."""
        with self._read() as session:
            return queries.concept_info(session, name)

    def kind_of(self, name: str) -> str | None:
        """The kind of a concept ("type", "colour", "place" ...), or None if unknown."""
        with self._read() as session:
            return queries.kind_of(session, name)

    def concepts(self, *, kind: str | None = None) -> list[str]:
        """Names of all concepts (of one kind), sorted."""
        with self._read() as session:
            return queries.concept_names(session, kind)

    def concept_for_word(self, word: str, language: str) -> str | None:
        """The concept a word names (base names before synonyms), or None."""
        with self._read() as session:
            return queries.concept_for_word(session, word, language)

    def word_for(self, concept: str, language: str, *, form: str | None = None) -> str | None:
        """The name of ``concept`` in ``language``: the requested form if stored,
        else the base (non-synonym) name, else any name."""
        with self._read() as session:
            return queries.word_for(session, concept, language, form)

    def learned_words(self) -> list[tuple[str, str, str]]:
        """``(word, language, concept)`` for every word not from the seed vocabulary
        (what :class:`teachbot.language.Lexicon` takes on top of the seed)."""
        with self._read() as session:
            return queries.learned_words(session)

    def ancestors(self, name: str) -> list[str]:
        with self._read() as session:
            return ontology.ancestors(session, name)

    def is_a(self, name: str, category: str) -> bool:
        """Inheritance question: "is an apple food?"."""
        with self._read() as session:
            return ontology.is_a(session, name, category)

    def kinds_of(
        self, category: str, *, kinds: tuple[str, ...] | None = ("type", "category")
    ) -> list[str]:
        """ "What fruit do you know?": every concept below ``category``."""
        with self._read() as session:
            return ontology.descendants(session, category, kinds=kinds)

    def properties(self, name: str) -> dict[str, list[str]]:
        """Own and inherited properties of a concept (see :func:`ontology.inherited_properties`)."""
        with self._read() as session:
            return ontology.inherited_properties(session, name)

    def place_chain(self, name: str) -> list[str]:
        with self._read() as session:
            return ontology.place_chain(session, name)

    def places(self) -> list[tuple[str, str, str | None]]:
        """``(name, level, parent)`` of every known place."""
        with self._read() as session:
            return queries.places(session)

    def objects(
        self,
        *,
        type: str | None = None,
        colour: str | None = None,
        shape: str | None = None,
        include_subtypes: bool = True,
    ) -> list[ObjectInfo]:
        """Individual objects matching the given slots, most recently placed first.

        ``type`` matches the concept and, with ``include_subtypes``, every
        concept below it ("a fruit" finds the apple).
        """
        with self._read() as session:
            return queries.objects(
                session,
                type=type,
                colour=colour,
                shape=shape,
                include_subtypes=include_subtypes,
            )

    def objects_at(self, place: str) -> list[ObjectInfo]:
        """Remembered objects at ``place`` or at any place inside it ("what is in the
        kitchen?" finds the ball on the table in the kitchen), most recent first."""
        with self._read() as session:
            return queries.objects_at(session, place)

    def where_is(
        self,
        *,
        type: str | None = None,
        colour: str | None = None,
        shape: str | None = None,
    ) -> PlaceAnswer | None:
        """Where the best matching object was last seen or told to be, or None."""
        for info in self.objects(type=type, colour=colour, shape=shape):
            if info.place is not None:
                return PlaceAnswer(
                    object=info,
                    chain=tuple(self.place_chain(info.place)),
                    source=info.place_source,
                    at=info.place_at,
                )
        return None

    def events_since(self, event_id: int = 0) -> list[tuple[int, str, str]]:
        """``(id, kind, summary)`` of learning events after ``event_id``."""
        with self._read() as session:
            return queries.events_since(session, event_id)

    def last_event_id(self) -> int:
        with self._read() as session:
            return queries.last_event_id(session)

    def counts(self) -> dict[str, int]:
        """Row counts per table (for reports and consistency tests)."""
        with self._read() as session:
            return queries.counts(session)

    def check_integrity(self) -> list[str]:
        """Problems found by the database's own checks (empty when consistent).

        SQLite: ``PRAGMA integrity_check`` and ``PRAGMA foreign_key_check``;
        every backend: is-a arcs and words point at existing concepts.
        """
        with self._read() as session:
            return queries.integrity_problems(session, self._db.dialect)
