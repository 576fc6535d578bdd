"""Start-up of the command line (issue 11 §1): building the parser of every command
imports no heavy library; a command's heavy parts load when it runs."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from teachbot.interfaces.cli import build_parser, main
from teachbot.interfaces.lazy import LazyChoices

HEAVY = ("numpy", "cv2", "sqlalchemy", "mujoco", "scipy", "sklearn", "fastapi", "uvicorn",
         "tqdm", "pocketsphinx", "teachbot.vision", "teachbot.knowledge", "teachbot.robot",
         "teachbot.types", "teachbot.evaluation.objects")

PROBE = """
import json, sys
from teachbot.interfaces.cli import build_parser
parser = build_parser()
sub = next(a for a in parser._actions if a.dest == "command")
print(json.dumps({"loaded": [m for m in %r if m in sys.modules],
                  "commands": sorted(sub.choices)}))
"""


def _probe() -> dict:
    done = subprocess.run([sys.executable, "-c", PROBE % (HEAVY,)], capture_output=True,
                          text=True, timeout=60, check=True)
    return json.loads(done.stdout)


def test_building_the_parser_imports_nothing_heavy():
    seen = _probe()
    assert seen["loaded"] == [], f"building the parser imported {seen['loaded']}"
    # and it is the whole parser, not a smaller one
    for name in ("chat", "demo", "detect", "evaluate", "sim", "shapes", "train-tracking",
                 "say", "listen", "hardware", "serve"):
        assert name in seen["commands"]


def test_help_lists_every_command(capsys):
    with pytest.raises(SystemExit) as stop:
        main(["--help"])
    assert stop.value.code == 0
    out = capsys.readouterr().out
    assert "detect" in out and "evaluate" in out and "train-tracking" in out


def test_lazy_choices_load_only_when_asked():
    calls = []

    def load():
        calls.append(1)
        return ("red", "blue")

    choices = LazyChoices(load)
    assert not choices.loaded and calls == []
    assert "red" in choices and "pink" not in choices
    assert list(choices) == ["red", "blue"] and len(choices) == 2 and choices[1] == "blue"
    assert calls == [1]  # loaded once


def test_detect_colour_choices_are_checked_and_listed(capsys):
    with pytest.raises(SystemExit) as stop:
        main(["detect", "x.png", "--colour", "pink"])
    assert stop.value.code == 2
    err = capsys.readouterr().err
    assert "invalid choice: 'pink'" in err and "'red'" in err and "'any'" in err


def test_detect_colour_choices_are_not_loaded_by_building_the_parser():
    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command")
    colour = next(a for a in sub.choices["detect"]._actions if a.dest == "colour")
    assert isinstance(colour.choices, LazyChoices) and not colour.choices.loaded


def test_evaluate_names_the_areas_for_an_unknown_one(capsys):
    with pytest.raises(SystemExit) as stop:
        main(["evaluate", "nosuch"])
    assert stop.value.code == 2
    err = capsys.readouterr().err
    assert "invalid choice: 'nosuch'" in err and "'objects'" in err and "'pid'" in err


def test_evaluate_area_help_reaches_the_area(capsys):
    with pytest.raises(SystemExit) as stop:
        main(["evaluate", "objects", "--help"])
    assert stop.value.code == 0
    assert "usage: teachbot evaluate objects" in capsys.readouterr().out


def test_an_area_named_like_its_module_imports_only_that_module():
    probe = ("import sys\n"
             "from teachbot.interfaces.commands.evaluate import area_parser\n"
             "area_parser('objects')\n"
             "print(sorted(m for m in sys.modules if m.startswith('teachbot.evaluation.')))\n")
    done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                          timeout=120, check=True)
    loaded = done.stdout.strip()
    assert "teachbot.evaluation.objects" in loaded and "teachbot.evaluation.control" not in loaded
