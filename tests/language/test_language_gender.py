"""Arabic noun gender and number: recorded for seed nouns, guessed by form for new ones."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from teachbot.knowledge.vocabulary import AR_GENDER, SEED_VOCABULARY
from teachbot.language import Lexicon, dual, guess_gender, sound_plural

LEX = Lexicon()


@pytest.mark.parametrize(
    ("word", "gender"),
    [
        ("كرة", "f"), ("كوب", "m"), ("تفاحة", "f"), ("موزة", "f"), ("صندوق", "m"),
        ("الكرة", "f"), ("الكوب", "m"), ("كرات", "f"), ("أكواب", "m"), ("بالكرة", "f"),
        ("غرفة النوم", "f"), ("مطبخ", "m"), ("أرض", "f"), ("ماء", "m"), ("طاولة", "f"),
    ],
)  # fmt: skip
def test_recorded_arabic_gender(word, gender):
    assert LEX.gender(word) == gender
    assert LEX.gender(word, "ar") == gender


@pytest.mark.parametrize(
    ("concept", "gender"),
    [("ball", "f"), ("cup", "m"), ("apple", "f"), ("banana", "f"), ("box", "m"),
     ("table", "f"), ("kitchen", "m"), ("bedroom", "f")],
)  # fmt: skip
def test_gender_of_a_concept_is_that_of_its_arabic_name(concept, gender):
    assert LEX.gender(concept) == gender


def test_english_word_takes_its_concepts_gender_and_english_has_none():
    assert LEX.gender("mug") == "m" and LEX.gender("ball") == "f"
    assert LEX.gender("ball", "en") == "m"


@pytest.mark.parametrize(
    ("word", "gender"),
    [("زرافة", "f"), ("الزرافة", "f"), ("حلوى", "f"), ("صحراء", "f"), ("زورب", "m"),
     ("هاتف", "m"), ("مِلعقةٌ", "f"), ("غسالة الصحون", "f")],
)  # fmt: skip
def test_guess_gender_by_form(word, gender):
    assert guess_gender(word) == gender


def test_learned_word_guessed_then_set():
    lex = Lexicon(learned=[("زورب", "ar", "zorb")])
    assert lex.gender("زورب") == "m" and lex.gender("zorb") == "m"
    lex.set_gender("زورب", "f")
    assert lex.gender("الزورب") == "f"
    with pytest.raises(ValueError, match="gender must be one of"):
        lex.set_gender("زورب", "x")


def test_every_recorded_gender_is_f_or_m_and_every_seed_noun_is_recorded():
    assert set(AR_GENDER.values()) <= {"f", "m"}
    recorded = {LEX._gender_key(k) for k in AR_GENDER}
    for entry in SEED_VOCABULARY:
        if entry.kind in ("type", "place"):
            assert LEX._gender_key(entry.ar[0]) in recorded, entry.concept


def test_plural_and_dual():
    assert LEX.plural("ball") == "كرات" and LEX.plural("cup") == "أكواب"
    assert LEX.plural("كرة") == "كرات" and LEX.plural("زرافة") == "زرافات"
    assert LEX.dual("ball") == "كرتان" and LEX.dual("كوب") == "كوبان"
    assert dual("غرفة النوم") == "غرفتا النوم"
    assert sound_plural("سيارة") == "سيارات" and sound_plural("كوب") is None
    assert LEX.plural("box", "en") == "boxes" and LEX.plural("ball", "en") == "balls"


def test_bad_input_is_a_clear_error():
    with pytest.raises(ValueError, match="concept id or a word"):
        LEX.gender("")
    with pytest.raises(ValueError, match="language must be one of"):
        LEX.gender("ball", "fr")


@given(st.text(max_size=30))
def test_gender_never_crashes(text):
    if text.strip():
        assert LEX.gender(text) in ("f", "m")
    assert guess_gender(text) in ("f", "m")


def test_household_nouns_translate_and_agree():
    assert LEX.noun_form("phone", "ar") == "هاتف"
    assert LEX.noun_form("الهاتف", "en") == "phone"
    assert LEX.noun_form("towels", "ar") == "منشفة"
    assert LEX.noun_form("zorb", "ar") is None
    assert LEX.gender("phone") == "m" and LEX.gender("towel") == "f"
    assert LEX.gender("المنشفة") == "f" and LEX.dual("phone") == "هاتفان"
    with pytest.raises(ValueError, match="needs a word"):
        LEX.noun_form(" ", "ar")
