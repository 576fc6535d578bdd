"""Settings: defaults embedded here, overridable by a TOML file and by
environment variables ``TEACHBOT_<SECTION>_<KEY>``.

Build one :class:`Settings` at the edge (the CLI) and pass it down; nothing
deep inside reads the environment.
"""

from __future__ import annotations

import os
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass, field, fields, replace
from pathlib import Path
from typing import Any


@dataclass(frozen=True)
class VisionSettings:
    min_area_fraction: float = 0.0005
    median_ksize: int = 3
    morph_ksize: int = 5


@dataclass(frozen=True)
class KnowledgeSettings:
    db_url: str = "sqlite:///var/teachbot.db"


@dataclass(frozen=True)
class SimSettings:
    """The simulator: renderer, head-camera size, the scene seed of ``chat --scene sim``."""

    gl_backend: str = "osmesa"
    width: int = 320
    height: int = 240
    seed: int = 0
    # arm drive: "pid" (seed 001's servo loop at 1 kHz), "pd" (MuJoCo's native PD), "plant"
    servo: str = "pid"
    # form of the PID servo loop: "positional" (seed 001 eq. 8) or "incremental" (eq. 10)
    pid_form: str = "positional"


@dataclass(frozen=True)
class GripSettings:
    """The find-approach-grip skill (metres, seconds, normalised image units);
    names as in :class:`teachbot.agent.skills.grip.GripParams`."""

    stand_off: float = 0.20
    hover_clearance: float = 0.10
    centre_threshold: float = 0.1
    centre_step: float = 0.008
    max_centre_steps: int = 40
    open_margin: float = 0.03
    lift: float = 0.12
    max_search_turns: int = 9
    drive_speed: float = 0.25
    turn_speed: float = 1.2
    verify_kind: bool = True


@dataclass(frozen=True)
class PointSettings:
    """The pointing skill; names as in :class:`teachbot.agent.skills.point.PointParams`
    (angles in degrees here)."""

    clearance: float = 0.12
    success_angle_deg: float = 10.0
    hold_seconds: float = 1.0


@dataclass(frozen=True)
class TrackSettings:
    """The tracking skill; names as in :class:`teachbot.agent.skills.track.TrackParams`."""

    threshold: float = 0.05
    step: float = 0.008
    seconds: float = 3.0
    max_lost_frames: int = 6


@dataclass(frozen=True)
class DriveSettings:
    """Base motion by command: default step of "move forward" (m) and "turn left" (deg)."""

    default_distance: float = 0.20
    default_turn_deg: float = 90.0


@dataclass(frozen=True)
class LearningSettings:
    """Learning: the recognition's "unknown" threshold (a calibrated confidence)."""

    unknown_threshold: float = 0.5


@dataclass(frozen=True)
class QLearningSettings:
    """Q-learning of the centring policy (seed 000 §2D): rates and seed."""

    alpha: float = 0.1
    gamma: float = 0.8
    seed: int = 0


@dataclass(frozen=True)
class Settings:
    data_dir: str = "../shared/data"
    vision: VisionSettings = field(default_factory=VisionSettings)
    knowledge: KnowledgeSettings = field(default_factory=KnowledgeSettings)
    sim: SimSettings = field(default_factory=SimSettings)
    grip: GripSettings = field(default_factory=GripSettings)
    point: PointSettings = field(default_factory=PointSettings)
    track: TrackSettings = field(default_factory=TrackSettings)
    drive: DriveSettings = field(default_factory=DriveSettings)
    learning: LearningSettings = field(default_factory=LearningSettings)
    qlearning: QLearningSettings = field(default_factory=QLearningSettings)


def _coerce(value: str, like: Any) -> Any:
    if isinstance(like, bool):
        return value.strip().lower() in {"1", "true", "yes", "on"}
    if isinstance(like, int):
        return int(value)
    if isinstance(like, float):
        return float(value)
    return value


def _merge(section: Any, values: Mapping[str, Any], where: str) -> Any:
    known = {f.name for f in fields(section)}
    unknown = set(values) - known
    if unknown:
        raise ValueError(f"unknown setting(s) {sorted(unknown)} in {where}; known: {sorted(known)}")
    return replace(section, **values)


def load_settings(
    path: str | os.PathLike[str] | None = None,
    *,
    environ: Mapping[str, str] | None = None,
) -> Settings:
    """Build settings from defaults, an optional TOML file, then the environment.

    Parameters
    ----------
    path : path-like, optional
        A TOML file with sections ``[vision]``, ``[knowledge]``, ``[sim]``,
        ``[grip]``, ``[point]``, ``[track]``, ``[drive]``, ``[learning]``,
        ``[qlearning]`` and top-level keys such as ``data_dir``.
    environ : mapping, optional
        Environment to read ``TEACHBOT_*`` overrides from (default: none, so
        tests are hermetic; the CLI passes ``os.environ``).
    """
    settings = Settings()
    if path is not None:
        text = Path(path).read_text(encoding="utf-8")
        try:
            data = tomllib.loads(text)
        except tomllib.TOMLDecodeError as exc:
            raise ValueError(f"settings file {path} is not valid TOML: {exc}") from exc
        top = {k: v for k, v in data.items() if not isinstance(v, dict)}
        settings = _merge(settings, top, str(path))
        for name, values in data.items():
            if isinstance(values, dict):
                if not hasattr(settings, name):
                    raise ValueError(f"unknown settings section [{name}] in {path}")
                settings = replace(
                    settings, **{name: _merge(getattr(settings, name), values, f"{path} [{name}]")}
                )
    top_names = {f.name for f in fields(settings)}
    for key, raw in (environ or {}).items():
        if not key.startswith("TEACHBOT_"):
            continue
        name = key[len("TEACHBOT_") :].lower()
        if name in top_names and not hasattr(getattr(settings, name), "__dataclass_fields__"):
            settings = replace(settings, **{name: _coerce(raw, getattr(settings, name))})
            continue
        section_name, _, option = name.partition("_")
        section = getattr(settings, section_name, None)
        is_section = hasattr(section, "__dataclass_fields__")
        if section is not None and is_section and hasattr(section, option):
            value = _coerce(raw, getattr(section, option))
            settings = replace(settings, **{section_name: replace(section, **{option: value})})
    return settings
