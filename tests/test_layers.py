"""The layer rule of docs/ARCHITECTURE.md, checked on the source: a module
imports only from its own layer or layers below it."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src" / "teachbot"
LAYERS = [
    "types", "config", "io_atomic", "vision", "learning", "knowledge", "control", "robot", "speech",
    "language", "dialogue", "agent", "nodes", "evaluation", "interfaces",
]
RANK = {name: i for i, name in enumerate(LAYERS)}
# config is read at the edge but is a leaf: anyone may import the Settings type
FREE = {"types", "config", "io_atomic"}
# vision, learning and control are pure: they must not touch these
PURE = {"vision", "learning", "control"}
IMPURE_IMPORTS = {"sqlalchemy", "mujoco", "transitions", "pocketsphinx", "fastapi"}


def _layer_of(path: Path) -> str:
    rel = path.relative_to(SRC)
    return rel.parts[0].removesuffix(".py")


def _imports(path: Path) -> list[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    names = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names.extend(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names.append(node.module)
    return names


MODULES = sorted(p for p in SRC.rglob("*.py") if _layer_of(p) in RANK)


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(SRC)))
def test_imports_respect_layers(path: Path):
    layer = _layer_of(path)
    for name in _imports(path):
        parts = name.split(".")
        if parts[0] == "teachbot" and len(parts) > 1:
            target = parts[1]
            if target in FREE or target not in RANK:
                continue
            assert RANK[target] <= RANK[layer], (
                f"{path.relative_to(SRC)} ({layer}) imports {name} from the higher layer {target}"
            )
        if layer in PURE:
            assert parts[0] not in IMPURE_IMPORTS, (
                f"{path.relative_to(SRC)} is in the pure layer {layer} but imports {name}"
            )
