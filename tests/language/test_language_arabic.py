"""Arabic normalisation, clitic splits and the stemmer fallback."""

from __future__ import annotations

import pytest

from teachbot.language import arabic


def test_normalise_strips_diacritics_tatweel_and_unifies_alef():
    assert arabic.normalise("أَحْمَرُ") == "احمر"
    assert arabic.normalise("الكـــرة") == "الكره"
    assert arabic.normalise("إلى") == arabic.normalise("الى")
    assert arabic.normalise("آلة") == "اله"


def test_normalise_keeps_alef_maksura_apart_from_yeh():
    # "على" (on) and "علي" (the name Ali) must stay different words.
    assert arabic.normalise("على") != arabic.normalise("علي")


def test_normalise_rejects_non_str():
    with pytest.raises(ValueError, match="str"):
        arabic.normalise(3)  # type: ignore[arg-type]


def _bases(word: str) -> dict[str, arabic.Split]:
    return {s.base: s for s in arabic.candidate_splits(arabic.normalise(word))}


def test_article_and_conjunction_are_split_off():
    splits = _bases("والكرة")
    assert "كره" in splits
    assert splits["كره"].conjunction == "و"
    assert splits["كره"].article


def test_lam_plus_article_is_written_with_double_lam():
    split = _bases("للمطبخ")["مطبخ"]
    assert split.preposition == "ل" and split.article


def test_attached_preposition_ba():
    split = _bases("بالمطبخ")["مطبخ"]
    assert split.preposition == "ب" and split.article


def test_object_pronoun_suffix_is_recognised():
    split = _bases("أحضرها")["احضر"]
    assert split.suffix == "ها" and split.pronoun


def test_taa_marbuta_restored_before_suffix():
    assert "كره" in _bases("كرتي")


def test_first_split_is_the_word_itself_and_bases_are_never_tiny():
    splits = arabic.candidate_splits("والكره")
    assert splits[0].base == "والكره"
    assert all(len(s.base) >= arabic.MIN_BASE for s in splits)


def test_roots_of_gender_forms_agree():
    # DESIGN.md: roots are steadier than stems (الحمراء and الأحمر both give حمر).
    assert arabic.root(arabic.normalise("الحمراء")) == arabic.root(arabic.normalise("أحمر"))


def test_words_splits_on_punctuation():
    assert arabic.words("أين الكرة؟") == ["اين", "الكره"]
