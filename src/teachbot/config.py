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
    gl_backend: str = "osmesa"
    width: int = 320
    height: int = 240


@dataclass(frozen=True)
class Settings:
    data_dir: str = "../shared/data"
    vision: VisionSettings = field(default_factory=VisionSettings)
    knowledge: KnowledgeSettings = field(default_factory=KnowledgeSettings)
    sim: SimSettings = field(default_factory=SimSettings)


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
        A TOML file with sections ``[vision]``, ``[knowledge]``, ``[sim]`` and
        top-level keys such as ``data_dir``.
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
