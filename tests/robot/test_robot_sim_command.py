"""`teachbot sim` and `teachbot evaluate grasp` end to end (real MuJoCo, real files)."""

from __future__ import annotations

import json

import cv2

from teachbot.interfaces.cli import main


def test_sim_writes_a_video_key_images_and_a_json_outcome(tmp_path, capsys):
    out = tmp_path / "run"
    rc = main(["sim", "--seed", "0", "--task", "grip the blue mug", "--out", str(out),
               "--fps", "3", "--json"])
    result = json.loads(capsys.readouterr().out)
    assert rc == 0 and result["success"] is True
    assert result["task"] == "grip the blue mug" and result["target"] == "blue mug"
    assert result["failure_cause"] is None
    assert len(result["final_object_position"]) == 3 and result["final_object_position"][2] > 0.05
    assert result["sim_seconds"] > 1 and result["wall_seconds"] > 0
    video = cv2.VideoCapture(str(out / "sim.mp4"))
    ok, frame = video.read()
    assert ok and frame.shape == (240, 640, 3)
    assert int(video.get(cv2.CAP_PROP_FRAME_COUNT)) >= 3 * int(result["sim_seconds"]) - 1
    pngs = sorted(p.name for p in out.glob("phase_*.png"))
    assert any("grasp" in p for p in pngs) and any("done" in p for p in pngs)


def test_sim_rejects_an_unreadable_task(capsys):
    assert main(["sim", "--task", "dance with the cube"]) == 2
    assert "not grip / bring / put" in capsys.readouterr().err


def test_evaluate_grasp_reports_success_causes_and_roi_quality(capsys):
    assert main(["evaluate", "grasp", "--scenes", "2", "--first", "3", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["scenes"] == 2 and 0.0 <= result["success_rate"] <= 1.0
    assert len(result["episodes"]) == 2
    assert sum(result["failures"].values()) == sum(not e["success"] for e in result["episodes"])
    assert 0.5 < result["roi_q_mean"] <= 1.0
    assert result["model_checks"]["fk_max_error_m"] < 1e-3


def test_sim_takes_an_arabic_task_through_the_language_parser(capsys):
    # أحضر الكرة الخضراء: "bring the green ball" (scene 4 has one)
    assert main(["sim", "--seed", "4", "--task", "أحضر الكرة الخضراء", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["task"] == "bring the green ball" and result["success"]


def test_sim_uses_a_saved_q_table(tmp_path, capsys):
    from teachbot.agent.skills import default_centring_policy

    path = tmp_path / "q.json"
    default_centring_policy().save(path)
    assert main(["sim", "--seed", "5", "--policy", str(path), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["success"]
    bad = tmp_path / "bad.txt"
    bad.write_text("x")
    assert main(["sim", "--policy", str(bad)]) == 2
