"""The scripted person's words: nouns for the simulated kinds, the taught
objects (:class:`Character`) and the bits of English and Arabic grammar the
person needs."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

#: Words a person would use for each simulated kind, best first (English); the
#: first one the lexicon knows as an object type is used.
KIND_WORDS: dict[str, tuple[str, ...]] = {
    "cube": ("cube", "box", "block"),
    "box": ("box", "block"),
    "cylinder": ("cylinder", "can", "cup", "block"),
    "disc": ("disc", "plate", "toy"),
    "prism": ("prism", "block"),
    "sphere": ("ball", "sphere"),
    "can": ("can", "cup"),
    "mug": ("mug", "cup"),
    "ball": ("ball",),
    "banana": ("banana",),
}


@dataclass
class Character:
    """An object the person teaches: the scene object and the words for it."""

    name: str
    kind: str
    colour: str
    concept: str
    word_en: str
    word_ar: str
    feminine: bool
    colour_ar: str
    colour_ar_def: str


def character(lexicon: Any, obj: Any, taken: set[str]) -> Character | None:
    """Words for the scene object ``obj``, or None when ``lexicon`` has no noun for
    its kind whose concept is not ``taken`` already."""
    for word in KIND_WORDS.get(obj.kind, ()):
        senses = [s for s in lexicon.lookup(word, "en") if s.kind == "type"]
        if not senses or senses[0].concept in taken:
            continue
        concept = senses[0].concept
        word_ar = lexicon.name(concept, "ar")
        try:
            feminine = lexicon.gender(concept, "ar") == "f"
        except (AttributeError, ValueError):
            feminine = word_ar.endswith("ة")
        entry = lexicon.entry(obj.colour)
        forms: tuple[str, ...] = tuple(entry.ar) if entry is not None and entry.ar else (
            obj.colour,)
        colour_ar = forms[1] if feminine and len(forms) > 1 else forms[0]
        return Character(obj.name, obj.kind, obj.colour, concept, word, word_ar, feminine,
                         colour_ar, "ال" + colour_ar)
    return None


def article(word: str) -> str:
    """"an" before a vowel, else "a"."""
    return "an" if word[:1].lower() in "aeiou" else "a"


def definite_ar(phrase: str) -> str:
    """ال on every word of an Arabic noun phrase (كرة مصمتة -> الكرة المصمتة)."""
    return " ".join(w if w.startswith("ال") else "ال" + w for w in phrase.split())


def colour_ar_base(lexicon: Any, colour: str) -> str:
    """The Arabic base form of ``colour`` (the colour itself when the lexicon has none)."""
    entry = lexicon.entry(colour)
    forms = entry.ar if entry is not None and entry.ar else (colour,)
    return forms[0]
