"""``teachbot evaluate recognition`` (its parts) and ``evaluate objects --novelty``."""

from __future__ import annotations

import itertools
import json
import math

from teachbot.evaluation.recognition import recognition_scene, summarise
from teachbot.interfaces.cli import main


def test_scenes_pair_one_colour_and_three_kinds_apart_and_in_front():
    for seed in range(30):
        scene = recognition_scene(seed)
        a, b, u1, u2 = scene.objects
        assert [o.name.split("_")[0] for o in scene.objects] == ["A", "B", "U1", "U2"]
        assert a.colour == b.colour == u1.colour != u2.colour
        assert len({a.kind, b.kind, u1.kind}) == 3
        bearings = sorted(math.atan2(o.position[1], o.position[0]) for o in scene.objects)
        assert all(abs(x) <= 0.6 + 1e-9 for x in bearings)
        assert min(y - x for x, y in itertools.pairwise(bearings)) >= 0.33 - 1e-9
        assert all(0.42 <= math.hypot(*o.position) <= 0.58 for o in scene.objects)
    assert recognition_scene(3).objects == recognition_scene(3).objects


def test_summary_counts_right_answers_per_role():
    names = ["A_red_cube", "B_red_mug", "U1_red_box", "U2_blue_ball"]
    row = {"objects": names, "displaced_max_m": 0.03,
           "two_right": dict(zip(names, [True, False, True, True], strict=True)),
           "one_right": dict(zip(names, [True, True, False, True], strict=True))}
    s = summarise([row])
    assert s["two_labels"]["taught_told_apart"] == 0.5
    assert s["two_labels"]["untaught_unknown"] == 1.0
    assert s["one_label"]["others_unknown"] == 2 / 3
    assert s["displaced_over_2cm"] == 1


def test_bad_seed_count(capsys):
    assert main(["evaluate", "recognition", "--seeds", "0"]) == 2
    assert "--seeds" in capsys.readouterr().err


def test_objects_with_the_calibrated_unknown(data_dir, capsys):
    rc = main(["evaluate", "objects", "--data", str(data_dir / "coil-100"), "--objects", "4",
               "--unseen", "1", "--novelty", "2", "--json"])
    assert rc == 0
    report = json.loads(capsys.readouterr().out)
    row = report["results"]["ensemble + calibrated unknown"]
    assert row["tp"] + row["fp"] + row["fn"] == report["test_views"]
    plain = report["unseen_objects"]["ensemble"]["unknown_rate"]
    novel = report["unseen_objects"]["ensemble + calibrated unknown"]["unknown_rate"]
    assert novel >= plain
    assert main(["evaluate", "objects", "--data", str(data_dir / "coil-100"), "--objects", "2",
                 "--novelty", "-1"]) == 2
    assert "margin > 0" in capsys.readouterr().err
