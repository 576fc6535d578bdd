"""Speaking: the session's phrasing of objects, nouns and action results.

:class:`Speaking` renders reply templates (:mod:`teachbot.dialogue.replies`)
in the turn's language, names objects in view and says what came of an
action -- from its :class:`~teachbot.types.ActionResult` only, so a reply
never claims what did not happen.
"""

from __future__ import annotations

from teachbot.dialogue import replies
from teachbot.dialogue.phrasing import Noun, Phrasing
from teachbot.dialogue.ports import SeenObject
from teachbot.dialogue.reading import Reading
from teachbot.language import english
from teachbot.types import ActionResult, ObjectDescription

__all__ = ["Speaking"]


class Speaking(Reading):
    """Phrasing for the session (mixed into :class:`~teachbot.dialogue.session.Session`)."""

    language: str
    #: The user's own English noun per concept ("mug" for cup), kept for replies.
    user_words: dict[str, str]

    @property
    def phrasing(self) -> Phrasing:
        return Phrasing(self.language, self.name_of, self.lexicon)

    def noun(
        self,
        type: str | None = None,
        shape: str | None = None,
        word: str | None = None,
        plural: bool = False,
    ) -> Noun:
        """The noun a reply is about (for agreement): the type, else the shape."""
        return self.phrasing.noun(type or shape, word=word, plural=plural)

    def say(self, key: str, noun: Noun | None = None, **fields: object) -> str:
        """Render ``key`` with agreement fields for ``noun`` (the noun under discussion)."""
        agreement = self.phrasing.agreement(noun)
        for name, value in agreement.items():
            fields.setdefault(name, value)
        return replies.render(key, self.language, **fields)

    def phrase(
        self,
        *,
        type: str | None = None,
        colour: str | None = None,
        shape: str | None = None,
        word: str | None = None,
        definite: bool = False,
        article: bool = True,
    ) -> str:
        """A noun phrase ("the red ball" / الكرة الحمراء) in the turn's language."""
        if word is None and type is not None and self.language == "en":
            word = self.user_words.get(type)
        word = self.singular(word, type)
        return self.phrasing.noun_phrase(
            type=type, colour=colour, shape=shape, word=word, definite=definite, article=article
        )

    def desc_phrase(self, desc: ObjectDescription, *, definite: bool = True) -> str:
        return self.phrase(
            type=desc.type, colour=desc.colour, shape=desc.shape, word=desc.word, definite=definite
        )

    def desc_noun(self, desc: ObjectDescription) -> Noun:
        return self.noun(desc.type, desc.shape, desc.word)

    def concept_name(self, concept: str) -> str:
        return self.name_of(concept, self.language) or concept.replace("_", " ")

    def singular(self, word: str | None, concept: str | None) -> str | None:
        """ "balls" for a ball -> "ball": one object is phrased in the singular
        ("a red ball", not "a red balls"); other own words stay as they are."""
        if not word or concept is None:
            return word
        if self.language == "ar":
            plural = getattr(self.lexicon, "plural", None)
            try:
                is_plural = plural is not None and plural(concept, "ar") == word
            except (KeyError, ValueError):
                is_plural = False
            return None if is_plural else word  # كرات -> the concept's own singular noun
        names = {concept, self.name_of(concept, "en")}
        return next((c for c in english.inflection_candidates(word) if c in names), word)

    def remember_word(self, concept: str, word: str | None) -> None:
        """Keep the user's own noun for ``concept`` ("my mug") for later replies."""
        word = self.singular(word, concept)
        if word and self.language == "en" and word != self.name_of(concept, "en"):
            self.user_words[concept] = word

    # ------------------------------------------------------------------ objects in view

    def seen_type(self, obj: SeenObject) -> str | None:
        """What an object in view is: its learned label, else the 3-D kind perception gave."""
        label = self.view.recognise(obj)
        return label[0] if label else self.view.kind_concept(obj)

    def seen_word(self, obj: SeenObject, type: str | None) -> str | None:
        """The English noun for ``obj`` as ``type``: the user's word, else the kind
        perception gave when it names the type differently ("mug" for cup)."""
        if type is None or self.language != "en":
            return None
        if type in self.user_words:
            return self.user_words[type]
        if (
            obj.kind
            and self.view.kind_concept(obj) == type
            and obj.kind != self.name_of(type, "en")
        ):
            return obj.kind
        return None

    def seen_phrase(self, obj: SeenObject, *, definite: bool = False) -> str:
        type = self.seen_type(obj)
        return self.phrase(
            type=type,
            colour=obj.colour,
            shape=obj.shape,
            word=self.seen_word(obj, type),
            definite=definite,
        )

    def seen_noun(self, obj: SeenObject) -> Noun:
        return self.noun(self.seen_type(obj), obj.shape)

    def where_in_view(self, obj: SeenObject) -> str:
        """Where ``obj`` is ("on the left, left of the blue cube")."""
        x = obj.position[0]
        key = "left" if x < 0.4 else "right" if x > 0.6 else "centre"
        where = replies.POSITIONS[key][self.language]
        others = [o for o in self.view.visible() if o.id != obj.id]
        if others:
            nearest = min(
                others, key=lambda o: abs(o.position[0] - x) + abs(o.position[1] - obj.position[1])
            )
            side = "left_of" if x < nearest.position[0] else "right_of"
            other = self.seen_phrase(nearest, definite=True)
            sep = ", " if self.language == "en" else "، "
            where += sep + replies.POSITIONS[side][self.language].format(other=other)
        return where

    # ------------------------------------------------------------------ actions

    def action_reply(
        self,
        result: ActionResult,
        done_key: str,
        *,
        phrase: str,
        noun: Noun | None,
        verb: str,
        **fields: object,
    ) -> str:
        """What to say about an action, built from its result only."""
        if result.ok and result.imagined:
            for key in (f"imagined_{verb}", f"imagined_{result.name}"):
                if key in replies.TEMPLATES:
                    return self.say(key, noun, phrase=phrase, **fields)
        if result.ok:
            return self.say(done_key, noun, phrase=phrase, **fields)
        key = f"cause_{result.cause}"
        verb_text = self.phrasing.verb(verb, noun)
        if key in replies.TEMPLATES:
            return self.say(key, noun, phrase=phrase, verb=verb_text, **fields)
        return self.say("motion_failed", noun, phrase=phrase, verb=verb_text)
