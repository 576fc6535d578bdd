"""``evaluate_edges`` on a tiny COIL-like set: grey discs and squares on black."""

from __future__ import annotations

import json
from pathlib import Path

import cv2
import numpy as np
import pytest

from teachbot.config import Settings
from teachbot.evaluation.edges import OPERATORS, EdgesParams, EdgesReport, evaluate_edges
from teachbot.interfaces.cli import main


def tiny_coil(root: Path, n: int = 12) -> Path:
    folder = root / "coil-100"
    folder.mkdir(parents=True)
    rows = ["file,label"]
    for i in range(n):
        img = np.zeros((128, 128, 3), np.uint8)
        if i % 2:
            cv2.circle(img, (64, 64), 30 + i, (90 + 10 * i, 160, 200), -1)
        else:
            cv2.rectangle(img, (30, 30), (90 - i, 100), (200, 120 + 5 * i, 60), -1)
        cv2.imwrite(str(folder / f"obj{i}.png"), img)
        rows.append(f"obj{i}.png,obj{i}")
    (folder / "labels.csv").write_text("\n".join(rows) + "\n", encoding="utf-8")
    return root


def test_report_numbers_are_in_range_and_round_trip_to_json(tmp_path):
    root = tiny_coil(tmp_path)
    seen: list[tuple[str, int, int]] = []
    report = evaluate_edges(EdgesParams(data=root, images=2), Settings(),
                            progress=lambda *a: seen.append(a))
    assert isinstance(report, EdgesReport)
    assert report.images == 2  # every 6th of 12: images 0 and 6
    assert list(report.operators) == list(OPERATORS)
    for name, m in report.operators.items():
        assert 0 < m["edge_pct"] < 50, name
        # a plain shape on black: the outline is the only edge there is
        assert m["outline_recall"] > 0.9 and m["on_outline"] > 0.9, (name, m)
        assert m["pieces"] > 0 and m["noise_gain"] > 0 and m["ms"] >= 0
    assert seen[0] == ("load", 0, 2) and ("operators", len(OPERATORS), len(OPERATORS)) in seen
    assert json.loads(json.dumps(report.to_dict())) == report.to_dict()
    assert set(report.to_dict()) == {"images", "operators"}


def test_command_prints_the_report_and_refuses_bad_counts(tmp_path, capsys):
    root = tiny_coil(tmp_path)
    assert main(["evaluate", "edges", "--data", str(root), "--images", "1", "--json"]) == 0
    printed = json.loads(capsys.readouterr().out)
    assert printed["images"] == 1 and set(printed["operators"]) == set(OPERATORS)
    assert main(["evaluate", "edges", "--data", str(root), "--images", "1"]) == 0
    assert "COIL-100, 1 images (128x128)" in capsys.readouterr().out
    assert main(["evaluate", "edges", "--data", str(root), "--images", "0"]) == 2
    assert "images must be a whole number >= 1" in capsys.readouterr().err
    with pytest.raises(ValueError, match="images"):
        EdgesParams(images=-3)


def test_evaluate_finds_every_area_in_the_front_ends_and_imports_only_the_one_asked():
    """Areas come from teachbot.interfaces.evaluate; an area asked for imports only its own
    evaluation module; no evaluation module registers a command itself."""
    import subprocess
    import sys

    probe = ("import sys\n"
             "from teachbot.interfaces.commands.evaluate import area_parser\n"
             "sub = area_parser('edges')._subparsers._group_actions[0]\n"
             "print(sorted(sub.choices))\n"
             "print(sorted(m for m in sys.modules if m.startswith('teachbot.evaluation.')))\n")
    done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                          timeout=120, check=True)
    choices, loaded = done.stdout.strip().splitlines()
    assert choices == "['edges']"
    assert "teachbot.evaluation.edges" in loaded and "teachbot.evaluation.control" not in loaded
    from teachbot.interfaces.commands.evaluate import area_parser

    every = area_parser()._subparsers._group_actions[0].choices
    assert {"edges", "lighting", "language", "dialogue", "pid", "qlearning", "perception",
            "objects", "shapes"} <= set(every)
    assert every["edges"].get_default("func").__module__ == "teachbot.interfaces.evaluate.edges"
    assert list(every) == sorted(every)
    assert {"detection", "recognition", "grasp", "skills", "speech", "edges"} <= set(every)
    import importlib
    import pkgutil

    import teachbot.evaluation as package

    for info in pkgutil.iter_modules(package.__path__):
        module = importlib.import_module(f"teachbot.evaluation.{info.name}")
        assert not callable(getattr(module, "register", None)), info.name


def test_params_refuse_any_bad_value_with_a_value_error():
    """Whatever a caller passes, a converted area's parameters either build or raise a
    ValueError naming the field -- never another exception."""
    from hypothesis import given, settings
    from hypothesis import strategies as st

    from teachbot.evaluation.control import PidParams, QlearningParams
    from teachbot.evaluation.dialogue import DialogueParams
    from teachbot.evaluation.language import LanguageParams
    from teachbot.evaluation.lighting import LightingParams
    from teachbot.evaluation.perception import PerceptionParams

    values = st.one_of(st.integers(-10**6, 10**6), st.floats(allow_nan=True), st.booleans(),
                       st.text(max_size=4), st.none(),
                       st.tuples(st.integers(-3, 3)), st.tuples())
    cases = [(EdgesParams, "images"), (LightingParams, "limit"), (LightingParams, "synthetic"),
             (LanguageParams, "repeats"), (LanguageParams, "set"), (LanguageParams, "languages"),
             (PerceptionParams, "seeds"), (PerceptionParams, "min_pixels"),
             (PerceptionParams, "view"), (PidParams, "tune_iterations"),
             (PidParams, "duration"), (QlearningParams, "horizon"),
             (QlearningParams, "train_episodes"), (DialogueParams, "repeats")]

    @settings(max_examples=150, deadline=None, derandomize=True)
    @given(case=st.sampled_from(cases), value=values)
    def check(case, value):
        cls, name = case
        try:
            cls(**{name: value})
        except ValueError as exc:
            assert name.split("_")[0] in str(exc) or "seed" in str(exc), (name, value, exc)

    check()
