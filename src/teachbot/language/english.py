"""English text: normalisation, contractions, light inflection removal, function words."""

from __future__ import annotations

import re
import unicodedata
from functools import lru_cache

_APOSTROPHES = str.maketrans({"\u2019": "'", "\u2018": "'", "`": "'", "\u00b4": "'"})
_CONTRACTIONS = {
    "what's": ("what", "is"),
    "where's": ("where", "is"),
    "that's": ("that", "is"),
    "it's": ("it", "is"),
    "this's": ("this", "is"),
    "there's": ("there", "is"),
    "here's": ("here", "is"),
    "don't": ("do", "not"),
    "doesn't": ("does", "not"),
    "isn't": ("is", "not"),
    "aren't": ("are", "not"),
    "can't": ("can", "not"),
    "won't": ("will", "not"),
    "i'm": ("i", "am"),
    "let's": ("let", "us"),
    "you're": ("you", "are"),
    "name's": ("name", "is"),
}
LATIN_LETTER = re.compile(r"[A-Za-z\u00C0-\u024F]")


def normalise(word: str) -> str:
    """Lower-case, fold accents (café -> cafe) and unify apostrophes."""
    if not isinstance(word, str):
        raise ValueError(f"normalise expects a str, got {type(word).__name__}")
    folded = unicodedata.normalize("NFKD", word.translate(_APOSTROPHES))
    folded = "".join(c for c in folded if not unicodedata.combining(c))
    return folded.casefold()


def expand(word: str) -> tuple[str, ...]:
    """Split a normalised word with a contraction or possessive into words.

    ``"what's"`` -> ``("what", "is")``, ``"ball's"`` -> ``("ball", "is")``
    (in this domain "the ball's in the kitchen" is far likelier than a
    possessive), ``"balls'"`` -> ``("balls",)``.
    """
    if word in _CONTRACTIONS:
        return _CONTRACTIONS[word]
    if word.endswith("'s") and len(word) > 2:
        return (word[:-2], "is")
    if word.endswith("n't") and len(word) > 3:
        return (word[:-3], "not")
    for ending in ("'ll", "'re", "'ve", "'d", "'m"):
        if word.endswith(ending) and len(word) > len(ending):
            return (word[: -len(ending)],)
    return (word.strip("'"),) if word.strip("'") else ()


@lru_cache(maxsize=8192)
def inflection_candidates(word: str) -> tuple[str, ...]:
    """Plausible base forms of an inflected English word, most likely first.

    A deliberately light stemmer (plural -s/-es/-ies, -ing, -ed, colour/color):
    the lexicon lists the common forms, this only catches the rest.
    """
    out: list[str] = []
    if word.endswith("ies") and len(word) > 4:
        out.append(word[:-3] + "y")
    if word.endswith("es") and len(word) > 3:
        out.append(word[:-2])
    if word.endswith("s") and not word.endswith("ss") and len(word) > 2:
        out.append(word[:-1])
    if word.endswith("ing") and len(word) > 5:
        stem = word[:-3]
        out.extend((stem, stem + "e"))
        if len(stem) > 2 and stem[-1] == stem[-2]:
            out.append(stem[:-1])
    if word.endswith("ed") and len(word) > 4:
        stem = word[:-2]
        out.extend((stem, stem + "e"))
        if len(stem) > 2 and stem[-1] == stem[-2]:
            out.append(stem[:-1])
    if "colour" in word:
        out.append(word.replace("colour", "color"))
    if "ish" in word and word.endswith("ish") and len(word) > 5:
        out.append(word[:-3])
    return tuple(dict.fromkeys(w for w in out if w and w != word))


@lru_cache(maxsize=8192)
def dictionary_noun(word: str) -> bool:
    """Whether lemminflect's English dictionary lists ``word`` as a noun.

    lemminflect's lemma tables (with parts of speech) ship inside its wheel,
    so nothing is downloaded. Without the package installed the answer is
    False (the household noun list and word position still work).
    """
    try:
        from lemminflect import getAllLemmas
    except ImportError:  # optional: the dialogue extra installs it
        return False
    return "NOUN" in getAllLemmas(word) or "PROPN" in getAllLemmas(word)


def warm_up() -> None:
    """Load lemminflect's tables now (about 0.5 s once per process), so the first
    open-vocabulary word of a conversation does not pay for it."""
    dictionary_noun("house")


# Function words. They are never reported as unknown.
DETERMINERS = frozenset(
    "the a an some any my your our his her their its every each all another other".split()
)
DEMONSTRATIVES = frozenset("this that these those here".split())
PRONOUNS = frozenset("it them him her one ones".split())
COPULAS = frozenset("is are was were be been being am".split())
LOCATIVE_PREPOSITIONS = frozenset(
    "in inside on at under near beside behind above below upon within next by over".split()
)
GOAL_PREPOSITIONS = frozenset("to into onto towards toward".split())
SOURCE_PREPOSITIONS = frozenset("from off out".split())
USED_FOR = frozenset("used use uses using useful good".split())
FOR = frozenset({"for"})
POLITE_PHRASES = tuple(
    tuple(p.split())
    for p in (
        "if you please",
        "if you would",
        "would you please",
        "could you please",
        "can you please",
        "would you kindly",
        "please",
        "pls",
        "plz",
        "kindly",
        "thank you",
        "thanks",
        "hey robot",
        "hello robot",
        "robot",
        "hey",
        "hi",
        "hello",
        "dear",
    )
)
AUXILIARIES = frozenset(
    """can could would will shall should may might must do does did you i we me us now
    just quickly again also then and so go try want need like to of for let let's please
    there too very really now up down away over here what's now okay well oh um uh as
    """.split()
)
SEE_WORDS = frozenset("see sees seeing saw notice".split())
FILLERS = frozenset("hmm hm umm um uh uhm er erm ah eh".split())
# Multi-word prepositions, read as one word of the given role.
PREPOSITION_PHRASES = tuple(
    (tuple(p.split()), role)
    for p, role in (
        ("on top of", "loc"),
        ("next to", "loc"),
        ("in front of", "loc"),
        ("inside of", "loc"),
        ("close to", "loc"),
        ("so that", "for"),
        ("in order to", "for"),
    )
)
NAME_INTRODUCERS = (
    ("my", "name", "is"),
    ("i", "am", "called"),
    ("i", "am"),
    ("call", "me"),
    ("this", "is", "me"),
)
NEGATIONS = frozenset({"not"})
