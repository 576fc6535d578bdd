"""``teachbot say`` / ``teachbot listen`` / ``teachbot evaluate speech`` end to end."""

from __future__ import annotations

import json

from teachbot.interfaces.cli import main
from teachbot.speech.tts import read_wav


def test_say_then_listen(tmp_path, capsys):
    wav = tmp_path / "cmd.wav"
    assert main(["say", "bring the blue cube", "--out", str(wav)]) == 0
    audio = read_wav(wav)
    assert audio.sample_rate == 22050 and audio.duration > 0.5
    capsys.readouterr()
    assert main(["listen", str(wav), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["text"] == "bring the blue cube" and not out["rejected"]
    assert out["intent"] == "bring"
    assert out["object"]["colour"] == "blue"


def test_say_arabic_and_listen_text(tmp_path, capsys):
    wav = tmp_path / "ar.wav"
    assert main(["say", "أين الكرة", "--lang", "ar", "--out", str(wav)]) == 0
    assert read_wav(wav).duration > 0.3
    en = tmp_path / "en.wav"
    assert main(["say", "find the red ball", "--out", str(en)]) == 0
    capsys.readouterr()
    assert main(["listen", str(en)]) == 0
    out = capsys.readouterr().out
    assert "heard:" in out and "intent: find" in out


def test_errors_exit_2(tmp_path, capsys):
    assert main(["say", "hi", "--voice", "no-such-voice", "--out", str(tmp_path / "x.wav")]) == 2
    assert "no-such-voice" in capsys.readouterr().err
    assert main(["listen", str(tmp_path / "missing.wav")]) == 2
    assert "no WAV file" in capsys.readouterr().err
