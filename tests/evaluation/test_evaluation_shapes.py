"""``evaluate_shapes`` on four drawn pictures, called directly (no command line)."""

from __future__ import annotations

import json

import cv2
import numpy as np
import pytest

from teachbot.config import Settings
from teachbot.evaluation.shapes import (
    SHAPE_LABELS,
    ShapesCvReport,
    ShapesParams,
    ShapesReport,
    evaluate_shapes,
)


def _labelled_dir(folder, drawers=False):
    folder.mkdir()
    rows = ["file,label,drawer"]
    pictures = {
        "c.png": ("circle", lambda im: cv2.circle(im, (50, 50), 30, 0, -1)),
        "s.png": ("square", lambda im: cv2.rectangle(im, (25, 25), (75, 75), 0, -1)),
        "t.png": ("triangle", lambda im: cv2.fillPoly(
            im, [np.array([[15, 85], [85, 85], [50, 20]])], 0)),
        "b.png": ("blob", lambda im: cv2.ellipse(im, (50, 50), (35, 12), 30, 0, 300, 0, -1)),
    }
    for i, (name, (label, draw)) in enumerate(pictures.items()):
        image = np.full((100, 100), 255, np.uint8)
        draw(image)
        cv2.imwrite(str(folder / name), image)
        rows.append(f"{name},{label},p{i % 2}")
    (folder / "labels.csv").write_text("\n".join(rows) + "\n")
    return folder


def test_report_numbers_are_in_range_and_round_trip_to_json(tmp_path):
    seen: list[tuple[str, int, int]] = []
    params = ShapesParams(data=_labelled_dir(tmp_path / "pics"), part="all", synthetic=2,
                          classifiers=("contour", "zernike_contour"))
    report = evaluate_shapes(params, Settings(), progress=lambda *a: seen.append(a))
    assert isinstance(report, ShapesReport)
    assert list(report.sets) == ["pics (all)", "synthetic beyond training"]
    for results in report.sets.values():
        assert set(results) == {"contour", "zernike_contour"}
        for res in results.values():
            assert 0.0 <= res["accuracy"] <= 100.0
            assert all(0.0 <= a <= 100.0 for a in res["per_class"].values())
            for row in res["confusion"].values():
                assert set(row) == set(SHAPE_LABELS)
    assert report.sets["pics (all)"]["contour"]["counts"] == {
        "circle": 1, "square": 1, "triangle": 1, "unknown": 1}
    assert ("pics (all)", 2, 2) in seen and ("synthetic beyond training", 2, 2) in seen
    as_dict = report.to_dict()
    assert json.loads(json.dumps(as_dict)) == as_dict
    assert list(as_dict) == ["default", "model", "sets", "seed_table3"]


def test_grouped_cv_report(tmp_path):
    params = ShapesParams(data=_labelled_dir(tmp_path / "pics"), cv_by="drawer",
                          cv_drawings=2, train_synthetic=2, classifiers=("drawn_contour",))
    report = evaluate_shapes(params, Settings())
    assert isinstance(report, ShapesCvReport) and report.groups == 2
    (results,) = report.sets.values()
    assert sum(results["drawn_contour"]["counts"].values()) == 4
    as_dict = report.to_dict()
    assert json.loads(json.dumps(as_dict)) == as_dict


def test_missing_labels_and_bad_params_are_refused(tmp_path):
    with pytest.raises(ValueError, match="part must be one of test, train, all"):
        ShapesParams(part="half")
    with pytest.raises(ValueError, match="classifiers must be a sequence of"):
        ShapesParams(classifiers=("nosuch",))
    with pytest.raises(ValueError, match="synthetic must be a whole number >= 0"):
        ShapesParams(synthetic=-1)
    with pytest.raises(ValueError, match=r"labels\.csv"):
        evaluate_shapes(ShapesParams(data=tmp_path), Settings())
