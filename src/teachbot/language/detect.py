"""Which language an utterance (or one token) is in: English or Arabic.

The two languages use different scripts, so counting letters is both fast and
reliable; no model is needed. Mixed input ("find the كرة") is given the
language with more letters, ties going to the script of the first letter, and
each token is still read in its own script's language by the parser.
"""

from __future__ import annotations

from teachbot.language.arabic import ARABIC_LETTER
from teachbot.language.english import LATIN_LETTER

DEFAULT_LANGUAGE = "en"


def letter_counts(text: str) -> tuple[int, int]:
    """Numbers of Arabic and of Latin letters in ``text``."""
    if not isinstance(text, str):
        raise ValueError(f"expected a str, got {type(text).__name__}")
    return len(ARABIC_LETTER.findall(text)), len(LATIN_LETTER.findall(text))


def token_language(token: str) -> str | None:
    """ "ar" or "en" for a token by its letters; None for a token without letters."""
    n_arabic, n_latin = letter_counts(token)
    if n_arabic == n_latin == 0:
        return None
    return "ar" if n_arabic >= n_latin else "en"


def detect_language(text: str, *, default: str = DEFAULT_LANGUAGE) -> str:
    """Detect the language of an utterance.

    Parameters
    ----------
    text : str
        The utterance.
    default : {"en", "ar"}
        Returned when the text has no letters of either script (digits,
        emoji, empty).

    Returns
    -------
    str
        ``"ar"`` or ``"en"``.

    Examples
    --------
    >>> detect_language("أين الكرة؟")
    'ar'
    >>> detect_language("find the كرة")
    'en'
    """
    if default not in ("en", "ar"):
        raise ValueError(f"default must be 'en' or 'ar', got {default!r}")
    n_arabic, n_latin = letter_counts(text)
    if n_arabic == n_latin:
        if n_arabic == 0:
            return default
        first_arabic = ARABIC_LETTER.search(text)
        first_latin = LATIN_LETTER.search(text)
        assert first_arabic is not None and first_latin is not None
        return "ar" if first_arabic.start() < first_latin.start() else "en"
    return "ar" if n_arabic > n_latin else "en"
