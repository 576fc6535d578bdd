"""What several flows share: names of kinds, properties, uses and places in
replies, concept ids for new names, and remembering an object as a name.

It imports no flow module, so the flows that share these never import each
other in a circle.
"""

from __future__ import annotations

import re
from typing import TYPE_CHECKING

from teachbot.dialogue import replies

if TYPE_CHECKING:
    from teachbot.dialogue.context import Context
    from teachbot.dialogue.ports import SeenObject

__all__ = [
    "concept_id",
    "for_use",
    "kind_name",
    "learn_instance",
    "name_in_text",
    "place_words",
    "property_name",
]

#: "it is a can" / "this is a can": the name when the parser dropped the word.
_NAME_IN_TEXT = re.compile(
    r"^\s*(?:(?:no|yes)[,.]?\s+)?(?:it's|it is|this is|that's|that is|its)?\s*(?:an?|the)\s+"
    r"([a-z][a-z ]{0,40}?)\s*[.!?]*\s*$",
    re.IGNORECASE,
)


def kind_name(ctx: Context, category: str) -> str:
    """A kind after "a kind of" / "نوع من": bare in English, definite in Arabic."""
    return ctx.phrase(type=category, article=False, definite=ctx.language == "ar")


def property_name(ctx: Context, key: str, value: str, noun: str) -> str:
    """A colour agrees with the noun in Arabic (التفاحة حمراء); others as they are."""
    if key == "colour" and ctx.language == "ar":
        form = "feminine" if ctx.noun(noun).agrees_feminine else "masculine"
        return ctx.name_of(value, "ar", form) or ctx.concept_name(value)
    return ctx.concept_name(value)


def for_use(ctx: Context, function: str) -> str:
    """ "for playing" / للعب (ل + ال: one lam drops before a word starting with lam)."""
    word = ctx.concept_name(function)
    if ctx.language == "en":
        return "for " + word
    if word.startswith("ال"):
        word = word[2:]
    return ("ل" if word.startswith("ل") else "لل") + word


def place_words(ctx: Context, chain: list[str] | tuple[str, ...]) -> str:
    """Where a place is, as words: "in the tray on the table" / في الصينية على الطاولة."""
    levels = {name: level for name, level, _parent in ctx.store.places()}
    parts = []
    for place in chain:
        level = levels.get(place, "spot")
        if level == "spot" and place in replies.CONTAINERS:  # things go *in* a tray
            level = "container"
        name = ctx.concept_name(place)
        if ctx.language == "ar" and " " not in name and not name.startswith("ال"):
            name = "ال" + name
        parts.append(replies.PLACE_PREPOSITIONS[level][ctx.language].format(name=name))
    return " ".join(parts)


def concept_id(surface: str, language: str) -> str:
    """A concept id for a new name: English lower-case words joined by '_', Arabic
    without the article ال (the lexicon strips it from what people type)."""
    words = surface.strip().split()
    if language == "en":
        return "_".join(w.casefold() for w in words)[:200]
    return " ".join(_strip_article(w) for w in words)[:200]


def _strip_article(word: str) -> str:
    return word[2:] if word.startswith("ال") and len(word) > 4 else word


def name_in_text(text: str) -> str | None:
    """ "it is a can" -> "can": the name the parser may drop (a word it reads as a verb)."""
    match = _NAME_IN_TEXT.match(text)
    if match is None:
        return None
    name = match.group(1).strip()
    return name or None


def learn_instance(ctx: Context, name: str, target: SeenObject) -> None:
    """Remember ``target`` as a ``name`` (appearance and memory) and refer to it."""
    ctx.forget_recognitions()
    ref = ctx.appearance.learn(target, name) if ctx.appearance is not None else None
    ctx.store.record_object(
        name,
        colour=target.colour,
        shape=target.shape,
        size=target.size,
        appearance_ref=ref,
        speaker=ctx.speaker,
    )
    ctx.refer(target, name)
