"""The agent facades the commands call (issue 11 §1): detection, policy files, memory
files. Small real inputs: a synthetic frame, a saved Q-table, a SQLite file."""

from __future__ import annotations

import json
from pathlib import Path

import cv2
import numpy as np
import pytest

from teachbot.agent.detection import (
    DetectParams,
    detect_regions,
    expand_inputs,
    iter_numbered_frames,
    region_record,
    write_annotated,
)
from teachbot.agent.memory_file import exchange_memory, export_memory
from teachbot.agent.policy_file import QLearner, load_policy
from teachbot.vision.synthetic import synthetic_scene


def test_detection_finds_the_drawn_objects_and_their_colours(tmp_path: Path):
    rgb, objects = synthetic_scene(n_objects=3, seed=2)
    frame, regions = detect_regions(rgb, DetectParams(shapes=False))
    assert frame is rgb and len(regions) == len(objects)
    assert sorted(r.colour for r in regions) == sorted(o.colour for o in objects)
    rec = region_record("x.png", 0, regions[0], scale=2.0)
    assert rec["bbox"] == [round(v * 2.0) for v in regions[0].bbox]
    assert write_annotated(tmp_path / "a" / "out.png", frame, regions) is None
    assert cv2.imread(str(tmp_path / "a" / "out.png")).shape == rgb.shape


def test_frames_say_what_could_not_be_read(tmp_path: Path):
    (tmp_path / "d" / "e").mkdir(parents=True)
    good = tmp_path / "d" / "e" / "pic.png"
    cv2.imwrite(str(good), np.full((40, 50, 3), 200, np.uint8))
    (tmp_path / "bad.png").write_bytes(b"not an image")
    named = expand_inputs([str(tmp_path / "d"), str(tmp_path / "bad.png"),
                           str(tmp_path / "none.mp4")])
    assert named[0] == (good, Path("e/pic.png"))
    frames = list(iter_numbered_frames([p for p, _ in named]))
    assert frames[0].error is None and frames[0].rgb.shape == (40, 50, 3)
    assert frames[1].rgb is None and "bad.png" in frames[1].error
    assert frames[2].error.endswith("no such video file")


def test_policy_file_checks_the_table_size(tmp_path: Path):
    path = tmp_path / "q.json"
    QLearner(5, seed=0).save(path)
    assert load_policy(path, n_states=5, n_actions=5).q.shape == (5, 5)
    with pytest.raises(ValueError, match="5 states x 5 actions Q-table; 50 states"):
        load_policy(path, n_states=50)
    with pytest.raises(ValueError, match="cannot load"):
        load_policy(tmp_path / "missing.json")


def test_memory_exchange_on_one_open_memory(tmp_path: Path):
    url = f"sqlite:///{tmp_path / 'm.db'}"
    text = export_memory(url)
    assert json.loads(text)["format"] == "teachbot-memory"
    (tmp_path / "m.json").write_text(text, encoding="utf-8")
    done = exchange_memory("sqlite://", import_from=tmp_path / "m.json", export=True)
    assert done.imported is not None and json.loads(done.exported)["format"] == "teachbot-memory"
    with pytest.raises((OSError, ValueError)):
        exchange_memory(url, import_from=tmp_path / "nothing.json")
