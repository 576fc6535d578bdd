"""Close known words for misspelt ones: "brign" -> "bring", "blu" -> "blue".

A pure helper of the dialogue's "did you mean ...?" question. A word is
matched against the known surface forms of its language by
:func:`difflib.get_close_matches` (similarity ratio >= ``cutoff``); an
Arabic word is also matched without its article or a leading "و" (and),
which are put back on the match. Short words (fewer than ``min_length``
letters) are never respelt: too many known words lie one letter away.
"""

from __future__ import annotations

import difflib
import re
from collections.abc import Iterable, Mapping
from dataclasses import dataclass

__all__ = ["SpellingParams", "closest_word", "respell", "respelt_text"]

_AR_PREFIXES = ("وال", "ال", "و")


@dataclass(frozen=True)
class SpellingParams:
    """How close a word must be to count as a misspelling of a known one.

    Attributes
    ----------
    cutoff : float
        Least :class:`difflib.SequenceMatcher` ratio (0-1) of word and match.
    min_length : int
        Shortest word that is respelt.
    max_length_change : int
        Most letters a match may have more or fewer than the word.
    """

    cutoff: float = 0.75
    min_length: int = 3
    max_length_change: int = 1

    def __post_init__(self) -> None:
        if not 0.0 < self.cutoff <= 1.0:
            raise ValueError(f"cutoff must be in (0, 1], got {self.cutoff!r}")
        if self.min_length < 1:
            raise ValueError(f"min_length must be >= 1, got {self.min_length!r}")
        if self.max_length_change < 0:
            raise ValueError(f"max_length_change must be >= 0, got {self.max_length_change!r}")


def closest_word(word: str, known: Iterable[str], *, language: str = "en",
                 params: SpellingParams | None = None) -> str | None:
    """The known single word closest to ``word`` (None when none is close
    enough, or ``word`` is itself known or too short)."""
    params = params or SpellingParams()
    vocabulary = {k for k in known if k and " " not in k}
    low = word.casefold()
    if len(low) < params.min_length or low in vocabulary:
        return None
    readings = [("", low)]
    if language == "ar":
        readings += [(p, low[len(p):]) for p in _AR_PREFIXES
                     if low.startswith(p) and len(low) - len(p) >= params.min_length]
    best: tuple[float, str] | None = None
    for prefix, stem in readings:
        if stem in vocabulary:
            return None  # a known word with its article: not a misspelling
        for match in difflib.get_close_matches(stem, vocabulary, n=3, cutoff=params.cutoff):
            if abs(len(match) - len(stem)) > params.max_length_change:
                continue  # "الكره" is no "الكرويه": a slip changes a letter, not a suffix
            ratio = difflib.SequenceMatcher(None, stem, match).ratio()
            if best is None or ratio > best[0]:
                best = (ratio, prefix + match)
    return None if best is None else best[1]


def respell(words: Iterable[str], known: Iterable[str], *, language: str = "en",
            params: SpellingParams | None = None) -> dict[str, str]:
    """Each of ``words`` that has a close known word, mapped to it."""
    vocabulary = list(known)
    out: dict[str, str] = {}
    for word in words:
        match = closest_word(word, vocabulary, language=language, params=params)
        if match is not None:
            out[word] = match
    return out


#: Arabic clitics the parser strips before a word ("المربغ" holds "مربغ").
_AR_CLITICS = "[وف]?(?:[بكل]?ال|لل|[بكل])?"


def respelt_text(text: str, fixes: Mapping[str, str], *, language: str = "en") -> str:
    """``text`` with each whole word of ``fixes`` replaced (case-insensitive); in
    Arabic a word may carry its clitics ("المربغ" -> "المربع")."""
    clitics = _AR_CLITICS if language == "ar" else ""
    for wrong, right in fixes.items():
        pattern = rf"(?<!\w)({clitics}){re.escape(wrong)}(?!\w)"
        text = re.sub(pattern, lambda m, r=right: m.group(1) + r, text, flags=re.IGNORECASE)
    return text
