"""``evaluate_skills`` directly on one scene and one short track: figures in range,
JSON round trip, progress; bad parameters refused."""

import json

import pytest

from teachbot.config import Settings
from teachbot.evaluation.skills import SkillsParams, SkillsReport, evaluate_skills


@pytest.mark.parametrize("bad", [{"skill": "juggle"}, {"scenes": -1}, {"tracks": -1},
                                 {"seconds": float("inf")}, {"speed": -0.1},
                                 {"threshold": 1.0}, {"scenes": "2"}, {"speed": "fast"}])
def test_bad_params_say_what_is_accepted(bad):
    with pytest.raises(ValueError, match=r"must be"):
        SkillsParams(**bad)


def test_one_point_and_one_track_in_range_and_json_round_trips(monkeypatch):
    monkeypatch.setenv("MUJOCO_GL", "osmesa")
    monkeypatch.setenv("PYOPENGL_PLATFORM", "osmesa")
    stages = []
    report = evaluate_skills(SkillsParams(scenes=1, tracks=1, seconds=0.5), Settings(),
                             progress=lambda stage, done, total: stages.append((stage, done)))
    assert isinstance(report, SkillsReport)
    d = report.to_dict()
    assert set(d) == {"pointing", "tracking", "wall_seconds"}
    assert d["pointing"]["scenes"] == 1 and 0.0 <= d["pointing"]["success_rate"] <= 1.0
    assert d["tracking"]["runs_per_mode"] == 1
    for mode in ("q_policy", "hold_still"):
        assert 0.0 <= d["tracking"][mode]["success_rate"] <= 1.0
    assert ("point", 1) in stages and ("track", 2) in stages
    assert json.loads(json.dumps(d))["pointing"] == json.loads(json.dumps(d["pointing"]))
    assert json.loads(json.dumps(d)).keys() == d.keys()
