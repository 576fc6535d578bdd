"""The mypy gate: the strict set of ``make typecheck`` is the one pyproject.toml holds strict."""

from __future__ import annotations

import re
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "src" / "teachbot"


def _pyproject() -> dict:
    return tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))


def _strict_override() -> dict:
    overrides = _pyproject()["tool"]["mypy"]["overrides"]
    strict = [o for o in overrides if o.get("disallow_untyped_defs")]
    assert len(strict) == 1, "expected one strict override section"
    return strict[0]


def _makefile_targets() -> set[str]:
    text = (ROOT / "Makefile").read_text(encoding="utf-8")
    match = re.search(r"^TYPED_STRICT := ((?:.*\\\n)*.*)$", text, re.M)
    assert match, "Makefile has no TYPED_STRICT"
    words = match.group(1).replace("\\\n", " ").split()
    return {f"{name}.*" if flag == "-p" else name for flag, name in zip(words[::2], words[1::2],
                                                                      strict=True)}


def test_makefile_checks_exactly_the_strict_modules() -> None:
    assert _makefile_targets() == set(_strict_override()["module"])


def test_strict_modules_exist() -> None:
    for name in _strict_override()["module"]:
        parts = name.removesuffix(".*").split(".")[1:]
        path = PACKAGE.joinpath(*parts)
        assert (path / "__init__.py").is_file() or path.with_suffix(".py").is_file(), name


def test_strict_override_has_the_flags_of_strict() -> None:
    flags = _strict_override()
    for flag in ("disallow_any_generics", "disallow_subclassing_any", "disallow_untyped_calls",
                 "disallow_untyped_defs", "disallow_incomplete_defs", "check_untyped_defs",
                 "disallow_untyped_decorators", "warn_unused_ignores", "warn_return_any",
                 "strict_equality"):
        assert flags.get(flag) is True, flag
    assert flags.get("implicit_reexport") is False


def test_py_typed_marker_ships() -> None:
    assert (PACKAGE / "py.typed").is_file()
    assert "py.typed" in _pyproject()["tool"]["setuptools"]["package-data"]["teachbot"]


def test_missing_imports_are_ignored_only_for_third_party_packages() -> None:
    overrides = _pyproject()["tool"]["mypy"]["overrides"]
    ignored = [m for o in overrides if o.get("ignore_missing_imports") for m in o["module"]]
    assert ignored, "expected the untyped third-party packages by name"
    assert not [m for m in ignored if m.startswith("teachbot") or m in ("*", "*.*")]
    assert "ignore_missing_imports" not in _pyproject()["tool"]["mypy"]
