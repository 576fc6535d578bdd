"""Speech to and from WAV files: the work behind ``teachbot say`` and ``teachbot listen``.

``say`` synthesises with espeak-ng (MBROLA for Arabic when installed); ``listen``
decodes with PocketSphinx and the lexicon grammar and parses what was heard.
Both import the speech stack (scipy, PocketSphinx), so commands import this
module only when they run.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from teachbot.agent.voice import lexicon_recogniser
from teachbot.language import parse
from teachbot.speech.tts import SpeechUnavailable, read_wav, synthesise, write_wav

__all__ = ["Heard", "Said", "SpeechUnavailable", "listen_file", "say_to_file"]


@dataclass(frozen=True)
class Said:
    """A WAV file written by :func:`say_to_file`."""

    path: Path
    seconds: float
    sample_rate: int


@dataclass(frozen=True)
class Heard:
    """What :func:`listen_file` heard in a WAV file and what the parser made of it.

    ``intent`` and ``object`` are None when nothing was accepted; ``object`` holds
    the described object's set text and number fields.
    """

    text: str
    confidence: float
    rejected: bool
    intent: str | None = None
    object: dict[str, Any] | None = field(default=None)


def say_to_file(text: str, out: str | Path, *, language: str = "en", voice: str | None = None,
                rate: int | None = None) -> Said:
    """Synthesise ``text`` and write it as a 16-bit mono WAV file.

    Raises
    ------
    ValueError
        Text, voice or rate not accepted, or an unwritable path (the message says which).
    SpeechUnavailable
        espeak-ng or the voice is not installed.
    OSError
        The file could not be written.
    """
    audio = synthesise(text, language=language, voice=voice, rate=rate)
    path = write_wav(audio, out)
    return Said(path, audio.duration, audio.sample_rate)


def listen_file(wav: str | Path, *, min_confidence: float | None = None) -> Heard:
    """Decode an English command from a WAV file (any rate) and parse it.

    Raises
    ------
    ValueError
        Not a readable 16-bit PCM WAV file.
    SpeechUnavailable
        PocketSphinx or its model is not installed.
    """
    audio = read_wav(wav)
    result = lexicon_recogniser(min_confidence=min_confidence).recognise(audio)
    command = parse(result.text, language="en") if result.text and not result.rejected else None
    heard = Heard(result.text, float(result.confidence), bool(result.rejected))
    if command is None:
        return heard
    obj = getattr(command, "object", None)
    described = None if obj is None else {
        k: v for k, v in vars(obj).items() if isinstance(v, str | int | float) and v}
    return Heard(heard.text, heard.confidence, heard.rejected, command.intent.value, described)
