"""The teaching half of the :class:`~teachbot.knowledge.store.KnowledgeStore` API:
each method is one transaction around a function of :mod:`.writes`."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from teachbot.knowledge.store import writes
from teachbot.knowledge.store.core import StoreCore


class TeachingAPI(StoreCore):
    """Updates of the network and the object memory."""

    def add_concept(
        self,
        name: str,
        *,
        kind: str = "type",
        parents: Sequence[str] = (),
        properties: Mapping[str, str | Sequence[str]] | None = None,
        words: Sequence[tuple[str, str]] = (),
        speaker: str | None = None,
        origin: str = "dialogue",
    ) -> bool:
        """Add (or extend) a concept: is-a parents, properties and names.

        Parameters
        ----------
        name : str
            Canonical name (English lemma for types).
        parents : sequence of str
            Concepts it is a kind of; unknown parents are created as categories.
            A parent that is already below ``name`` is refused (a cycle).
        properties : mapping
            ``key -> value`` or ``key -> [values]`` (colour, shape, size, used_for ...).
        words : sequence of (word, language)
            Names to store as learned words.

        Returns
        -------
        bool
            True if the concept was new.
        """
        with self.transaction() as session:
            return writes.add_concept(
                session,
                self.clock,
                name,
                kind=kind,
                parents=parents,
                properties=properties,
                words=words,
                speaker=speaker,
                origin=origin,
            )

    def add_word(
        self,
        word: str,
        language: str,
        concept: str,
        *,
        form: str = "synonym",
        speaker: str | None = None,
        origin: str = "dialogue",
    ) -> bool:
        """Store ``word`` (in ``language``) as a name of ``concept``; True if new.

        Raises
        ------
        ValueError
            For an unknown language or concept, or an empty word.
        """
        with self.transaction() as session:
            return writes.add_word(
                session,
                self.clock,
                word,
                language,
                concept,
                form=form,
                speaker=speaker,
                origin=origin,
            )

    def add_place(
        self,
        name: str,
        *,
        parent: str | None = None,
        level: str | None = None,
        speaker: str | None = None,
    ) -> None:
        """Add a place or file it under a containing place ("the table is in the kitchen")."""
        with self.transaction() as session:
            writes.add_place(session, self.clock, name, parent=parent, level=level, speaker=speaker)

    def record_object(
        self,
        type: str,
        *,
        colour: str | None = None,
        shape: str | None = None,
        size: str | None = None,
        appearance_ref: str | None = None,
        place: str | None = None,
        place_source: str = "seen",
        speaker: str | None = None,
        origin: str = "dialogue",
    ) -> int:
        """Remember one individual object (the one in view when taught). Returns its id.

        An object of the same type, colour and shape already stored is updated
        (seen again) rather than duplicated.
        """
        with self.transaction() as session:
            return writes.record_object(
                session,
                self.clock,
                type,
                colour=colour,
                shape=shape,
                size=size,
                appearance_ref=appearance_ref,
                place=place,
                place_source=place_source,
                speaker=speaker,
                origin=origin,
            )

    def set_place(
        self,
        place: str,
        *,
        type: str | None = None,
        colour: str | None = None,
        shape: str | None = None,
        container: str | None = None,
        source: str = "told",
        speaker: str | None = None,
    ) -> int:
        """Store where an object is ("the ball is in the kitchen"); returns the object id.

        The best matching remembered object is moved; if none matches, a new
        object of that type is remembered there. ``container`` files the
        place under a larger one ("on the table in the kitchen").
        """
        with self.transaction() as session:
            return writes.set_place(
                session,
                self.clock,
                place,
                type=type,
                colour=colour,
                shape=shape,
                container=container,
                source=source,
                speaker=speaker,
            )
