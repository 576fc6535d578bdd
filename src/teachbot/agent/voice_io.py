"""The voice of ``teachbot chat``: a speaker for the replies, and spoken utterances from
WAV files or the microphone.

Opening any of them needs the speech stack (espeak-ng, PocketSphinx, PortAudio);
what is missing comes back as :class:`SpeechUnavailable` naming the package.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import Any

from teachbot.speech.listen import Microphone, utterances_from_wavs
from teachbot.speech.queue import SpeechQueue, VoiceParams
from teachbot.speech.tts import SpeechUnavailable

__all__ = ["SpeechQueue", "SpeechUnavailable", "open_microphone", "open_speaker",
           "wav_utterances"]


def open_speaker(out_dir: str | Path | None = None, *, play: str = "auto") -> SpeechQueue:
    """A queue that speaks each reply (played when a sound device is here) and writes
    it to ``out_dir/reply-NNN.wav`` when given.

    Raises
    ------
    ValueError
        espeak-ng is missing or ``out_dir`` cannot be used (the message says which).
    """
    try:
        return SpeechQueue(VoiceParams(play=play), out_dir=out_dir)
    except (SpeechUnavailable, OSError) as exc:
        raise ValueError(f"cannot speak: {exc}") from exc


def wav_utterances(paths: Sequence[str | Path]) -> Iterator[Any]:
    """The utterances in these WAV files, cut by voice activity, as audio."""
    return (audio for _path, audio in utterances_from_wavs(paths))


def open_microphone() -> Microphone:
    """The default microphone (raises :class:`SpeechUnavailable` without one)."""
    return Microphone()
