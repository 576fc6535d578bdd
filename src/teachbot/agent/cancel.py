"""Stopping a running skill from another thread: a cancel token.

A person presses stop (on the page, through the API) while the robot fetches
or tracks. The interface calls :meth:`CancelToken.cancel` from its own thread;
the skill running on the robot's thread sees it

* between phases (:func:`check_cancelled`, consulted by
  :func:`teachbot.agent.skills.run.run_phases`), and
* at every control tick of the simulated robot (the Controller hangs
  :meth:`CancelToken.check` on the world's clock while a skill runs), so the
  motion stops within one tick, not at the end of a long phase,

and ends with the cause ``"cancelled"`` (an :class:`~teachbot.types.ActionResult`
with ``cause="cancelled"``). The token reaches the skills through a context
variable (:func:`watching`), so no skill signature changes.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from contextvars import ContextVar

#: The cause a cancelled skill reports.
CANCELLED = "cancelled"


class Cancelled(Exception):
    """Raised inside a skill once its token was cancelled; ``reason`` says by whom."""

    def __init__(self, reason: str = "stop") -> None:
        super().__init__(f"cancelled: {reason}")
        self.reason = reason


class CancelToken:
    """A ``threading.Event`` with a reason: set from any thread, checked by the skill.

    Parameters
    ----------
    reason : str
        The default reason of :meth:`cancel`.
    """

    def __init__(self, reason: str = "stop") -> None:
        self._event = threading.Event()
        self._default = reason
        self.reason: str | None = None
        #: when (``time.monotonic()``) the last cancel came, or None
        self.cancelled_at: float | None = None

    def cancel(self, reason: str | None = None) -> None:
        """Ask the running skill to stop (thread-safe; idempotent)."""
        self.reason = reason or self._default
        self.cancelled_at = time.monotonic()
        self._event.set()

    def is_set(self) -> bool:
        """True once :meth:`cancel` was called and not cleared."""
        return self._event.is_set()

    @property
    def cancelled(self) -> bool:
        return self._event.is_set()

    def clear(self, *, before: float | None = None) -> None:
        """Ready for the next skill (called when a new turn starts).

        With ``before`` (a ``time.monotonic()`` instant: when the turn was
        asked for), a cancel that came after it stands: a stop pressed while a
        command waited in a queue stops that command as soon as it starts.
        """
        if before is not None and self.cancelled_at is not None and self.cancelled_at >= before:
            return
        self._event.clear()
        self.reason = None

    def wait(self, timeout: float | None = None) -> bool:
        """Block until cancelled or ``timeout`` seconds pass; True if cancelled."""
        return self._event.wait(timeout)

    def check(self, *_: object) -> None:
        """Raise :class:`Cancelled` if cancelled (usable as a world listener)."""
        if self._event.is_set():
            raise Cancelled(self.reason or self._default)


_ACTIVE: ContextVar[CancelToken | None] = ContextVar("teachbot_cancel", default=None)


def active() -> CancelToken | None:
    """The token the skill running on this thread answers to, or None."""
    return _ACTIVE.get()


def check_cancelled() -> None:
    """Raise :class:`Cancelled` if the active token (if any) was cancelled."""
    token = _ACTIVE.get()
    if token is not None:
        token.check()


@contextmanager
def watching(token: CancelToken | None) -> Iterator[CancelToken | None]:
    """Make ``token`` the active one for the skills run inside the block."""
    reset = _ACTIVE.set(token)
    try:
        yield token
    finally:
        _ACTIVE.reset(reset)


__all__ = ["CANCELLED", "CancelToken", "Cancelled", "active", "check_cancelled", "watching"]
