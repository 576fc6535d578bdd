"""``evaluate_dialogue`` on one tiny script (and the learning test it always runs)."""

from __future__ import annotations

import json

import pytest

from teachbot.evaluation.dialogue import DialogueParams, DialogueReport, evaluate_dialogue


def test_report_numbers_are_in_range_and_round_trip_to_json(tmp_path):
    (tmp_path / "tiny.txt").write_text("# a comment\nhello\nwhat is this red circle?\n",
                                       encoding="utf-8")
    seen = []
    report = evaluate_dialogue(DialogueParams(scripts=tmp_path, repeats=2),
                               progress=lambda *a: seen.append(a))
    assert isinstance(report, DialogueReport) and report.scripts == 1 and report.repeats == 2
    assert report.latency["all"]["turns"] == 4 and report.latency["all"]["internal_errors"] == 0
    assert 0 < report.latency["all"]["median_ms"] <= report.latency["all"]["max_ms"]
    assert 0.0 <= report.latency["all"]["within_target"] <= 1.0
    assert seen[0] == ("turns", 0, 4) and seen[-1] == ("turns", 4, 4)
    learning = report.learning_test
    assert 0 <= learning["same_session"] <= learning["cases"] == len(learning["rows"])
    assert report.conversations == {}  # the tiny folder has no conversations/
    as_dict = report.to_dict()
    assert list(as_dict) == ["latency", "warm_session", "learning_test", "conversations"]
    assert json.loads(json.dumps(as_dict, ensure_ascii=False)) == as_dict


def test_bad_parameters_and_an_empty_folder_are_refused(tmp_path):
    with pytest.raises(ValueError, match="--repeats must be >= 1"):
        DialogueParams(repeats=0)
    with pytest.raises(ValueError, match=r"no dialogue scripts \(\*.txt\)"):
        evaluate_dialogue(DialogueParams(scripts=tmp_path, repeats=1))
