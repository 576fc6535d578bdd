"""teachbot.speech: espeak-ng text to speech and PocketSphinx grammar recognition."""

from teachbot.speech.asr import GrammarRecogniser, Recognition, command_jsgf, phrases_jsgf
from teachbot.speech.tts import (
    Audio,
    SpeechUnavailable,
    read_wav,
    resample,
    synthesise,
    write_wav,
)

__all__ = [
    "Audio",
    "GrammarRecogniser",
    "Recognition",
    "SpeechUnavailable",
    "command_jsgf",
    "phrases_jsgf",
    "read_wav",
    "resample",
    "synthesise",
    "write_wav",
]
