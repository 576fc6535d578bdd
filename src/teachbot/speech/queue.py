"""Speaking without blocking the robot: a speech queue in its own thread.

Seed 002's robot computes while it speaks. :class:`SpeechQueue` takes each
reply (``say``), synthesises it with espeak-ng in a worker thread, writes it
to a WAV file when asked and plays it when an audio device exists (``paplay``
for a PulseAudio / PipeWire server, ``aplay`` for an ALSA card). A new reply
or :meth:`SpeechQueue.stop` interrupts the one being played: a robot that is
told "stop" must not go on talking about what it was doing.

What was said is kept in :attr:`SpeechQueue.spoken` (text, voice, WAV path,
time to first audio, whether it was interrupted), so a caller can report it.
"""

from __future__ import annotations

import queue
import shutil
import subprocess
import tempfile
import threading
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path

from teachbot.speech.tts import Audio, SpeechUnavailable, default_voice, synthesise, write_wav

PLAY_MODES = ("auto", "never", "always")


@dataclass(frozen=True)
class VoiceParams:
    """How the robot speaks.

    Attributes
    ----------
    voices : mapping of language to voice name or None
        The espeak-ng voice per language (``{"en": "en-us", "ar": "mb-ar1"}``);
        None picks :func:`teachbot.speech.tts.default_voice` (MBROLA when installed).
    rate : int or None
        Words per minute (80..450); None is espeak-ng's default.
    play : {"auto", "never", "always"}
        ``auto`` plays when an audio device exists; ``always`` raises
        :class:`SpeechUnavailable` when none does; ``never`` only writes files.
    """

    voices: Mapping[str, str | None] = field(default_factory=lambda: {"en": None, "ar": None})
    rate: int | None = None
    play: str = "auto"

    def __post_init__(self) -> None:
        if self.play not in PLAY_MODES:
            raise ValueError(f"play must be one of {PLAY_MODES}, got {self.play!r}")

    def voice_for(self, language: str) -> str:
        chosen = self.voices.get(language)
        return chosen if chosen else default_voice(language)


@dataclass
class SpokenReply:
    """One reply handed to the queue and what became of it."""

    text: str
    language: str
    voice: str | None = None
    wav: Path | None = None
    queued_at: float = 0.0
    first_audio_s: float | None = None  # from say() to audio ready (synthesised)
    played: bool = False
    interrupted: bool = False
    error: str | None = None
    done: threading.Event = field(default_factory=threading.Event, repr=False)


def player_command() -> list[str] | None:
    """The command that plays a WAV file here, or None when there is no audio device."""
    if shutil.which("paplay") and shutil.which("pactl"):
        probe = subprocess.run(["pactl", "info"], capture_output=True, timeout=5)
        if probe.returncode == 0:
            return ["paplay"]
    if shutil.which("aplay"):
        probe = subprocess.run(["aplay", "-l"], capture_output=True, text=True, timeout=5)
        if probe.returncode == 0 and "card" in probe.stdout:
            return ["aplay", "-q"]
    return None


