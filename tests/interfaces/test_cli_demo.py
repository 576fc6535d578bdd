"""``teachbot demo``: the story end to end through the CLI, checked against ground truth."""

from __future__ import annotations

import html
import json
import math
import os
import subprocess
import sys
from pathlib import Path

import pytest

from teachbot.evaluation.report import referenced_files
from teachbot.robot.sim.scenes import PLACES, random_scene

SEED = 3
STEPS = ["describe", "teach", "recognise", "track", "carry", "speech"]


@pytest.fixture(scope="module")
def demo_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("demo")
    env = {**os.environ, "MUJOCO_GL": "osmesa", "PYOPENGL_PLATFORM": "osmesa"}
    done = subprocess.run(
        [sys.executable, "-m", "teachbot.interfaces.cli", "demo", "--seed", str(SEED),
         "--out", str(out), "--quick", "--json"],
        capture_output=True, text=True, timeout=300, env=env)
    assert done.returncode in (0, 1), done.stderr[-3000:]
    summary = json.loads(done.stdout.strip().splitlines()[-1])
    story = json.loads((out / "story.json").read_text(encoding="utf-8"))
    return out, summary, story, done


def test_json_is_one_object_with_every_step_and_success_only_if_all_succeeded(demo_run):
    _, summary, _, done = demo_run
    assert list(summary)[:4] == ["success", "steps", "seconds", "paths"]
    assert list(summary["steps"]) == STEPS
    assert summary["success"] == all(s["ok"] for s in summary["steps"].values())
    assert (done.returncode == 0) == summary["success"]
    assert all(summary["steps"][s]["cause"] for s in STEPS if not summary["steps"][s]["ok"])
    assert set(summary["seconds"]) == {*STEPS, "figures", "total"}
    assert sum(summary["seconds"][s] for s in STEPS) <= summary["seconds"]["total"]
    assert summary["seconds"]["total"] < 240  # wall time; a loaded shared machine is slower
    cpu = summary["cpu_seconds"]
    assert 0 < sum(cpu[s] for s in STEPS) <= cpu["total"] + 0.05
    assert "report:" in done.stderr and "[3/6] recognise" in done.stderr


def test_step_verdicts_agree_with_the_scene_ground_truth(demo_run):
    _, summary, story, _ = demo_run
    scene = random_scene(SEED)
    names = {o.name: o for o in scene.objects}
    steps = {s["name"]: s for s in story["steps"]}
    describe = steps["describe"]["detail"]
    assert set(describe["visible"]) <= set(names)
    assert describe["visible"], "the head camera sees the scene's objects"
    assert steps["describe"]["ok"] == (not describe["missed"] and not describe["extra"]
                                       and not describe["wrong_colour"])
    for seen in describe["seen"]:  # each object the robot reported, matched by truth
        if seen["truth"] and not describe["wrong_colour"]:
            assert names[seen["truth"]].colour == seen["colour"]
    cast = steps["teach"]["detail"].get("cast", {})
    for who in cast.values():
        assert names[who["name"]].kind == who["kind"]
        assert names[who["name"]].colour == who["colour"]
    carry = steps["carry"]["detail"]
    for key, place in (("bring", "user"), ("tray", "tray")):
        if key not in carry:
            continue
        x, y, _ = carry[key]["final_position"]
        near = math.hypot(x - PLACES[place][0], y - PLACES[place][1]) <= 0.05
        if carry[key]["ok"]:
            assert near and not carry[key]["displaced_others"], carry[key]
        else:
            assert carry[key]["cause"]
    track = steps["track"]["detail"]
    if steps["track"]["ok"]:
        assert track["true_in_view_seconds"] >= track["needed_seconds"] > 0
    assert summary["steps"]["carry"]["ok"] == all(v["ok"] for v in carry.values()) or not carry


def test_report_references_files_that_exist_and_wavs_are_audio(demo_run):
    out, summary, story, _ = demo_run
    index = Path(summary["paths"]["report"])
    assert index == out / "index.html" and index.is_file()
    refs = referenced_files(index)
    assert "map.png" in refs and "pid.png" in refs and "qlearning.png" in refs
    assert any(r.startswith("turn_") and r.endswith(".png") for r in refs)
    for ref in refs:
        assert (out / ref).is_file() and (out / ref).stat().st_size > 0, ref
    text = index.read_text(encoding="utf-8")
    for turn in story["turns"]:  # the whole transcript is on the page
        assert html.escape(turn["reply"]) in text and html.escape(turn["utterance"]) in text
    wavs = summary["paths"]["audio"]
    if summary["steps"]["speech"]["ok"]:
        assert len(wavs) == len(story["turns"]) > 5
    for wav in wavs:
        data = Path(wav).read_bytes()
        assert data[:4] == b"RIFF" and data[8:12] == b"WAVE" and len(data) > 1000
    for failed in (s for s in story["steps"] if not s["ok"]):
        assert "FAILED" in text and failed["name"] in text


def test_bad_seeds_get_a_clear_error(capsys):
    from teachbot.interfaces.cli import main

    assert main(["demo", "--seeds", "5-2"]) == 2
    assert "--seeds must look like 0-19" in capsys.readouterr().err


def test_an_empty_seed_range_or_a_file_for_out_is_refused_before_the_story(tmp_path, capsys):
    from teachbot.interfaces.cli import main

    assert main(["demo", "--seeds", "", "--out", str(tmp_path / "d")]) == 2
    assert "--seeds must look like" in capsys.readouterr().err
    (tmp_path / "f").write_text("x", encoding="utf-8")
    for out in (tmp_path / "f", tmp_path / "f" / "below"):
        assert main(["demo", "--out", str(out)]) == 2
        assert "is a file" in capsys.readouterr().err
    assert not (tmp_path / "d").exists()  # nothing was started
