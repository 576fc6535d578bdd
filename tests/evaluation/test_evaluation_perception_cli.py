"""``teachbot evaluate perception`` on two real MuJoCo scenes."""

from __future__ import annotations

import json

import pytest

from teachbot.evaluation.perception import parse_seeds
from teachbot.interfaces.cli import main


def test_seed_ranges_parse_and_bad_ones_say_what_is_accepted():
    assert parse_seeds("0-3") == [0, 1, 2, 3]
    assert parse_seeds("5, 7-8") == [5, 7, 8]
    for bad in ("3-1", "a-b", "", "x"):
        with pytest.raises(ValueError, match="A-B"):
            parse_seeds(bad)


def test_json_report_counts_black_and_white_and_every_kind(capsys):
    # seeds 1 and 3 hold a black disc and a white disc (chromatic extraction misses both)
    rc = main(["evaluate", "perception", "--seeds", "1,3", "--held-out", "", "--mono", "--json"])
    assert rc == 0
    report = json.loads(capsys.readouterr().out)
    r = report["main"]
    assert r["scenes"] == 2 and r["objects"] >= 8 and r["overlaps_tuning"]
    assert r["recall_black"] == 1.0 and r["recall_white"] == 1.0
    assert r["chromatic_baseline"]["recall_black"] == 0.0
    assert r["kind_accuracy"] >= 0.85 and r["q_mean"] >= 0.9
    assert sum(d["n"] for d in r["per_kind"].values()) == r["objects"]
    assert 0.0 <= r["mono_background"]["recall"] <= 1.0
    assert "held_out" not in report


def test_table_output_and_bad_options(capsys):
    assert main(["evaluate", "perception", "--seeds", "200", "--held-out", "201"]) == 0
    out = capsys.readouterr().out
    assert "held-out (held out): seeds 201-201" in out and "kind accuracy" in out
    assert main(["evaluate", "perception", "--seeds", "9-2"]) == 2
    assert "A-B" in capsys.readouterr().err
    assert main(["evaluate", "perception", "--seeds", "1", "--min-pixels", "0"]) == 2


def test_table_and_around_views():
    from teachbot.evaluation.perception import view_scene

    scene, extra = view_scene(5, "table")
    assert extra is not None and extra in scene.objects and scene.robot_pose[2] > 1.5
    assert len({o.colour for o in scene.objects}) == len(scene.objects)
    scene, extra = view_scene(5, "around")
    assert extra is None and scene.robot_pose != (0.0, 0.0, 0.0)
    with pytest.raises(ValueError, match="front, around, table"):
        view_scene(5, "ceiling")


def test_an_object_on_the_table_is_seen(capsys):
    assert main(["evaluate", "perception", "--seeds", "3", "--held-out", "", "--view", "table",
                 "--json"]) == 0
    r = json.loads(capsys.readouterr().out)["main"]
    assert r["view"] == "table" and r["objects"] >= 1
    assert r["recall"] == 1.0 and r["kind_accuracy"] == 1.0  # a black cylinder on the table


def test_evaluate_perception_reports_one_scene_and_round_trips_to_json():
    from teachbot.config import Settings
    from teachbot.evaluation.perception import PerceptionParams, evaluate_perception

    seen = []
    report = evaluate_perception(PerceptionParams(seeds=(1,), held_out=()), Settings(),
                                 progress=lambda *a: seen.append(a))
    r = report.main
    assert report.held_out is None and list(report.ranges) == ["main"]
    assert r["scenes"] == 1 and r["objects"] >= 1 and r["overlaps_tuning"]
    for key in ("recall", "kind_accuracy", "q_mean", "colour_accuracy"):
        assert 0.0 <= r[key] <= 1.0, key
    assert r["q_min"] <= r["q_mean"] and report.wall_seconds > 0
    assert seen == [("seeds", 0, 1), ("seeds", 1, 1)]
    as_dict = report.to_dict()
    assert list(as_dict) == ["tuned_on", "min_pixels", "main", "wall_seconds"]
    assert json.loads(json.dumps(as_dict)) == as_dict
    for bad in ({"seeds": ()}, {"min_pixels": 0}, {"view": "up"}, {"held_out": (-1,)}):
        with pytest.raises(ValueError):
            PerceptionParams(**bad)