class SpeechQueue:
    """Speak replies in a worker thread; a new reply or :meth:`stop` interrupts.

    Parameters
    ----------
    params : VoiceParams
        Voices per language, rate, play mode.
    out_dir : path, optional
        When given, every reply is written there as ``reply-NNN.wav``.
    synthesise_fn, player
        Injectable for tests of the queue itself (default: espeak-ng and
        :func:`player_command`).

    Raises
    ------
    SpeechUnavailable
        With ``play="always"`` and no audio device.
    """

    def __init__(
        self,
        params: VoiceParams | None = None,
        *,
        out_dir: str | Path | None = None,
        synthesise_fn: Callable[..., Audio] = synthesise,
        player: list[str] | None = None,
    ) -> None:
        self.params = params or VoiceParams()
        self.out_dir = Path(out_dir) if out_dir is not None else None
        if self.out_dir is not None:
            self.out_dir.mkdir(parents=True, exist_ok=True)
        self._synthesise = synthesise_fn
        if player is not None or self.params.play == "never":
            self.player = player
        else:
            self.player = player_command()
        if self.params.play == "always" and self.player is None:
            raise SpeechUnavailable(
                "no audio device to play speech on (no PulseAudio server, no ALSA card); "
                "use play='auto' or write WAV files only"
            )
        self.spoken: list[SpokenReply] = []
        self._jobs: queue.Queue[SpokenReply | None] = queue.Queue()
        self._lock = threading.Lock()
        self._playing: subprocess.Popen | None = None
        self._current: SpokenReply | None = None
        self._thread = threading.Thread(target=self._work, name="teachbot-speech", daemon=True)
        self._thread.start()

    @property
    def can_play(self) -> bool:
        """Whether replies are played aloud (an audio device was found)."""
        return self.player is not None

    def say(self, text: str, language: str = "en") -> SpokenReply:
        """Queue ``text``; returns at once. Interrupts the reply being played."""
        reply = SpokenReply(text=text, language=language, queued_at=time.perf_counter())
        with self._lock:
            self.spoken.append(reply)
        self._interrupt_playback()
        self._jobs.put(reply)
        return reply

    def stop(self) -> None:
        """Stop speaking now: drop queued replies and cut the one being played."""
        with self._lock:
            if self._current is not None:
                self._current.interrupted = True
        while True:
            try:
                job = self._jobs.get_nowait()
            except queue.Empty:
                break
            if job is not None:
                job.interrupted = True
                job.done.set()
        self._interrupt_playback()

    def wait(self, timeout: float | None = None) -> bool:
        """Block until every queued reply is done; False on timeout."""
        deadline = None if timeout is None else time.monotonic() + timeout
        for reply in list(self.spoken):
            left = None if deadline is None else max(0.0, deadline - time.monotonic())
            if not reply.done.wait(left):
                return False
        return True

    def close(self) -> None:
        """Finish what is queued (files are still written), then end the thread."""
        self._jobs.put(None)
        self._thread.join(timeout=60)

    def __enter__(self) -> SpeechQueue:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # -- worker --------------------------------------------------------------

    def _interrupt_playback(self) -> None:
        with self._lock:
            playing = self._playing
        if playing is not None and playing.poll() is None:
            playing.terminate()

    def _work(self) -> None:
        index = 0
        while True:
            reply = self._jobs.get()
            if reply is None:
                return
            index += 1
            with self._lock:
                self._current = reply
            try:
                self._speak(reply, index)
            except (SpeechUnavailable, ValueError, OSError) as exc:
                reply.error = str(exc)
            finally:
                with self._lock:
                    self._current = None
                reply.done.set()

    def _speak(self, reply: SpokenReply, index: int) -> None:
        reply.voice = self.params.voice_for(reply.language)
        audio = self._synthesise(
            reply.text, language=reply.language, voice=reply.voice, rate=self.params.rate
        )
        reply.first_audio_s = time.perf_counter() - reply.queued_at
        if self.out_dir is not None:
            reply.wav = write_wav(audio, self.out_dir / f"reply-{index:03d}.wav")
        if self.player is None:
            return
        with self._lock:  # a newer reply or a stop came while this one was synthesised
            if reply.interrupted or not self._is_latest(reply):
                reply.interrupted = True
                return
        path = reply.wav
        if path is None:  # play from a temporary file when no folder was asked for
            with tempfile.NamedTemporaryFile(suffix=".wav", delete=False) as tmp:
                path = write_wav(audio, tmp.name)
        with self._lock:
            self._playing = subprocess.Popen([*self.player, str(path)])
        code = self._playing.wait()
        reply.played = code == 0
        reply.interrupted = reply.interrupted or code != 0
        if reply.wav is None:
            Path(path).unlink(missing_ok=True)

    def _is_latest(self, reply: SpokenReply) -> bool:
        return bool(self.spoken) and self.spoken[-1] is reply
