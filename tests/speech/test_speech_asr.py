"""PocketSphinx grammar recogniser on real espeak-ng speech."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from teachbot.speech.asr import GrammarRecogniser, command_jsgf, grammar_regex
from teachbot.speech.tts import Audio, SpeechUnavailable, synthesise

WORDS = {
    "verb": ["find", "bring", "pick up", "show me"],
    "colour": ["red", "blue", "green", "yellow"],
    "thing": ["ball", "cube", "box", "cup"],
}
ROUND_TRIP = ("find the red ball", "bring the blue cube", "where is the green box")


@pytest.fixture(scope="module")
def recogniser():
    return GrammarRecogniser.from_words(WORDS)


def test_round_trip_commands(recogniser):
    from teachbot.evaluation.speech import word_errors

    results = {said: recogniser.recognise(synthesise(said)) for said in ROUND_TRIP}
    # measured with espeak-ng en-us: the first two exact, "box" heard as "ball"
    for said in ROUND_TRIP[:2]:
        assert results[said].text == said and not results[said].rejected
    errors = sum(word_errors(said, r.text) for said, r in results.items())
    assert 1 - errors / sum(len(s.split()) for s in ROUND_TRIP) >= 0.9


def test_phrase_list_grammar():
    recogniser = GrammarRecogniser(["yes", "no", "stop"])
    result = recogniser.recognise(synthesise("yes"))
    assert result.text == "yes" and not result.rejected and 0 < result.confidence <= 1


def test_out_of_grammar_speech_is_mostly_rejected(recogniser):
    sentences = ("the weather is nice today", "it is raining outside", "good morning everybody")
    rejected = [recogniser.recognise(synthesise(s)).rejected for s in sentences]
    assert sum(rejected) >= 2


def test_missing_dictionary_words_are_dropped_with_a_warning():
    with pytest.warns(UserWarning, match="zorblax"):
        recogniser = GrammarRecogniser.from_words({**WORDS, "thing": ["ball", "zorblax"]})
    assert "zorblax" not in recogniser.jsgf and "ball" in recogniser.jsgf


def test_arabic_is_unavailable():
    with pytest.raises(SpeechUnavailable, match="Arabic"):
        GrammarRecogniser(["نعم"], language="ar")


def test_bad_input():
    with pytest.raises(ValueError, match="JSGF"):
        GrammarRecogniser("find the ball")
    with pytest.raises(ValueError, match="language"):
        GrammarRecogniser(["yes"], language="fr")
    recogniser = GrammarRecogniser(["yes", "no"])
    with pytest.raises(ValueError, match="Audio"):
        recogniser.recognise(np.zeros(100, np.int16))
    with pytest.raises(ValueError, match="non-empty"):
        recogniser.recognise(Audio(np.zeros(0, np.int16), 16000))


def test_grammar_regex_matches_only_complete_commands():
    pattern = grammar_regex(WORDS, ("<verb> [the] <colour> <thing>",))
    assert pattern.fullmatch("pick up the red ball") and pattern.fullmatch("find blue cube")
    assert not pattern.fullmatch("find the red") and not pattern.fullmatch("grab the red ball")
    jsgf = command_jsgf(WORDS)
    assert jsgf.startswith("#JSGF") and "(pick up)" in jsgf


@settings(max_examples=25, deadline=None)
@given(st.lists(st.integers(-32768, 32767), min_size=1, max_size=4000))
def test_any_samples_never_crash(samples):
    recogniser = _NOISE_RECOGNISER
    result = recogniser.recognise(Audio(np.array(samples, np.int16), 16000))
    assert isinstance(result.text, str) and 0 <= result.confidence <= 1


_NOISE_RECOGNISER = GrammarRecogniser(["yes", "no"])


def test_language_weight_reaches_the_decoder():
    from teachbot.speech.asr import DecoderParams

    recogniser = GrammarRecogniser(["yes", "no"], params=DecoderParams(language_weight=12.0))
    assert recogniser._decoder.config["lw"] == 12.0
    assert recogniser.recognise(synthesise("no")).text == "no"


def test_default_decoder_hears_espeak_commands_through_digital_silence():
    """Dither on by default: espeak-ng's silent edges no longer break the decoder."""
    import warnings

    from teachbot.agent.voice import lexicon_words
    from teachbot.speech.asr import GrammarRecogniser
    from teachbot.speech.tts import synthesise

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        recogniser = GrammarRecogniser.from_words(lexicon_words())
    said = ["find the red ball", "bring the blue cube", "where is the green box",
            "grab the white mug", "this is a green apple", "find the banana"]
    heard = [recogniser.recognise(synthesise(s)).text for s in said]
    words = sum(len(s.split()) for s in said)
    wrong = sum(sum(a != b for a, b in zip(s.split(), h.split(), strict=False))
                + abs(len(s.split()) - len(h.split())) for s, h in zip(said, heard, strict=True))
    assert 1 - wrong / words >= 0.8, list(zip(said, heard, strict=True))


def test_each_utterance_decodes_as_if_it_were_the_first(recogniser):
    """Decode order does not matter: CMN, noise estimate and dither restart per utterance."""
    said = (*ROUND_TRIP, "the weather is nice today", "pick up the yellow cup")
    audios = [synthesise(s) for s in said]

    def decode(order):
        return {i: (r.text, r.score, r.confidence)
                for i in order for r in [recogniser.recognise(audios[i])]}

    forward = decode(range(len(audios)))
    backward = decode(reversed(range(len(audios))))
    assert forward == backward
    fresh = GrammarRecogniser.from_words(WORDS).recognise(audios[-1])
    assert (fresh.text, fresh.score, fresh.confidence) == forward[len(audios) - 1]


def test_decoder_params_reach_pocketsphinx_and_are_checked():
    from teachbot.speech.asr import DecoderParams

    options = DecoderParams(word_insertion=0.5, use_filler=False).options()
    assert options == {"dither": True, "seed": 7, "lw": 10.0, "wip": 0.5, "fsgusefiller": False,
                       "topn": 8}
    assert DecoderParams(language_weight=None, top_gaussians=None).options() == {
        "dither": True, "seed": 7}
    recogniser = GrammarRecogniser(["yes", "no"], params=DecoderParams(language_weight=8.0,
                                                                      pbeam=1e-50))
    assert recogniser._decoder.config["lw"] == 8.0
    assert recogniser._decoder.config["pbeam"] == pytest.approx(1e-50)
    assert GrammarRecogniser(["yes", "no"])._decoder.config["lw"] == 10.0  # the default
    assert GrammarRecogniser(["yes", "no"])._decoder.config["topn"] == 8
    with pytest.raises(ValueError, match="top_gaussians must be an int >= 1"):
        DecoderParams(top_gaussians=0)
    with pytest.raises(ValueError, match="language_weight must be > 0"):
        DecoderParams(language_weight=-1.0)
