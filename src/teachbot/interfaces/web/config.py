"""Parameters of the web server (one typed dataclass, built at the edge by ``teachbot serve``)."""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Any


@dataclass(frozen=True)
class WebParams:
    """What the server allows and how it guards the robot.

    Attributes
    ----------
    max_body_bytes : int
        Largest request body (JSON or upload); larger ones get 413.
    max_ws_message_bytes : int
        Largest WebSocket message; larger ones close the socket with code 1009.
    rate_per_s, rate_burst : float
        Token-bucket rate limit per client (address + ``X-Teachbot-Client``
        header); past it, 429 with ``Retry-After``.
    max_pending : int
        Requests waiting for the robot's one worker at most; more get 503.
    watchdog_s : float
        Motion stops when the client that started it is silent this long.
    max_text_chars : int
        Longest utterance accepted by ``say``.
    audio_cache : int
        Reply WAVs kept for the page to fetch (oldest dropped first).
    speak : bool
        Synthesise every reply with espeak-ng (audio URL in the turn).
    tick_s : float
        Simulated time stepped per motion tick while the base moves.
    """

    max_body_bytes: int = 2_000_000
    max_ws_message_bytes: int = 16_384
    rate_per_s: float = 20.0
    rate_burst: float = 40.0
    max_pending: int = 64
    watchdog_s: float = 1.0
    max_text_chars: int = 500
    audio_cache: int = 64
    speak: bool = True
    tick_s: float = 0.1

    def __post_init__(self) -> None:
        for name in ("max_body_bytes", "max_ws_message_bytes", "max_pending", "max_text_chars",
                     "audio_cache"):
            if int(getattr(self, name)) < 1:
                raise ValueError(f"{name} must be >= 1, got {getattr(self, name)!r}")
        for name in ("rate_per_s", "rate_burst", "watchdog_s", "tick_s"):
            if not float(getattr(self, name)) > 0:
                raise ValueError(f"{name} must be > 0, got {getattr(self, name)!r}")

    @classmethod
    def from_settings(cls, web: Any, **over: Any) -> WebParams:
        """The limits of the settings' ``[web]`` section (``teachbot.config.WebSettings``),
        with ``over`` (command options) winning."""
        mine = {f.name for f in fields(cls)}
        values = {f.name: getattr(web, f.name) for f in fields(web) if f.name in mine}
        values.update({k: v for k, v in over.items() if v is not None})
        return cls(**values)

