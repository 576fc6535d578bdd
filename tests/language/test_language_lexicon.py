"""The bilingual lexicon: seed forms, clitics, learned words, phrases."""

from __future__ import annotations

import pytest

from teachbot.knowledge.vocabulary import SEED_VOCABULARY, VocabularyEntry
from teachbot.language import Lexicon


@pytest.fixture(scope="module")
def lexicon() -> Lexicon:
    return Lexicon()


def _concepts(lexicon: Lexicon, word: str, lang: str) -> list[str]:
    return [s.concept for s in lexicon.lookup(word, lang)]


@pytest.mark.parametrize("word", ["أحمر", "حمراء", "الحمراء", "حمر", "والأحمر", "بالحمراء"])
def test_arabic_gender_number_and_clitic_forms_of_red(lexicon, word):
    assert _concepts(lexicon, word, "ar")[0] == "red"


@pytest.mark.parametrize(
    ("word", "concept"),
    [
        ("الكرة", "ball"),
        ("كرة", "ball"),
        ("الكرات", "ball"),
        ("كرتها", "ball"),
        ("المطبخ", "kitchen"),
        ("ابحث", "find"),
        ("أين", "where"),
        ("نعم", "yes"),
    ],
)
def test_arabic_lookup(lexicon, word, concept):
    assert concept in _concepts(lexicon, word, "ar")


@pytest.mark.parametrize(
    ("word", "concept"),
    [
        ("Ball", "ball"),
        ("balls", "ball"),
        ("colour", "colour"),
        ("color", "colour"),
        ("boxes", "box"),
        ("grabbed", "grip"),
        ("tables", "table"),
    ],
)
def test_english_lookup(lexicon, word, concept):
    assert concept in _concepts(lexicon, word, "en")


def test_unknown_word_gives_no_sense(lexicon):
    assert lexicon.lookup("zorb", "en") == []
    assert lexicon.lookup("زورب", "ar") == []


def test_known_form_wins_over_stemmer(lexicon):
    # Bare كرة stems badly (DESIGN.md); the lexicon must still read it exactly.
    senses = lexicon.lookup("كرة", "ar")
    assert senses[0].concept == "ball" and senses[0].how == "exact"


def test_learned_word_is_found_and_wins():
    lexicon = Lexicon(learned=[("zorb", "en", "ball"), ("كوره", "ar", "ball")])
    assert lexicon.lookup("zorb", "en")[0].concept == "ball"
    assert lexicon.lookup("zorbs", "en")[0].concept == "ball"
    assert lexicon.lookup("الكوره", "ar")[0].concept == "ball"
    lexicon.add("red", "en", "blue")  # a (strange) teacher overrides a seed word
    assert lexicon.lookup("red", "en")[0].concept == "blue"
    assert ("zorb", "en", "ball") in lexicon.learned_words


def test_learned_new_concept_needs_no_seed_entry():
    lexicon = Lexicon()
    lexicon.add("widget", "en", "widget", kind="type")
    assert lexicon.kind_of("widget") == "type"
    assert lexicon.name("widget", "en") == "widget"


def test_phrases_are_indexed(lexicon):
    firsts = {p for p, _ in lexicon.phrases_starting("living", "en")}
    assert ("living", "room") in firsts


def test_names_in_both_languages(lexicon):
    assert lexicon.name("orange_fruit", "en") == "orange"
    assert lexicon.name("red", "ar") == "أحمر"


@pytest.mark.parametrize(
    "bad",
    [
        {"learned": [("x", "fr", "ball")]},
        {"learned": [("x", "en")]},
        {"learned": [("", "en", "ball")]},
        {"entries": ["not an entry"]},
        {
            "entries": [
                VocabularyEntry("a", "colour", ("a",), ()),
                VocabularyEntry("a", "shape", ("b",), ()),
            ]
        },
        {"entries": [VocabularyEntry("a", "flavour", ("a",), ())]},
    ],
)
def test_bad_construction_raises(bad):
    with pytest.raises(ValueError):
        Lexicon(**bad)


def test_lookup_rejects_bad_language_and_token(lexicon):
    with pytest.raises(ValueError, match="language"):
        lexicon.lookup("ball", "de")
    with pytest.raises(ValueError, match="str"):
        lexicon.lookup(5, "en")  # type: ignore[arg-type]


def test_every_seed_form_looks_up_to_its_concept(lexicon):
    # Each listed single-word form must find its own concept among its senses.
    misses = []
    for entry in SEED_VOCABULARY:
        for lang, forms in (("en", entry.en), ("ar", entry.ar)):
            for form in forms:
                if " " in form:
                    continue
                if entry.concept not in _concepts(lexicon, form, lang):
                    misses.append((form, entry.concept))
    assert misses == []


def test_forms_lists_seed_and_learned_words():
    lexicon = Lexicon(learned=[("zorb", "en", "ball")])
    forms = lexicon.forms("en")
    assert ("ball", "ball", "type") in forms
    assert ("look for", "find", "verb") in forms
    assert ("zorb", "ball", "type") in forms
    assert all(lang_form[0] for lang_form in lexicon.forms("ar"))
    assert ("حمراء", "red", "colour") in lexicon.forms("ar")
