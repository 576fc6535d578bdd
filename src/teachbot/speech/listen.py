"""Where the robot's ears get sound: WAV files or a microphone, cut into utterances.

:func:`split_utterances` is an energy voice-activity detector: frames louder
than the noise floor by a margin are speech, short gaps are bridged, short
bursts dropped. It is pure NumPy, so it is tested on real espeak-ng audio.
:class:`Microphone` records from the default input device with
``sounddevice`` (PortAudio) and yields utterances as they end; when there is no
device it raises :class:`~teachbot.speech.tts.SpeechUnavailable` saying so,
and the caller can fall back to typed input or ``--listen FILE``.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from teachbot.speech.tts import Audio, SpeechUnavailable, read_wav


@dataclass(frozen=True)
class VadParams:
    """Voice-activity detection.

    Attributes
    ----------
    frame_s : float
        Analysis frame length.
    margin_db : float
        A frame is speech when its energy is this far above the noise floor.
    floor_db : float
        Absolute floor (dBFS) under which nothing is speech, whatever the noise.
    max_gap_s : float
        Pauses shorter than this inside an utterance are bridged.
    min_speech_s : float
        Bursts shorter than this (clicks, coughs) are dropped.
    pad_s : float
        Silence kept on each side of an utterance (the decoder needs some).
    """

    frame_s: float = 0.02
    margin_db: float = 12.0
    floor_db: float = -50.0
    max_gap_s: float = 0.45
    min_speech_s: float = 0.2
    pad_s: float = 0.15

    def __post_init__(self) -> None:
        for name in ("frame_s", "max_gap_s", "min_speech_s"):
            if not getattr(self, name) > 0:
                raise ValueError(f"{name} must be positive, got {getattr(self, name)!r}")
        if self.pad_s < 0:
            raise ValueError(f"pad_s must be >= 0, got {self.pad_s!r}")


def frame_energies_db(audio: Audio, frame_s: float) -> np.ndarray:
    """RMS energy per frame in dB relative to full scale (int16)."""
    n = max(1, round(audio.sample_rate * frame_s))
    samples = audio.samples.astype(np.float64)
    frames = len(samples) // n
    if frames == 0:
        return np.zeros(0)
    blocks = samples[: frames * n].reshape(frames, n) / 32768.0
    rms = np.sqrt(np.mean(blocks**2, axis=1))
    return 20 * np.log10(np.maximum(rms, 1e-6))


def speech_spans(audio: Audio, params: VadParams | None = None) -> list[tuple[int, int]]:
    """``(start, end)`` sample indices of each utterance in ``audio``."""
    params = params or VadParams()
    if not isinstance(audio, Audio) or audio.samples.ndim != 1:
        raise ValueError("audio must be a mono teachbot.speech.tts.Audio")
    energy = frame_energies_db(audio, params.frame_s)
    if energy.size == 0:
        return []
    noise = float(np.percentile(energy, 10))
    threshold = max(noise + params.margin_db, params.floor_db)
    voiced = energy > threshold
    n = max(1, round(audio.sample_rate * params.frame_s))
    max_gap = round(params.max_gap_s / params.frame_s)
    min_len = round(params.min_speech_s / params.frame_s)
    spans: list[list[int]] = []
    for i in np.flatnonzero(voiced):
        if spans and i - spans[-1][1] <= max_gap:
            spans[-1][1] = int(i) + 1
        else:
            spans.append([int(i), int(i) + 1])
    pad = round(params.pad_s * audio.sample_rate)
    out = []
    for start, end in spans:
        if end - start >= min_len:
            out.append((max(0, start * n - pad), min(len(audio.samples), end * n + pad)))
    return out


def split_utterances(audio: Audio, params: VadParams | None = None) -> list[Audio]:
    """The utterances in ``audio`` (voice-activity detection), in order."""
    return [Audio(audio.samples[a:b].copy(), audio.sample_rate)
            for a, b in speech_spans(audio, params)]


def utterances_from_wavs(paths: Sequence[str | Path], params: VadParams | None = None
                         ) -> Iterator[tuple[Path, Audio]]:
    """Each utterance of each WAV file, in order, with the file it came from.

    Raises
    ------
    ValueError
        For a file that is missing or not 16-bit PCM WAV (the message names it).
    """
    for path in paths:
        audio = read_wav(path)
        if len(audio.samples) == 0 or audio.sample_rate <= 0:
            raise ValueError(f"{path}: no audio in this WAV file")
        for utterance in split_utterances(audio, params):
            yield Path(path), utterance


class Microphone:
    """Utterances from the default input device (sounddevice / PortAudio).

    Raises
    ------
    SpeechUnavailable
        When sounddevice or PortAudio is missing, or there is no input device.
    """

    def __init__(self, *, sample_rate: int = 16000, params: VadParams | None = None,
                 device: int | str | None = None) -> None:
        try:
            import sounddevice
        except (ImportError, OSError) as exc:  # OSError: the PortAudio library is absent
            raise SpeechUnavailable(
                f"no microphone support here ({exc}); install the Debian package libportaudio2 "
                "and the Python package sounddevice, or give WAV files with --listen"
            ) from exc
        try:
            info = sounddevice.query_devices(device, kind="input")
        except Exception as exc:  # PortAudio raises its own error type for 'no device'
            raise SpeechUnavailable(
                f"no microphone found ({exc}); give WAV files with --listen or type instead"
            ) from exc
        self.device_name = str(info.get("name", device))
        self._sd = sounddevice
        self.sample_rate = sample_rate
        self.params = params or VadParams()
        self.device = device

    def utterances(self, *, chunk_s: float = 0.5, max_utterance_s: float = 15.0
                   ) -> Iterator[Audio]:
        """Record until stopped, yielding each utterance once it has ended."""
        buffer = np.zeros(0, dtype=np.int16)
        with self._sd.InputStream(samplerate=self.sample_rate, channels=1, dtype="int16",
                                  device=self.device) as stream:
            while True:
                chunk, _overflow = stream.read(int(self.sample_rate * chunk_s))
                buffer = np.concatenate([buffer, chunk[:, 0]])
                audio = Audio(buffer, self.sample_rate)
                spans = speech_spans(audio, self.params)
                tail = len(buffer) - int(self.params.max_gap_s * self.sample_rate)
                done = [s for s in spans if s[1] < tail]
                for a, b in done:
                    yield Audio(buffer[a:b].copy(), self.sample_rate)
                if done:
                    buffer = buffer[done[-1][1]:]
                elif len(buffer) > max_utterance_s * self.sample_rate:
                    buffer = buffer[-int(self.params.max_gap_s * self.sample_rate):]
