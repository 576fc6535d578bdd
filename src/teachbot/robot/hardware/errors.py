"""The one error type of the hardware drivers: it names the port or device."""

from __future__ import annotations


class HardwareError(RuntimeError):
    """A part that is absent, silent or answering nonsense; the message names
    its port or device and what to check."""
