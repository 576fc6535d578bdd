"""``evaluate_lighting`` on two fruit photos and three synthetic frames."""

from __future__ import annotations

import json

import pytest

from teachbot.config import Settings
from teachbot.evaluation.lighting import (
    SCALES,
    LightingParams,
    LightingReport,
    evaluate_lighting,
)
from teachbot.interfaces.cli import main


def test_report_numbers_are_in_range_and_round_trip_to_json(data_dir):
    seen: list[tuple[str, int, int]] = []
    report = evaluate_lighting(LightingParams(data=data_dir, limit=2, synthetic=3), Settings(),
                               progress=lambda *a: seen.append(a))
    assert isinstance(report, LightingReport)
    assert list(report.sets) == ["fruit photos", "synthetic shapes"]
    assert report.sets["synthetic shapes"].objects == 12  # 3 frames x 4 shapes
    assert report.sets["fruit photos"].objects >= 1
    for score in report.sets.values():
        assert score.scales == list(SCALES)
        for accuracy in (score.hsv_table, score.mean_rgb):
            assert len(accuracy) == len(SCALES) and all(0.0 <= a <= 1.0 for a in accuracy)
    # at the unchanged brightness the HSV table names the synthetic colours right
    assert report.sets["synthetic shapes"].hsv_table[SCALES.index(1.0)] == 1.0
    assert seen[0] == ("fruit", 0, 2) and seen[-1] == ("fruit", 2, 2)
    as_dict = report.to_dict()
    assert json.loads(json.dumps(as_dict)) == as_dict
    assert set(as_dict["fruit photos"]) == {"objects", "scales", "hsv_table", "mean_rgb"}


def test_bad_limit_is_refused_clearly(capsys):
    with pytest.raises(ValueError, match="limit must be a whole number >= 0"):
        LightingParams(limit=-1)
    assert main(["evaluate", "lighting", "--limit", "-2"]) == 2
    assert "limit must be" in capsys.readouterr().err
