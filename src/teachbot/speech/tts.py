"""Text to speech with the espeak-ng program (seed 000 §2D: Arabic TTS with MBROLA).

espeak-ng is run as a subprocess with ``--stdout``; it writes a 16-bit mono
WAV at 22,050 Hz. English uses the ``en-us`` voice, Arabic the ``ar`` voice,
or an MBROLA diphone voice (``mb-ar1`` / ``mb-ar2``) when the ``mbrola``
program and its voice files are installed (Debian contrib: ``mbrola``,
``mbrola-ar1``, ``mbrola-ar2``).
"""

from __future__ import annotations

import shutil
import struct
import subprocess
import wave
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np
from scipy.signal import resample_poly

ESPEAK = "espeak-ng"
DEFAULT_VOICES = {"en": "en-us", "ar": "ar"}
MBROLA_VOICES = {"ar": ("mb-ar1", "mb-ar2")}
MBROLA_DIRS = (Path("/usr/share/mbrola"), Path("/usr/share/mbrola/voices"))
LANGUAGES = tuple(DEFAULT_VOICES)
_TIMEOUT_S = 60
MAX_SAMPLE_RATE = 384_000  # the highest rate of common audio hardware


class SpeechUnavailable(RuntimeError):
    """A speech program, voice or model is not installed; the message names the package."""


@dataclass(frozen=True)
class Audio:
    """Mono audio.

    Attributes
    ----------
    samples : numpy.ndarray
        1-D int16 samples.
    sample_rate : int
        Samples per second.
    """

    samples: np.ndarray
    sample_rate: int

    @property
    def duration(self) -> float:
        """Length in seconds."""
        return len(self.samples) / self.sample_rate


def _espeak_path() -> str:
    path = shutil.which(ESPEAK)
    if path is None:
        raise SpeechUnavailable(
            "espeak-ng is not installed; install the Debian package: apt-get install espeak-ng"
        )
    return path


@lru_cache(maxsize=4)
def available_voices(kind: str = "") -> frozenset[str]:
    """Voice names espeak-ng lists (``kind="mb"`` for the MBROLA voice definitions)."""
    args = [_espeak_path(), f"--voices={kind}" if kind else "--voices"]
    listing = subprocess.run(args, capture_output=True, text=True, timeout=_TIMEOUT_S).stdout
    names = set()
    for line in listing.splitlines()[1:]:
        fields = line.split()
        if len(fields) >= 5:
            names.add(fields[1])  # language code (en-us, ar)
            names.add(Path(fields[4]).name)  # file name (mb-ar1, en-US)
            names.add(fields[3])  # voice name
    return frozenset(names)


def mbrola_installed(voice: str) -> bool:
    """Whether an MBROLA voice (``"mb-ar1"``) can really speak: program, definition, data."""
    data_name = voice.removeprefix("mb-")
    return (
        shutil.which("mbrola") is not None
        and voice in available_voices("mb")
        and any((d / data_name).exists() for d in MBROLA_DIRS)
    )


def default_voice(language: str) -> str:
    """The voice used for a language: an installed MBROLA voice first for Arabic."""
    if language not in DEFAULT_VOICES:
        raise ValueError(f"language must be one of {LANGUAGES}, got {language!r}")
    for voice in MBROLA_VOICES.get(language, ()):
        if mbrola_installed(voice):
            return voice
    return DEFAULT_VOICES[language]


def _check_voice(voice: str) -> None:
    if voice.startswith("mb-"):
        if not mbrola_installed(voice):
            raise SpeechUnavailable(
                f"MBROLA voice {voice!r} is not installed; it needs the Debian packages "
                f"mbrola and mbrola-{voice.removeprefix('mb-')} (contrib)"
            )
        return
    base = voice.split("+", 1)[0]  # "en-us+m3": a voice plus a variant
    if base.lower() not in {v.lower() for v in available_voices()}:
        raise SpeechUnavailable(
            f"espeak-ng has no voice {voice!r}; install espeak-ng-data "
            f"(see espeak-ng --voices for the installed ones)"
        )


