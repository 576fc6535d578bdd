"""Settings of the hardware drivers: sections ``[camera]``, ``[arm]`` and ``[base]``
of :class:`teachbot.config.Settings` (defined there, so the one settings object
carries them; re-exported here for the drivers)."""

from __future__ import annotations

from teachbot.config import ArmSettings, BaseSettings, CameraSettings

__all__ = ["ArmSettings", "BaseSettings", "CameraSettings"]
