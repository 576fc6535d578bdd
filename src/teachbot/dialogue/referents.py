"""The object under discussion, and what "it" / "this" / ـها point to.

A :class:`Referent` is set whenever the robot talks about one object in view
(classifies it, acts on it, finds it, answers where it is). Follow-ups
without their own description -- "grab it", "put it on the table",
امسكها، أشر إليها -- resolve to it, as long as it is still in view (the id
perception gives stays stable while the object stays in view).
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from teachbot.dialogue.ports import SeenObject
from teachbot.types import Command, ObjectDescription

_EN_PRONOUNS = {"it", "this", "that", "them", "these", "those", "it's", "its"}
_AR_PRONOUNS = {"هذا", "هذه", "ذلك", "تلك", "هو", "هي", "إنها", "إنه", "انها", "انه"}
_AR_ATTACHED = ("ها", "ه", "هما", "هم")
_WORD = re.compile(r"[\w'’]+", re.UNICODE)


@dataclass(frozen=True)
class Referent:
    """The object under discussion.

    Attributes
    ----------
    obj : SeenObject
        Which seen object it is (its ``id`` ties follow-ups to it).
    type : str or None
        Its label, when the conversation has one.
    word : str or None
        The user's own word for it ("mug"), for replies.
    """

    obj: SeenObject
    type: str | None = None
    word: str | None = None

    def description(self) -> ObjectDescription:
        return ObjectDescription(
            type=self.type, colour=self.obj.colour, shape=self.obj.shape, word=self.word
        )


def words_of(text: str) -> list[str]:
    return [w.casefold().replace("’", "'") for w in _WORD.findall(text)]


def mentions_pronoun(command: Command) -> bool:
    """True when the utterance refers back with a pronoun or demonstrative
    ("grab it", "what colour is that?", امسكها، ضعها، هذه)."""
    tokens = words_of(command.text)
    if command.language == "ar":
        if any(t in _AR_PRONOUNS for t in tokens):
            return True
        # A verb with an attached object pronoun: امسكها، أحضره، ضعها، إليها.
        # ضعه: a two-letter imperative with its pronoun is three letters long.
        return any(
            t.endswith(_AR_ATTACHED)
            and (len(t) >= 4 or (i == 0 and len(t) == 3))
            and t not in ("الله",)
            for i, t in enumerate(tokens[:2])
        )
    return any(t in _EN_PRONOUNS for t in tokens)


_PERSONAL = {"it", "it's", "its", "هو", "هي", "إنها", "إنه", "انها", "انه"}


def personal_pronoun(command: Command) -> bool:
    """True when the utterance says "it" / إنها (the thing talked about), not
    "this" / هذه (which may point at whatever is shown)."""
    return any(t in _PERSONAL for t in words_of(command.text))


#: What an Arabic parser may leave of an attached pronoun (إليه -> يه).
_PRONOUN_FRAGMENTS = {"يه", "يها", "ه", "ها", "هما", "هم", "it", "them"}


def only_pronoun_fragments(words: list[str]) -> bool:
    """True when every unknown word is a leftover of a pronoun (إليه -> يه)."""
    return bool(words) and all(w in _PRONOUN_FRAGMENTS for w in words)


def has_description(desc: ObjectDescription) -> bool:
    return desc.type is not None or desc.colour is not None or desc.shape is not None


def visible(referent: Referent | None, objects: list[SeenObject]) -> SeenObject | None:
    """The referent's object as it is in view now (by id), or None if it left."""
    if referent is None:
        return None
    for obj in objects:
        if obj.id == referent.obj.id:
            return obj
    return None


def resolve(
    command: Command, referent: Referent | None, objects: list[SeenObject]
) -> SeenObject | None:
    """The object a description-less follow-up means: the referent, if the
    utterance points back at it and it is still in view."""
    if has_description(command.object) or not mentions_pronoun(command):
        return None
    return visible(referent, objects)
