"""``teachbot detect --mode photo``: the flag, its wiring, and what it refuses."""

import json

import cv2
import numpy as np
import pytest

from teachbot.agent.detection import DetectParams, detect_regions
from teachbot.interfaces.cli import main


def _photo(path):
    img = np.full((240, 320, 3), 250, np.uint8)
    for cx in (110, 200):  # two touching oranges with darker outlines (BGR)
        cv2.circle(img, (cx, 120), 46, (20, 140, 245), -1)
        cv2.circle(img, (cx, 120), 46, (10, 70, 150), 3)
    cv2.imwrite(str(path), img)
    return path


def _records(out: str) -> list[dict]:
    return [json.loads(line) for line in out.splitlines() if line.startswith("{")]


def test_photo_mode_splits_what_colour_mode_joins(tmp_path, capsys):
    path = _photo(tmp_path / "two.png")
    assert main(["detect", str(path), "--json", "--no-shapes"]) == 0
    colour = _records(capsys.readouterr().out)
    assert main(["detect", str(path), "--json", "--no-shapes", "--mode", "photo"]) == 0
    photo = _records(capsys.readouterr().out)
    assert [r["colour"] for r in photo] == ["orange", "orange"]
    assert len([r for r in colour if r["colour"] == "orange"]) == 1


def test_photo_mode_with_a_colour_filters_and_refuses_achromatic(tmp_path, capsys):
    path = _photo(tmp_path / "two.png")
    assert main(["detect", str(path), "--json", "--mode", "photo", "--colour", "blue"]) == 0
    assert _records(capsys.readouterr().out) == []
    assert main(["detect", str(path), "--mode", "photo", "--colour", "white"]) == 2
    assert "chromatic objects only" in capsys.readouterr().err


def test_detect_params_check_the_mode():
    with pytest.raises(ValueError, match="colour, photo"):
        DetectParams(mode="fast")


def test_detect_regions_in_photo_mode_labels_shapes(tmp_path):
    rgb = cv2.cvtColor(cv2.imread(str(_photo(tmp_path / "p.png"))), cv2.COLOR_BGR2RGB)
    _frame, regions = detect_regions(rgb, DetectParams(mode="photo"))
    assert len(regions) == 2 and all(r.shape is not None for r in regions)
