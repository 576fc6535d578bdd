"""``teachbot evaluate objects`` on a small real subset."""

from __future__ import annotations

import json

from teachbot.interfaces.cli import main


def test_json_report_has_every_learner_type_the_ensemble_and_the_baseline(data_dir, capsys):
    rc = main(["evaluate", "objects", "--data", str(data_dir / "coil-100"),
               "--subset", "similar3", "--json"])
    assert rc == 0
    report = json.loads(capsys.readouterr().out)
    assert report["objects"] == 3 and report["train_views"] == 45 and report["test_views"] == 27
    assert "sectors" in report["split"]
    rows = report["results"]
    assert set(rows) == {"colour & texture", "pixel pattern", "keypoint hash (ORB)", "ensemble"}
    for r in [*rows.values(), report["baseline_1nn_raw_pixels"]]:
        assert r["tp"] + r["fp"] + r["fn"] == 27
        assert 0.0 <= r["precision"] <= 1.0 and 0.0 <= r["recall"] <= 1.0
    assert rows["ensemble"]["precision"] >= 0.9


def test_table_output_and_bad_options(data_dir, capsys):
    rc = main(["evaluate", "objects", "--data", str(data_dir / "coil-100"), "--objects", "2",
               "--weights", "tiny_pic=2"])
    out = capsys.readouterr().out
    assert rc == 0 and "ensemble" in out and "baseline: 1-NN raw pixels" in out
    assert main(["evaluate", "objects", "--data", str(data_dir / "coil-100"), "--objects", "2",
                 "--weights", "tiny_pic"]) == 2
    assert "FEATURE=NUMBER" in capsys.readouterr().err
    assert main(["evaluate", "objects", "--data", str(data_dir)]) == 2
    assert "labels.csv" in capsys.readouterr().err


def test_open_set_report(data_dir, capsys):
    rc = main(["evaluate", "objects", "--data", str(data_dir / "coil-100"), "--objects", "4",
               "--unseen", "1", "--outputs", "raw", "--json"])
    assert rc == 0
    report = json.loads(capsys.readouterr().out)
    assert report["objects"] == 3 and report["outputs"] == "raw"
    open_set = report["unseen_objects"]
    assert open_set["objects"] == ["obj4"] and open_set["views"] == 24
    assert 0.0 <= open_set["ensemble"]["unknown_rate"] <= 1.0
    assert main(["evaluate", "objects", "--data", str(data_dir / "coil-100"), "--objects", "3",
                 "--unseen", "2"]) == 2
