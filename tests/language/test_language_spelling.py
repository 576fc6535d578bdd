"""Close known words for misspelt ones (the dialogue's "did you mean ...?")."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from teachbot.language.lexicon import Lexicon
from teachbot.language.spelling import SpellingParams, closest_word, respell, respelt_text

LEXICON = Lexicon()
EN = [form for form, _c, _k in LEXICON.forms("en")]
AR = [form for form, _c, _k in LEXICON.forms("ar")]


@pytest.mark.parametrize(("typed", "meant"), [
    ("brign", "bring"), ("blu", "blue"), ("bal", "ball"), ("squre", "square"),
    ("trinagle", "triangle"), ("kitchn", "kitchen"),
])
def test_english_slips_find_the_word_meant(typed, meant):
    assert closest_word(typed, EN) == meant


@pytest.mark.parametrize("word", ["zorb", "glorp", "gizmo", "wug", "blicket", "dax", "sara",
                                  "ball", "red", "a", "it"])
def test_new_known_or_short_words_are_left_alone(word):
    assert closest_word(word, EN) is None


def test_arabic_slips_keep_their_article_and_clitics():
    assert closest_word("مربغ", AR, language="ar") == "مربع"
    assert closest_word("المربغ", AR, language="ar") == "المربع"
    assert closest_word("المربع", AR, language="ar") is None  # known, with its article
    assert respelt_text("أحضر المربغ الأزرق", {"مربغ": "مربع"}, language="ar") == (
        "أحضر المربع الأزرق")
    assert respelt_text("وبالمربغ", {"مربغ": "مربع"}, language="ar") == "وبالمربع"


def test_a_match_changes_a_letter_not_a_suffix():
    assert closest_word("كره", ["كرويه"], language="ar") is None
    assert closest_word("kitchn", ["kitchens"]) is None
    assert closest_word("kitchn", ["kitchens"],
                        params=SpellingParams(max_length_change=2)) == "kitchens"


def test_respelt_text_replaces_whole_words_only_in_any_case():
    assert respelt_text("Brign the red ball", {"brign": "bring"}) == "bring the red ball"
    assert respelt_text("blueish blu", {"blu": "blue"}) == "blueish blue"
    assert respell(["brign", "zorb"], EN) == {"brign": "bring"}


@pytest.mark.parametrize("bad", [{"cutoff": 0.0}, {"cutoff": 1.5}, {"min_length": 0},
                                 {"max_length_change": -1}])
def test_params_refuse_values_out_of_range(bad):
    with pytest.raises(ValueError, match=next(iter(bad))):
        SpellingParams(**bad)


@given(st.text(max_size=40), st.sampled_from(["en", "ar"]))
def test_any_word_in_either_language_gives_a_known_word_or_none(word, language):
    known = EN if language == "en" else AR
    match = closest_word(word, known, language=language)
    assert match is None or match.endswith(tuple(k for k in known if k))
    fixed = respelt_text(word, {word: "x"} if word.strip() else {}, language=language)
    assert isinstance(fixed, str)
