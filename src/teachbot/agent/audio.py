"""Sound in and out for interfaces that carry audio as bytes (a web page, an API).

The reply spoken as WAV bytes (espeak-ng through :mod:`teachbot.speech.tts`),
a WAV body read as :class:`~teachbot.speech.tts.Audio`, and the voice channel
that hears a Controller's conversation (:class:`teachbot.agent.voice.VoiceChannel`),
so an interface needs no import of the speech layer.
"""

from __future__ import annotations

import io
import wave
from typing import Any

import numpy as np

from teachbot.agent.voice import VoiceChannel
from teachbot.speech.tts import Audio, SpeechUnavailable, parse_wav_bytes, synthesise

__all__ = ["Audio", "read_wav", "reply_wav", "voice_channel_for"]


def reply_wav(text: str, language: str) -> bytes | None:
    """``text`` spoken in ``language`` ("en" or "ar"; others as "en") as 16-bit
    mono WAV bytes, or None where speech synthesis is not installed."""
    try:
        audio = synthesise(text, language=language if language in ("en", "ar") else "en")
    except (SpeechUnavailable, ValueError, OSError):
        return None
    buffer = io.BytesIO()
    with wave.open(buffer, "wb") as out:
        out.setnchannels(1)
        out.setsampwidth(2)
        out.setframerate(int(audio.sample_rate))
        out.writeframes(np.asarray(audio.samples, dtype="<i2").tobytes())
    return buffer.getvalue()


def read_wav(data: bytes) -> Audio:
    """A 16-bit PCM WAV body as Audio.

    Raises
    ------
    ValueError
        Saying what is wrong (not RIFF/WAVE, not 16-bit, truncated ...).
    """
    return parse_wav_bytes(data)


def voice_channel_for(controller: Any) -> VoiceChannel:
    """A voice channel whose grammar follows ``controller``'s lexicon and state."""
    return VoiceChannel(lambda: controller.dialogue.lexicon.forms("en"),
                        lambda: controller.state)
