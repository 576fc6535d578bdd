"""Language detection by script."""

from __future__ import annotations

import pytest

from teachbot.language import detect_language
from teachbot.language.detect import token_language


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("find the red ball", "en"),
        ("ابحث عن الكرة الحمراء", "ar"),
        ("أين الكرة؟", "ar"),
        ("find the كرة", "en"),  # more Latin letters
        ("ابحث عن ball", "ar"),
        ("كرتي ball", "ar"),  # 4 letters each: the first script wins
        ("ball كرتي", "en"),
    ],
)
def test_detect_language(text, expected):
    assert detect_language(text) == expected


def test_text_without_letters_gives_the_default():
    assert detect_language("123 😀 ?!") == "en"
    assert detect_language("", default="ar") == "ar"


def test_bad_default_and_non_str_raise():
    with pytest.raises(ValueError, match="default"):
        detect_language("x", default="fr")
    with pytest.raises(ValueError, match="str"):
        detect_language(None)  # type: ignore[arg-type]


def test_token_language():
    assert token_language("ball") == "en"
    assert token_language("كرة") == "ar"
    assert token_language("42") is None
