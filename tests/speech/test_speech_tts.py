"""espeak-ng text to speech, run for real."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from teachbot.speech.tts import (
    Audio,
    SpeechUnavailable,
    default_voice,
    read_wav,
    resample,
    synthesise,
    write_wav,
)


def test_english_is_22050_hz_int16_speech():
    audio = synthesise("find the red ball")
    assert audio.sample_rate == 22050 and audio.samples.dtype == np.int16
    assert 0.5 < audio.duration < 5
    assert np.abs(audio.samples).max() > 1000  # not silence


def test_arabic_produces_audio():
    audio = synthesise("أين الكرة الحمراء", language="ar")
    assert audio.duration > 0.3 and np.abs(audio.samples).max() > 1000
    assert default_voice("ar") in {"ar", "mb-ar1", "mb-ar2"}


def test_faster_rate_is_shorter():
    slow = synthesise("bring the blue cube", rate=100)
    fast = synthesise("bring the blue cube", rate=300)
    assert fast.duration < 0.7 * slow.duration


def test_missing_voice_names_the_package():
    with pytest.raises(SpeechUnavailable, match="espeak-ng"):
        synthesise("hello", voice="no-such-voice")
    # MBROLA voice definitions ship with espeak-ng, the diphone data does not here
    if default_voice("ar") == "ar":
        with pytest.raises(SpeechUnavailable, match="mbrola-ar1"):
            synthesise("مرحبا", language="ar", voice="mb-ar1")
    assert issubclass(SpeechUnavailable, RuntimeError)


@pytest.mark.parametrize("bad", ["", "   ", None, 3])
def test_bad_text_is_a_value_error(bad):
    with pytest.raises(ValueError, match="text"):
        synthesise(bad)


def test_bad_language_and_rate():
    with pytest.raises(ValueError, match="language"):
        synthesise("hi", language="fr")
    with pytest.raises(ValueError, match="rate"):
        synthesise("hi", rate=5)


def test_wav_round_trip_and_resample(tmp_path):
    audio = synthesise("where is the green box")
    back = read_wav(write_wav(audio, tmp_path / "a.wav"))
    assert back.sample_rate == audio.sample_rate
    np.testing.assert_array_equal(back.samples, audio.samples)
    low = resample(audio, 16000)
    assert low.sample_rate == 16000 and low.samples.dtype == np.int16
    assert abs(low.duration - audio.duration) < 0.01


def test_resample_keeps_a_tone():
    t = np.arange(22050) / 22050
    tone = Audio((8000 * np.sin(2 * np.pi * 440 * t)).astype(np.int16), 22050)
    low = resample(tone, 16000)
    spectrum = np.abs(np.fft.rfft(low.samples.astype(float)))
    assert abs(np.argmax(spectrum) * 16000 / len(low.samples) - 440) < 2
    with pytest.raises(ValueError, match="rate"):
        resample(tone, 0)


@settings(max_examples=15, deadline=None)
@given(st.text(min_size=1, max_size=30).filter(str.strip))
def test_any_text_gives_audio(text):
    audio = synthesise(text)
    assert audio.sample_rate == 22050 and audio.samples.dtype == np.int16
    assert len(audio.samples) > 0
