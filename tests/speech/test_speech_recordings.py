"""Reading the recordings of people (pocketsphinx's test data) and their transcripts."""

from __future__ import annotations

import numpy as np
import pytest

from teachbot.speech.recordings import (
    GOFORWARD_TEXT,
    RecordingsMissing,
    cards_grammar,
    parse_transcription,
    pocketsphinx_recordings,
    read_raw,
)
from teachbot.speech.tts import synthesise, write_wav


def test_sphinx_transcriptions_are_read():
    text = "<s> ten of clubs  </s> (001)\n\n<s> Five five </s> (004)\n"
    assert parse_transcription(text) == {"001": "ten of clubs", "004": "five five"}
    with pytest.raises(ValueError, match="line 1"):
        parse_transcription("ten of clubs without an id")


def test_missing_recordings_say_how_to_fetch_them(tmp_path):
    with pytest.raises(RecordingsMissing, match="make speech-data"):
        pocketsphinx_recordings(tmp_path / "nowhere")


def test_a_folder_laid_out_like_pocketsphinx_test_data_is_read(tmp_path):
    data = tmp_path / "test" / "data"
    (data / "cards").mkdir(parents=True)
    speech = synthesise("go forward ten meters")
    (data / "goforward.raw").write_bytes(speech.samples.astype("<i2").tobytes())
    write_wav(synthesise("ten of clubs"), data / "cards" / "001.wav")
    write_wav(synthesise("five five"), data / "cards" / "002.wav")  # no transcript: left out
    (data / "cards" / "cards.transcription").write_text("<s> ten of clubs </s> (001)\n")
    (data / "cards" / "cards.gram").write_text("#JSGF V1.0;\ngrammar cards;\n")
    found = pocketsphinx_recordings(tmp_path)
    assert [(r.corpus, r.name, r.transcript) for r in found] == [
        ("goforward", "goforward", GOFORWARD_TEXT), ("cards", "001", "ten of clubs")]
    assert np.array_equal(found[0].audio.samples, speech.samples)
    assert cards_grammar(tmp_path).startswith("#JSGF")


def test_raw_audio_needs_samples(tmp_path):
    (tmp_path / "one.raw").write_bytes(b"\x01")
    with pytest.raises(ValueError, match="no audio"):
        read_raw(tmp_path / "one.raw")
