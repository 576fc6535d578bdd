"""The speech node: says each reply (espeak-ng) as it arrives on ``speech/say``.

``say`` is also a queryable (seconds of speech made). With ``--mute`` or no
espeak-ng the text is only counted, and health says so.
"""

from __future__ import annotations

import threading
from typing import Any

from teachbot.config import Settings
from teachbot.nodes.base import NodeOptions
from teachbot.nodes.bus import Bus
from teachbot.nodes.messages import Say, decode


class Voice:
    def __init__(self, bus: Bus, mute: bool) -> None:
        self.bus = bus
        self.mute = mute
        self.said = 0
        self.seconds = 0.0
        self.last_error: str | None = None
        self.subscriber = bus.subscribe(self._on_say, "speech", "say")

    def _on_say(self, data: bytes) -> None:
        message = decode(data, Say)
        self.say(message.text, message.language)

    def say(self, text: str, language: str = "en") -> dict[str, Any]:
        self.said += 1
        if not self.mute:
            from teachbot.speech.tts import SpeechUnavailable, synthesise

            try:
                audio = synthesise(text, language=language)
                self.seconds += audio.duration
            except (SpeechUnavailable, ValueError, OSError) as exc:
                self.last_error = str(exc)
        self.bus.detail = f"said {self.said}" + (f"; {self.last_error}" if self.last_error else "")
        return {"said": self.said, "mute": self.mute, "error": self.last_error}

    def close(self) -> None:
        self.subscriber.undeclare()


def start(bus: Bus, options: NodeOptions, app: Settings, stop: threading.Event) -> Voice:
    return Voice(bus, options.mute)


def handlers(voice: Voice) -> dict:
    return {"say": voice.say}
