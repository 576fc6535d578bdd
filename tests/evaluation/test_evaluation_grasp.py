"""``evaluate_grasp`` directly on one scene: figures in range, JSON round trip, progress."""

import json
import math

import pytest

from teachbot.config import Settings
from teachbot.evaluation.grasp import GraspParams, GraspReport, evaluate_grasp


@pytest.mark.parametrize("bad", [{"scenes": 0}, {"scenes": True}, {"layout": "sideways"},
                                 {"first": "0"}, {"spacing": None}])
def test_bad_params_say_what_is_accepted(bad):
    with pytest.raises(ValueError, match=r"must be"):
        GraspParams(**bad)


def test_one_scene_is_in_range_and_json_round_trips(monkeypatch):
    monkeypatch.setenv("MUJOCO_GL", "osmesa")
    monkeypatch.setenv("PYOPENGL_PLATFORM", "osmesa")
    seen = []
    report = evaluate_grasp(GraspParams(scenes=1, first=3), Settings(),
                            progress=lambda stage, done, total: seen.append((stage, done, total)))
    assert isinstance(report, GraspReport)
    d = report.to_dict()
    assert d["scenes"] == 1 and d["first_seed"] == 3 and len(d["episodes"]) == 1
    assert 0.0 <= d["success_rate"] <= 1.0
    assert math.isnan(d["roi_q_mean"]) or 0.0 <= d["roi_q_mean"] <= 1.0
    assert "model_checks" in d and "tracking" not in d
    assert seen == [("grasp", 0, 1), ("grasp", 1, 1)]
    again = json.loads(json.dumps(d))
    assert again["episodes"] == d["episodes"] and again["failures"] == d["failures"]
