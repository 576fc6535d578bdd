"""Cutting sound into utterances (real espeak-ng audio) and the microphone's absence."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from teachbot.speech.listen import (
    Microphone,
    VadParams,
    speech_spans,
    split_utterances,
    utterances_from_wavs,
)
from teachbot.speech.tts import Audio, SpeechUnavailable, resample, synthesise, write_wav


def _recording(*texts: str, gap_s: float = 1.0, noise: float = 40.0) -> tuple[Audio, list]:
    """Utterances separated by room noise, as a microphone would give them."""
    rng = np.random.default_rng(0)
    parts, bounds, pos = [], [], 0
    for text in texts:
        gap = rng.normal(0, noise, int(16000 * gap_s))
        speech = resample(synthesise(text), 16000).samples.astype(np.float64)
        speech = speech + rng.normal(0, noise, speech.shape)
        parts += [gap, speech]
        pos += len(gap)
        bounds.append((pos, pos + len(speech)))
        pos += len(speech)
    parts.append(rng.normal(0, noise, int(16000 * gap_s)))
    samples = np.clip(np.concatenate(parts), -32768, 32767).astype(np.int16)
    return Audio(samples, 16000), bounds


def test_two_commands_in_one_recording_are_two_utterances():
    audio, bounds = _recording("find the red ball", "where is the blue cube")
    spans = speech_spans(audio)
    assert len(spans) == 2
    for (a, b), (ta, tb) in zip(spans, bounds, strict=True):
        assert a <= ta + 1600 and b >= tb - 3200  # within 0.1 s / 0.2 s of the speech


def test_cut_utterances_are_recognised():
    import warnings

    from teachbot.agent.voice import lexicon_words
    from teachbot.speech.asr import GrammarRecogniser

    audio, _ = _recording("find the red ball", "bring the blue cube")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        recogniser = GrammarRecogniser.from_words(lexicon_words())
    from teachbot.language import parse

    heard = [parse(recogniser.recognise(u).text, language="en")
             for u in split_utterances(audio)]
    assert [(c.intent.value, c.object.colour, c.object.type) for c in heard] == [
        ("find", "red", "ball"), ("bring", "blue", "cube")]


def test_silence_and_clicks_are_no_utterance():
    rng = np.random.default_rng(1)
    samples = rng.normal(0, 30, 32000)
    samples[16000:16040] = 20000  # a 2.5 ms click
    audio = Audio(np.clip(samples, -32768, 32767).astype(np.int16), 16000)
    assert split_utterances(audio) == []


def test_wav_files_give_their_utterances_in_order(tmp_path):
    one, _ = _recording("yes")
    two, _ = _recording("find the banana", "stop")
    write_wav(one, tmp_path / "a.wav")
    write_wav(two, tmp_path / "b.wav")
    got = [(p.name, round(u.duration, 1)) for p, u in
           utterances_from_wavs([tmp_path / "a.wav", tmp_path / "b.wav"])]
    assert [name for name, _ in got] == ["a.wav", "b.wav", "b.wav"]


def test_a_missing_wav_is_named(tmp_path):
    with pytest.raises(ValueError, match="no WAV file"):
        list(utterances_from_wavs([tmp_path / "nope.wav"]))


@settings(max_examples=40, deadline=None)
@given(st.lists(st.integers(-32768, 32767), max_size=4000), st.sampled_from([8000, 16000]))
def test_any_samples_never_crash_the_detector(values, rate):
    audio = Audio(np.array(values, dtype=np.int16), rate)
    for a, b in speech_spans(audio):
        assert 0 <= a < b <= len(values)


def test_bad_vad_parameters_are_refused():
    with pytest.raises(ValueError, match="max_gap_s must be positive"):
        VadParams(max_gap_s=0)


def test_no_microphone_is_said_plainly():
    try:
        mic = Microphone()
    except SpeechUnavailable as exc:
        assert "microphone" in str(exc) and "--listen" in str(exc)
    else:  # a machine with a real input device: it must name it
        assert mic.device_name
