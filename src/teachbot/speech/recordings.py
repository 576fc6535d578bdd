"""Recordings of people: the test audio of pocketsphinx's source distribution.

``make speech-data`` fetches the pocketsphinx sdist from the package registry
(at install time, never at run time) and keeps its ``test/data`` recordings and
transcripts under ``var/speech/pocketsphinx-test`` with the licence (CMU,
BSD-style: redistribution with the copyright notice). What they say:

- ``goforward.raw``: one man, "go forward ten meters" (the unit tests' utterance;
  16 kHz raw little-endian 16-bit, no header).
- ``cards/001..005.wav``: playing cards read aloud ("ten of clubs", "five five", ...),
  with ``cards.transcription`` and the grammar ``cards.gram`` they were made for.
- ``librivox/*.wav``: five sentences of *Sense and Sensibility* (chapter 1) from a
  LibriVox public-domain audiobook, with ``transcription``.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from teachbot.speech.tts import Audio, read_wav

#: Where ``make speech-data`` puts the recordings, relative to the project root.
DEFAULT_ROOT = Path("var/speech/pocketsphinx-test")
GOFORWARD_TEXT = "go forward ten meters"
_LINE = re.compile(r"^\s*(?:<s>)?\s*(?P<text>.*?)\s*(?:</s>)?\s*\((?P<id>[^()]+)\)\s*$")


class RecordingsMissing(FileNotFoundError):
    """The recordings were not fetched; the message says how to fetch them."""


@dataclass(frozen=True)
class Recording:
    """One recorded utterance of a person and what they said."""

    corpus: str
    name: str
    audio: Audio
    transcript: str


def parse_transcription(text: str) -> dict[str, str]:
    """Sphinx transcription lines ``<s> words </s> (id)`` to ``{id: words}``.

    Raises
    ------
    ValueError
        For a non-empty line not of that form (the line is quoted).
    """
    out: dict[str, str] = {}
    for number, line in enumerate(text.splitlines(), 1):
        if not line.strip():
            continue
        match = _LINE.match(line)
        if match is None:
            raise ValueError(f"transcription line {number} is not '<s> words </s> (id)': {line!r}")
        out[match["id"].strip()] = " ".join(match["text"].lower().split())
    return out


def read_raw(path: Path, sample_rate: int = 16000) -> Audio:
    """Headerless little-endian 16-bit mono audio."""
    data = path.read_bytes()
    if len(data) < 2:
        raise ValueError(f"{path} holds no audio ({len(data)} bytes)")
    return Audio(np.frombuffer(data[: len(data) // 2 * 2], dtype="<i2").astype(np.int16),
                 sample_rate)


def data_dir(root: str | Path = DEFAULT_ROOT) -> Path:
    """The recordings' folder, or :class:`RecordingsMissing` saying how to fetch them."""
    folder = Path(root) / "test" / "data"
    if not folder.is_dir():
        raise RecordingsMissing(
            f"no recordings of people at {folder}: run 'make speech-data' (it fetches "
            "pocketsphinx's source distribution from the package registry once)"
        )
    return folder


def _with_transcripts(folder: Path, transcription: str, corpus: str) -> list[Recording]:
    said = parse_transcription((folder / transcription).read_text(encoding="utf-8"))
    out = []
    for wav in sorted(folder.glob("*.wav")):
        if wav.stem in said:
            out.append(Recording(corpus, wav.stem, read_wav(wav), said[wav.stem]))
    return out


def pocketsphinx_recordings(root: str | Path = DEFAULT_ROOT) -> list[Recording]:
    """Every recording of a person with a transcript (goforward, cards, librivox)."""
    folder = data_dir(root)
    out: list[Recording] = []
    if (folder / "goforward.raw").is_file():
        out.append(Recording("goforward", "goforward", read_raw(folder / "goforward.raw"),
                             GOFORWARD_TEXT))
    if (folder / "cards" / "cards.transcription").is_file():
        out += _with_transcripts(folder / "cards", "cards.transcription", "cards")
    if (folder / "librivox" / "transcription").is_file():
        out += _with_transcripts(folder / "librivox", "transcription", "librivox")
    if not out:
        raise RecordingsMissing(f"{folder} has none of goforward.raw, cards/, librivox/")
    return out


def cards_grammar(root: str | Path = DEFAULT_ROOT) -> str:
    """The JSGF grammar the cards recordings were made for (shipped with them)."""
    return (data_dir(root) / "cards" / "cards.gram").read_text(encoding="utf-8")
