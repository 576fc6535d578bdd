"""``evaluate_detection`` on the first photos of each set, called directly."""

from __future__ import annotations

import json

import pytest

from teachbot.config import Settings
from teachbot.evaluation.detection import (
    FRUIT_VARIANTS,
    SEED_Q,
    DetectionParams,
    DetectionReport,
    evaluate_detection,
)


def test_report_numbers_are_in_range_and_round_trip_to_json(data_dir):
    seen: list[tuple[str, int, int]] = []
    report = evaluate_detection(DetectionParams(data=data_dir, limit=2, mode="colour"),
                                Settings(), progress=lambda *a: seen.append(a))
    assert isinstance(report, DetectionReport)
    assert list(report.fruit) == list(FRUIT_VARIANTS)
    for f in report.fruit.values():
        assert f["images"] == 2 and f["part"] == "all"
        assert f["tune"]["images"] + f["held-out"]["images"] == 2
        for key in ("recall", "precision", "precision_all", "mean_q"):
            assert 0.0 <= f[key] <= 1.0
    assert report.coil is not None and set(report.coil) == {"chromatic", "not-black"}
    for v in report.coil.values():
        assert v["images"] == 2 and 0.0 <= v["min_q"] <= v["mean_q"] <= v["max_q"] <= 1.0
    assert {s for s, _, _ in seen} == {"fruit colour", "coil chromatic", "coil not-black"}
    assert ("coil chromatic", 2, 2) in seen
    as_dict = report.to_dict()
    assert json.loads(json.dumps(as_dict)) == as_dict
    assert list(as_dict) == [*FRUIT_VARIANTS, "coil", "seed_002_table_2_hsv"]
    assert as_dict["seed_002_table_2_hsv"] == SEED_Q


def test_without_coil_the_report_has_no_coil_key(data_dir):
    report = evaluate_detection(DetectionParams(data=data_dir, limit=1, mode="photo",
                                                part="held-out", coil=False), Settings())
    assert report.coil is None and list(report.fruit) == ["fruit_photo"]
    assert "coil" not in report.to_dict()


@pytest.mark.parametrize(("field", "value", "words"), [
    ("limit", -1, "limit must be a whole number >= 0"),
    ("max_side", 0, "max_side must be a whole number >= 1"),
    ("mode", "edges", "mode must be one of colour, photo, both"),
    ("part", "half", "part must be one of tune, held-out, all"),
    ("min_area", 2.0, "min_area must be a fraction"),
])
def test_bad_params_are_refused_naming_the_field(field, value, words):
    with pytest.raises(ValueError, match=words):
        DetectionParams(**{field: value})