def parse_wav_bytes(data: bytes) -> Audio:
    """Read 16-bit PCM WAV bytes, also the streamed kind whose sizes are placeholders.

    espeak-ng writing to a pipe cannot seek back, so its RIFF and data sizes
    are 0x7fffffff-like; the samples are simply everything after the header.
    """
    if len(data) < 12 or data[:4] != b"RIFF" or data[8:12] != b"WAVE":
        raise ValueError(f"not a RIFF/WAVE stream ({len(data)} bytes, starts {data[:12]!r})")
    pos, sample_rate, channels, bits = 12, None, 1, 16
    while pos + 8 <= len(data):
        chunk_id, size = data[pos : pos + 4], struct.unpack("<I", data[pos + 4 : pos + 8])[0]
        body = pos + 8
        if chunk_id == b"fmt ":
            if size < 16 or body + 16 > len(data):
                raise ValueError(
                    f"WAV fmt chunk is cut short ({len(data) - body} of 16 bytes; the file is "
                    "truncated or not a PCM WAV)"
                )
            _, channels, sample_rate, _, _, bits = struct.unpack("<HHIIHH", data[body : body + 16])
            if channels < 1:
                raise ValueError("WAV file says it has 0 channels; 1 (mono) or more is accepted")
            if not 1 <= sample_rate <= MAX_SAMPLE_RATE:
                raise ValueError(
                    f"WAV sample rate {sample_rate} Hz is out of range; "
                    f"1..{MAX_SAMPLE_RATE} Hz is accepted"
                )
        elif chunk_id == b"data":
            if sample_rate is None:
                raise ValueError("WAV data chunk before its fmt chunk")
            if bits != 16:
                raise ValueError(f"only 16-bit PCM WAV is read, got {bits} bits")
            payload = data[body : body + min(size, len(data) - body)]
            payload = payload[: len(payload) // (2 * channels) * 2 * channels]
            samples = np.frombuffer(payload, dtype="<i2").reshape(-1, channels)
            mono = samples.mean(axis=1).astype(np.int16) if channels > 1 else samples[:, 0]
            return Audio(np.ascontiguousarray(mono, dtype=np.int16), int(sample_rate))
        pos = body + size + (size & 1)
    raise ValueError(
        f"WAV stream has no data chunk ({len(data)} bytes: truncated, or not an audio WAV)"
    )


def synthesise(
    text: str,
    *,
    language: str = "en",
    voice: str | None = None,
    rate: int | None = None,
) -> Audio:
    """Speak ``text`` with espeak-ng.

    Parameters
    ----------
    text : str
        What to say (UTF-8; Arabic script for ``language="ar"``).
    language : {"en", "ar"}
        Picks the default voice: ``en-us``, or for Arabic ``mb-ar1`` / ``mb-ar2``
        when MBROLA is installed, else espeak-ng's own ``ar``.
    voice : str, optional
        An explicit espeak-ng voice name (``"en-us"``, ``"ar"``, ``"mb-ar2"``).
    rate : int, optional
        Words per minute (espeak-ng ``-s``; 80..450, its default is 175).

    Returns
    -------
    Audio
        int16 mono samples at espeak-ng's rate (22,050 Hz).

    Raises
    ------
    ValueError
        For a non-str or empty text, an unknown language or a bad rate.
    SpeechUnavailable
        When espeak-ng or the voice is not installed.
    """
    if not isinstance(text, str) or not text.strip():
        raise ValueError(f"text must be a non-empty str, got {text!r}")
    if language not in DEFAULT_VOICES:
        raise ValueError(f"language must be one of {LANGUAGES}, got {language!r}")
    if rate is not None and not (isinstance(rate, int) and 80 <= rate <= 450):
        raise ValueError(f"rate must be an int of words per minute in 80..450, got {rate!r}")
    program = _espeak_path()
    voice = voice or default_voice(language)
    _check_voice(voice)
    args = [program, "-v", voice, "--stdout"]
    if rate is not None:
        args += ["-s", str(rate)]
    # text on stdin: never read as an option, any length
    done = subprocess.run(args, input=text.encode("utf-8"), capture_output=True, timeout=_TIMEOUT_S)
    if done.returncode != 0 or len(done.stdout) <= 44:
        message = done.stderr.decode("utf-8", "replace").strip()
        raise SpeechUnavailable(f"espeak-ng voice {voice!r} produced no audio: {message}")
    return parse_wav_bytes(done.stdout)


def resample(audio: Audio, rate: int) -> Audio:
    """The same sound at another sample rate (polyphase filter, scipy)."""
    if not isinstance(rate, int) or rate <= 0:
        raise ValueError(f"rate must be a positive int, got {rate!r}")
    if rate == audio.sample_rate:
        return audio
    g = np.gcd(rate, audio.sample_rate)
    out = resample_poly(audio.samples.astype(np.float64), rate // g, audio.sample_rate // g)
    return Audio(np.clip(np.rint(out), -32768, 32767).astype(np.int16), rate)


def write_wav(audio: Audio, path: str | Path) -> Path:
    """Write a 16-bit mono WAV file; returns its path."""
    path = Path(path)
    if not path.parent.is_dir():
        raise ValueError(f"cannot write {path}: folder {path.parent} does not exist")
    if path.is_dir():
        raise ValueError(f"cannot write {path}: it is a folder; a .wav file name is accepted")
    with wave.open(str(path), "wb") as out:
        out.setnchannels(1)
        out.setsampwidth(2)
        out.setframerate(audio.sample_rate)
        out.writeframes(np.asarray(audio.samples, dtype="<i2").tobytes())
    return path


def read_wav(path: str | Path) -> Audio:
    """Read a 16-bit PCM WAV file (stereo is averaged to mono)."""
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"no WAV file at {path}")
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise ValueError(f"cannot read {path}: {exc.strerror or exc}") from exc
    return parse_wav_bytes(data)
