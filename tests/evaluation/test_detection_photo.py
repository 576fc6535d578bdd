"""``teachbot evaluate detection``: parts, modes, precision of all regions, the scorer fit."""

import json
from pathlib import Path

import cv2
import numpy as np
import pytest

from teachbot.evaluation.detection import (
    PARTS,
    evaluate_fruit,
    fit_scorer,
    scorer_training_set,
    select_part,
)
from teachbot.interfaces.cli import main
from teachbot.vision.photo import FEATURE_NAMES, load_scorer


def _boxed_set(root: Path, n: int = 8) -> Path:
    """n photos of one orange disc on white, each boxed, plus a green speck (not a fruit)."""
    folder = root / "fruit-detection-voc"
    (folder / "train").mkdir(parents=True)
    rows = ["file,label,xmin,ymin,xmax,ymax,width,height,split,original_path"]
    for i in range(n):
        img = np.full((240, 320, 3), 250, np.uint8)
        cx, cy, r = 90 + 12 * i, 120, 50
        cv2.circle(img, (cx, cy), r, (20, 140, 245), -1)  # BGR orange
        cv2.circle(img, (cx, cy), r, (10, 70, 150), 2)
        cv2.imwrite(str(folder / "train" / f"orange_{i}.png"), img)
        rows.append(f"train/orange_{i}.png,orange,{cx - r},{cy - r},{cx + r},{cy + r},"
                    "320,240,train,x")
    (folder / "labels.csv").write_text("\n".join(rows) + "\n", encoding="utf-8")
    return folder


def test_parts_split_by_index_without_overlap():
    images = list(range(10))
    tune = [i for i, _ in select_part(images, "tune")]
    held = [i for i, _ in select_part(images, "held-out")]
    assert held == [0, 4, 8]
    assert sorted(tune + held) == images and not set(tune) & set(held)
    assert [i for i, _ in select_part(images, "all")] == images
    with pytest.raises(ValueError, match="held-out"):
        select_part(images, "test")
    assert set(PARTS) == {"tune", "held-out", "all"}


@pytest.mark.parametrize("mode", ["colour", "photo"])
def test_both_modes_find_clear_fruit_and_report_parts(tmp_path, mode):
    folder = _boxed_set(tmp_path)
    report = evaluate_fruit(folder, max_side=800, min_area=0.005, mode=mode)
    assert report["images"] == 8 and report["boxes"] == 8
    assert report["recall"] == 1.0
    assert report["tune"]["images"] == 6 and report["held-out"]["images"] == 2
    assert report["precision_all"] == pytest.approx(1.0)
    assert report["mean_q"] > 0.8
    with pytest.raises(ValueError, match="colour, photo"):
        evaluate_fruit(folder, max_side=800, min_area=0.005, mode="magic")


def test_precision_of_all_regions_counts_what_is_not_fruit_coloured(tmp_path):
    folder = _boxed_set(tmp_path, n=4)
    img_path = folder / "train" / "orange_0.png"
    img = cv2.imread(str(img_path))
    cv2.rectangle(img, (250, 20), (310, 90), (200, 60, 20), -1)  # a blue box: no fruit
    cv2.imwrite(str(img_path), img)
    report = evaluate_fruit(folder, max_side=800, min_area=0.005, mode="colour",
                            options={"split_below": 0.0})
    assert report["regions_all"] == report["regions"] + 1
    assert report["precision_all"] < report["precision"] == 1.0


def test_fit_scorer_learns_a_separable_rule_and_refuses_one_kind():
    rng = np.random.default_rng(0)
    x = rng.normal(size=(200, len(FEATURE_NAMES)))
    y = x[:, 0] + 0.5 * x[:, 7] > 0
    scorer = fit_scorer(x, y, c=1.0)
    p = scorer.probability(x)
    assert np.mean((p > 0.5) == y) > 0.9
    with pytest.raises(ValueError, match="both kinds"):
        fit_scorer(x, np.ones(200, bool))


def test_scorer_training_set_labels_the_disc(tmp_path):
    features, labels = scorer_training_set(_boxed_set(tmp_path), max_side=800, part="all")
    assert features.shape[1] == len(FEATURE_NAMES)
    assert labels.sum() >= 8  # every disc is a candidate matching its box


def test_cli_photo_mode_json_and_fit(tmp_path, capsys):
    _boxed_set(tmp_path)
    argv = ["evaluate", "detection", "--data", str(tmp_path), "--mode", "photo",
            "--part", "held-out", "--no-coil", "--json"]
    assert main(argv) == 0
    report = json.loads(capsys.readouterr().out)
    assert set(report) == {"fruit_photo", "seed_002_table_2_hsv"}
    assert report["fruit_photo"]["part"] == "held-out"
    assert report["fruit_photo"]["images"] == 2
    # a scorer cannot be fitted when every candidate is a fruit: said, not a traceback
    target = tmp_path / "scorer.json"
    code = main(["evaluate", "detection", "--data", str(tmp_path), "--fit-scorer", str(target)])
    assert code != 0 and "both kinds" in capsys.readouterr().err
    assert not target.exists()
    assert load_scorer().weights  # the shipped scorer is untouched
