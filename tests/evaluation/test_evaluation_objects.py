"""``evaluate_objects`` on two COIL objects, called directly (no command line)."""

from __future__ import annotations

import json

import pytest

from teachbot.config import Settings
from teachbot.evaluation.objects import ObjectsParams, ObjectsReport, evaluate_objects


def test_report_numbers_are_in_range_and_round_trip_to_json(data_dir):
    seen: list[tuple[str, int, int]] = []
    report = evaluate_objects(ObjectsParams(data=data_dir / "coil-100", objects=3, unseen=1),
                              Settings(), progress=lambda *a: seen.append(a))
    assert isinstance(report, ObjectsReport)
    assert report.objects == 2 and report.train_views == 30 and report.test_views == 18
    for r in [*report.results.values(), report.baseline_1nn_raw_pixels]:
        assert r["tp"] + r["fp"] + r["fn"] == 18
        assert 0.0 <= r["precision"] <= 1.0 and 0.0 <= r["recall"] <= 1.0
    assert report.unseen_objects is not None and report.unseen_objects["views"] == 24
    assert 0.0 <= report.unseen_objects["ensemble"]["unknown_rate"] <= 1.0
    stages = {s for s, _, _ in seen}
    assert stages == {"read", "features"}
    assert ("read", 72, 72) in seen and ("features", 72, 72) in seen
    as_dict = report.to_dict()
    assert json.loads(json.dumps(as_dict)) == as_dict
    assert list(as_dict)[:3] == ["data", "objects", "views"]


@pytest.mark.parametrize(("field", "value", "words"), [
    ("train", -1, "train must be a whole number >= 0"),
    ("vote", "max", "vote must be one of"),
    ("subset", "nope", "subset must be one of"),
    ("novelty", "x", "novelty must be a finite number"),
    ("pose_step", float("nan"), "pose_step must be a finite number"),
    ("novelty", -1.0, "margin > 0"),
    ("weights", {"tiny_pic": "2"}, "weights must map feature names to numbers"),
    ("objects", 2.5, "objects must be a whole number or None"),
])
def test_bad_params_are_refused_naming_the_field(field, value, words):
    with pytest.raises(ValueError, match=words):
        ObjectsParams(**{field: value})
