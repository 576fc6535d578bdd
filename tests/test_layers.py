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


# --- issue 11 §1: a thin interfaces layer -------------------------------------------

# What a module of ``interfaces`` may import from teachbot: the layers it calls into
# (agent; nodes, the layer issue 12 put between agent and interfaces for a robot of
# separate processes; evaluation) and the leaves config and types. Anything else is
# reached through a facade in agent or evaluation.
INTERFACES_MAY_IMPORT = {"agent", "nodes", "evaluation", "config", "types", "interfaces"}

# Imports allowed to break these rules for a while (a file another helper is editing,
# with the fix planned); empty: every module keeps them.
KNOWN_INTERFACE_IMPORTS: dict[str, set[str]] = {}
KNOWN_PRIVATE_IMPORTS: dict[str, set[str]] = {}
ALL_MODULES = sorted(SRC.rglob("*.py"))


def _rel(path: Path) -> str:
    return path.relative_to(SRC).as_posix()


def _imported_names(path: Path) -> list[str]:
    """Every absolute import of ``path`` as dotted names; ``from m import n`` gives
    both ``m`` and ``m.n`` (``n`` may be a module or a name in ``m``)."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    names = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names.extend(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names.append(node.module)
            names.extend(f"{node.module}.{a.name}" for a in node.names)
    return names


def _package_of(path: Path) -> str:
    parts = ("teachbot", *path.relative_to(SRC).with_suffix("").parts)
    return ".".join(parts[:-1])


def private_imports(path: Path, place: Path | None = None) -> set[str]:
    """Imports of another module's underscore names (``from m import _x``, or a
    private module ``p._m`` from outside the package ``p``) by ``path``, judged as if
    it lived at ``place`` (default: where it is)."""
    package = _package_of(place or path)
    found = set()
    for name in _imported_names(path):
        parts = name.split(".")
        if parts[0] != "teachbot":
            continue
        for i, part in enumerate(parts):
            if part.startswith("_") and not part.startswith("__"):
                owner = ".".join(parts[:i])
                if package != owner and not package.startswith(owner + "."):
                    found.add(name)
                break
    return found


def interface_imports(path: Path) -> set[str]:
    """teachbot imports of an ``interfaces`` module outside :data:`INTERFACES_MAY_IMPORT`."""
    found = set()
    for name in _imported_names(path):
        parts = name.split(".")
        if (parts[0] == "teachbot" and len(parts) > 1 and not parts[1].startswith("__")
                and parts[1] not in INTERFACES_MAY_IMPORT):
            if name.rsplit(".", 1)[0] in found:  # ``from m import n``: m is said already
                continue
            found.add(name)
    return {n for n in found if not any(n.startswith(f + ".") for f in found)}


INTERFACE_MODULES = [p for p in ALL_MODULES if _layer_of(p) == "interfaces"]


@pytest.mark.parametrize("path", INTERFACE_MODULES, ids=_rel)
def test_interfaces_import_only_agent_nodes_evaluation_config_types(path: Path):
    extra = interface_imports(path) - KNOWN_INTERFACE_IMPORTS.get(_rel(path), set())
    assert not extra, (f"{_rel(path)} imports {sorted(extra)}; interfaces may import only "
                       f"{sorted(INTERFACES_MAY_IMPORT - {'interfaces'})} (a facade in agent "
                       "or evaluation reaches the rest)")


@pytest.mark.parametrize("path", ALL_MODULES, ids=_rel)
def test_no_module_imports_another_modules_underscore_names(path: Path):
    extra = private_imports(path) - KNOWN_PRIVATE_IMPORTS.get(_rel(path), set())
    assert not extra, (f"{_rel(path)} imports the private {sorted(extra)}; make the name "
                       "public in its module, or keep the use inside that module")


@pytest.mark.parametrize("path", [p for p in ALL_MODULES if _layer_of(p) == "evaluation"],
                         ids=_rel)
def test_evaluation_never_imports_interfaces(path: Path):
    bad = [n for n in _imported_names(path) if n.startswith("teachbot.interfaces")]
    assert not bad, f"{_rel(path)} imports {bad}: the evaluation harness is below interfaces"


COMMANDS = SRC / "interfaces" / "commands"


@pytest.mark.parametrize("path", sorted(COMMANDS.glob("*.py")), ids=_rel)
def test_commands_do_not_import_each_other(path: Path):
    """A command parses, calls agent / evaluation / nodes and prints: what two commands
    share lives below them, not in one of them."""
    me = f"teachbot.interfaces.commands.{path.stem}"
    bad = [n for n in _imported_names(path)
           if n.startswith("teachbot.interfaces.commands.") and not n.startswith(me)
           and n.split(".")[3] != "__init__"]
    assert not bad, f"{_rel(path)} imports the command module(s) {bad}"


def test_the_checks_catch_what_they_forbid(tmp_path: Path):
    """The checkers themselves find a private import and a forbidden interfaces import."""
    fake = SRC / "interfaces" / "commands" / "_probe_for_test.py"
    source = ("from teachbot.vision.image import _check_array\n"
              "from teachbot.knowledge.store import KnowledgeStore\n"
              "from teachbot.agent.detection import detect_regions\n")
    probe = tmp_path / "probe.py"
    probe.write_text(source, encoding="utf-8")
    # judged as if it lived at ``fake``: the functions only read the text and the place
    assert private_imports(probe, fake) == {"teachbot.vision.image._check_array"}
    assert interface_imports(probe) == {"teachbot.vision.image", "teachbot.knowledge.store"}
    # inside its own module's package a private module is fine
    own = tmp_path / "own.py"
    own.write_text("from teachbot.evaluation._data import data_path\n", encoding="utf-8")
    assert private_imports(own, SRC / "evaluation" / "objects.py") == set()
    assert "teachbot.evaluation._data" in private_imports(own, SRC / "agent" / "story.py")
