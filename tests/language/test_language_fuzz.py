"""parse() never raises for any str: arbitrary Unicode, Arabic, mixed, emoji, long lines."""

from __future__ import annotations

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from teachbot.knowledge.vocabulary import SEED_VOCABULARY
from teachbot.language import Lexicon, detect_language, parse
from teachbot.types import Command, Intent

LEXICON = Lexicon()
ARABIC = st.characters(min_codepoint=0x0600, max_codepoint=0x06FF)
WORDS = [f for e in SEED_VOCABULARY for f in (*e.en, *e.ar)] + [
    "the",
    "please",
    "is",
    "in",
    "on",
    "من",
    "فضلك",
    "في",
    "على",
    "هذا",
    "?",
    "؟",
    "😀",
    "ال",
]
SETTINGS = settings(max_examples=50, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def _check(command: Command, text: str) -> None:
    assert isinstance(command, Command)
    assert command.text == text
    assert command.language in ("en", "ar")
    assert isinstance(command.intent, Intent)
    assert all(isinstance(w, str) for w in command.unknown_words)
    if command.intent == Intent.UNKNOWN:
        assert command.problem is not None


@SETTINGS
@given(st.text(max_size=200))
def test_any_unicode(text):
    _check(parse(text, LEXICON), text)


@SETTINGS
@given(st.text(alphabet=ARABIC, max_size=120))
def test_any_arabic_block_text(text):
    _check(parse(text, LEXICON), text)


@SETTINGS
@given(st.lists(st.sampled_from(WORDS), max_size=25).map(" ".join))
def test_shuffled_vocabulary_words(text):
    _check(parse(text, LEXICON), text)


@SETTINGS
@given(
    st.lists(
        st.one_of(
            st.sampled_from(WORDS),
            st.text(alphabet=ARABIC, min_size=1, max_size=6),
            st.sampled_from(["😀", "🤖", "👍🏽", "\u200f", "\u200d", "ـــ", "\u064b"]),
        ),
        max_size=30,
    ).map(" ".join)
)
def test_mixed_scripts_and_emoji(text):
    command = parse(text, LEXICON)
    _check(command, text)
    assert command.language == detect_language(text)


@pytest.mark.timeout(60)  # a hang guard (catastrophic backtracking), not a speed measure
def test_very_long_line_is_safe():
    text = "please find the red ball من فضلك ابحث عن الكرة 😀 " * 5000
    command = parse(text, LEXICON)
    _check(command, text)


@SETTINGS
@given(st.text(max_size=40), st.sampled_from(["en", "ar"]), st.text(min_size=1, max_size=10))
def test_learned_words_never_break_parsing(text, lang, word):
    lexicon = Lexicon()
    if word.strip():
        lexicon.add(word, lang, "ball")
    _check(parse(text, lexicon), text)
    _check(parse(word, lexicon), word)
