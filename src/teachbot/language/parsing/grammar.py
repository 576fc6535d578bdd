"""The parser's shared vocabulary: intent tables, sense kinds, function roles and
the function-word sets more than one stage reads; the seed lexicon cache."""

from __future__ import annotations

from teachbot.language import arabic
from teachbot.language.lexicon import Lexicon
from teachbot.types import Intent

MAX_TOKENS = 300
"""Only the first this many words are analysed: commands are short, and it
keeps a pasted novel from costing seconds. The full text stays in ``Command.text``."""


VERB_INTENTS = {
    "look": Intent.LOOK,
    "find": Intent.FIND,
    "bring": Intent.BRING,
    "grip": Intent.GRIP,
    "release": Intent.RELEASE,
    "track": Intent.TRACK,
    "describe": Intent.DESCRIBE,
    "learn": Intent.LEARN,
    "put": Intent.PUT,
    "stop": Intent.STOP,
    "cancel": Intent.CANCEL,
}

NEEDS_OBJECT = frozenset({Intent.FIND, Intent.BRING, Intent.GRIP, Intent.TRACK, Intent.PUT})

NEEDS_TARGET = frozenset({Intent.PUT})

# Intents whose unknown words are new names to learn, not a failure to understand.
NAMING_INTENTS = frozenset({Intent.TEACH, Intent.TELL_PLACE, Intent.ANSWER, Intent.YES, Intent.NO})


NOUN_KINDS = ("type", "category", "place")

ADJECTIVE_KINDS = frozenset({"colour", "shape", "size"})

# Categories too general to name the object ("the red thing", مكانك "your place").
GENERIC = frozenset({"thing", "place", "room", "furniture"})

# Function roles.
DET, DEM, PRON, COP, LOC, GOAL, SRC, USED, FOR, AUX, NEG, SEE, POLITE, NAME_INTRO, KIND = (
    "det", "dem", "pron", "cop", "loc", "goal", "src", "used", "for", "aux", "neg", "see",
    "polite", "name_intro", "kind",
)  # fmt: skip


# Subject pronouns: the word after one is a verb ("I lost my keys", "you call this").
SUBJECTS = frozenset({"i", "you", "we", "they"})


WANT = frozenset(
    {
        "want", "need", "like", "have",  # "I'd like my ...", "can I have the ..."
        *(arabic.normalise(w) for w in ("أريد", "أحتاج", "نريد", "نحتاج", "أود", "بدي")),
    }
)  # fmt: skip


_DEFAULT: list[Lexicon] = []


def default_lexicon() -> Lexicon:
    """The seed lexicon, built once (an input-free cache: the seed is constant)."""
    if not _DEFAULT:
        _DEFAULT.append(Lexicon())
    return _DEFAULT[0]
