"""``evaluate_recognition`` on one seeded MuJoCo scene, called directly."""

from __future__ import annotations

import json

import pytest

from teachbot.config import Settings
from teachbot.evaluation.recognition import (
    HELD_OUT_FIRST,
    RecognitionParams,
    RecognitionReport,
    evaluate_recognition,
)


def test_one_scene_report_is_in_range_and_round_trips_to_json():
    seen: list[tuple[str, int, int]] = []
    report = evaluate_recognition(RecognitionParams(seeds=1), Settings(),
                                  progress=lambda *a: seen.append(a))
    assert isinstance(report, RecognitionReport)
    assert report.seeds == [HELD_OUT_FIRST, HELD_OUT_FIRST] and report.held_out
    assert len(report.rows) == 1 and report.rows[0]["seed"] == HELD_OUT_FIRST
    for share in [*report.two_labels.values(), *report.one_label.values()]:
        assert 0.0 <= share <= 1.0
    assert report.displaced_over_2cm in (0, 1) and report.wall_seconds > 0
    assert seen == [("recognition", 0, 1), ("recognition", 1, 1)]
    as_dict = report.to_dict()
    assert json.loads(json.dumps(as_dict)) == as_dict
    assert list(as_dict)[:2] == ["seeds", "held_out"]


def test_bad_seed_counts_are_refused_naming_the_option():
    with pytest.raises(ValueError, match="--seeds must be >= 1"):
        RecognitionParams(seeds=0)
    with pytest.raises(ValueError, match="--first must be a whole number >= 0"):
        RecognitionParams(first=-3)
    with pytest.raises(ValueError, match="--seeds must be >= 1"):
        RecognitionParams(seeds="3")  # type: ignore[arg-type]
