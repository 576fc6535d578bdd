"""The open decoder's second opinion: real espeak-ng speech, real PocketSphinx decoders."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from teachbot.speech.reject import (
    CheckedRecogniser,
    RejectParams,
    agreement,
    check_score,
)
from teachbot.speech.tts import synthesise


def test_agreement_counts_letters_in_order():
    assert agreement("find the ball", "find the ball") == 1.0
    assert agreement("pick up the cup", "pickup the cup") == 1.0  # words joined
    assert agreement("find the ball", "") == 0.0
    assert agreement("find the ball", "ball the find") < 0.6  # order matters
    assert agreement("go forward", "go forward ten meters") < 0.7  # length counts
    assert agreement("yes(2)", "yes") == 1.0  # alternate-pronunciation marks ignored


@given(st.text(max_size=40), st.text(max_size=40))
def test_agreement_never_crashes_and_stays_a_share(a, b):
    assert 0.0 <= agreement(a, b) <= 1.0


def test_check_score_adds_the_log_posterior():
    assert check_score(0.8, 1.0, 0.1) == pytest.approx(0.8)
    assert check_score(0.8, 0.01, 0.1) == pytest.approx(0.6)
    assert check_score(0.8, 0.0, 0.1) == pytest.approx(0.2)  # floored at 1e-6


@pytest.mark.parametrize("bad", [{"min_score": 2.0}, {"confidence_weight": -1.0}])
def test_bad_params_say_what_is_accepted(bad):
    with pytest.raises(ValueError, match="must be in"):
        RejectParams(**bad)


def test_the_second_opinion_rejects_what_the_grammar_forced():
    from teachbot.evaluation.speech import conversation_recogniser

    checker = CheckedRecogniser(conversation_recogniser())
    outside = checker.recognise(synthesise("send an email to my boss"))
    assert not outside.recognition.rejected  # the grammar alone found a command in it
    assert outside.rejected and outside.open is not None
    assert outside.score < RejectParams().min_score
    inside = checker.recognise(synthesise("what is that"))
    assert inside.recognition.text == "what is that" and not inside.rejected
    assert inside.agreement > 0.8
    off = CheckedRecogniser(checker.grammar, params=RejectParams(enabled=False))
    assert not off.recognise(synthesise("send an email to my boss")).rejected


def test_phone_agreement_hears_sound_not_spelling():
    from teachbot.speech.openvocab import OpenRecogniser

    pronounce = OpenRecogniser().pronunciation
    assert pronounce("hello") == "HH AH L OW" and pronounce("zzqxv") is None
    assert pronounce("the(2)") == "DH IY" and pronounce("two words") is None
    # "tray" / "train" share more sounds than letters; the same words agree fully
    assert agreement("where is the tray", "where is the train", pronounce) > agreement(
        "where is the tray", "where is the train")
    assert agreement("pick up the cup", "pickup the cup", pronounce) == 1.0
    assert agreement("find the ball", "", pronounce) == 0.0
    assert agreement("find the ball", "tell me a joke", pronounce) < 0.5
    # a word the dictionary lacks is compared by its letters
    assert agreement("find the zzqxv", "find the zzqxv", pronounce) == 1.0


def test_units_must_be_known():
    assert RejectParams().units == "phones" and RejectParams(units="letters").units == "letters"
    with pytest.raises(ValueError, match="units must be one of phones, letters"):
        RejectParams(units="syllables")


def test_the_open_decoder_keeps_distinct_alternatives_best_first():
    from teachbot.speech.openvocab import OpenRecogniser, OpenVocabParams

    heard = OpenRecogniser().recognise(synthesise("pick up the red ball on the table"))
    assert heard.alternatives[0] == heard.text
    assert 1 < len(heard.alternatives) <= OpenVocabParams().alternatives
    assert len(set(heard.alternatives)) == len(heard.alternatives)
    one = OpenRecogniser(OpenVocabParams(alternatives=1)).recognise(
        synthesise("pick up the red ball on the table"))
    assert one.alternatives == (one.text,)
    with pytest.raises(ValueError, match="alternatives must be an int >= 1"):
        OpenVocabParams(alternatives=0)


def test_a_second_look_is_taken_only_in_doubt_and_never_lowers_the_score():
    from teachbot.evaluation.speech import conversation_recogniser

    grammar = conversation_recogniser()
    audio = synthesise("send an email to my boss")  # forced onto a command: in doubt
    first = grammar.recognise(audio)
    looks = {mode: CheckedRecogniser(grammar, params=RejectParams(second_look=mode)).check(
        audio, first) for mode in ("never", "doubt", "always")}
    assert looks["never"].looks == 1 and looks["always"].looks == 2
    assert looks["doubt"].looks == 2 and looks["doubt"].rejected  # below the threshold
    assert looks["doubt"].first_score == pytest.approx(looks["never"].score)
    assert looks["always"].score >= looks["never"].score
    assert looks["doubt"].score == pytest.approx(looks["always"].score)
    sure = grammar.recognise(synthesise("what is that"))
    assert CheckedRecogniser(grammar, params=RejectParams()).check(
        synthesise("what is that"), sure).looks == 1  # agreed at once: no second look
    with pytest.raises(ValueError, match="second_look must be one of doubt, always, never"):
        RejectParams(second_look="sometimes")
