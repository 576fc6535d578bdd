"""The demo story's runner and its ground-truth judges."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from teachbot.agent import story_truth as tj
from teachbot.agent.story import STEPS, StepResult, StoryResult, definite_ar
from teachbot.agent.story_ports import Watched


def _masks():
    a = np.zeros((20, 40), bool)
    a[5:10, 2:8] = True
    b = np.zeros((20, 40), bool)
    b[5:10, 30:36] = True
    return {"a": a, "b": b}


def test_object_at_finds_the_mask_under_a_point_or_the_nearest_within_radius():
    masks = _masks()
    assert tj.object_at(masks, 5 / 40, 7 / 20) == "a"
    assert tj.object_at(masks, 33 / 40, 7 / 20) == "b"
    assert tj.object_at(masks, 10 / 40, 7 / 20, radius=3) == "a"  # 2 px right of a
    assert tj.object_at(masks, 20 / 40, 7 / 20) is None
    assert tj.object_at({}, 0.5, 0.5) is None


def test_bands_follow_the_dialogue_thresholds_with_a_margin_at_borders():
    masks = _masks()
    assert tj.image_band(masks["a"])[0] == "left" and tj.image_band(masks["b"])[0] == "right"
    assert tj.acceptable_bands(0.1) == {"left"}
    assert tj.acceptable_bands(0.5) == {"centre"}
    assert tj.acceptable_bands(0.41) == {"left", "centre"}
    assert tj.acceptable_bands(0.9) == {"right"}


def test_displaced_counts_only_other_objects_moved_beyond_tolerance():
    before = {"a": [0, 0, 0], "b": [1, 1, 0], "c": [2, 2, 0]}
    after = {"a": [0.5, 0, 0], "b": [1.03, 1, 0], "c": [2.01, 2, 0]}
    assert tj.displaced(before, after, skip=["a"]) == {"b": 0.03}


def test_in_view_monitor_longest_run():
    monitor = tj.InViewMonitor("x")
    monitor.samples = [(0.0, False), (0.2, True), (0.4, True), (0.6, True), (0.8, False),
                       (1.0, True), (1.2, True)]
    assert monitor.longest_run() == pytest.approx(0.4)
    assert monitor.first_seen() == 0.2


def test_story_succeeds_only_when_every_step_succeeded():
    steps = [StepResult(s, True) for s in STEPS]
    assert StoryResult(0, steps, [], {}, {}, {}).success
    failed = [*steps[:-1], StepResult("speech", False, "espeak-ng is not installed")]
    result = StoryResult(0, failed, [], {}, {}, {})
    assert not result.success
    assert result.summary()["steps"]["speech"] == {"ok": False,
                                                   "cause": "espeak-ng is not installed"}
    assert not StoryResult(0, steps[:3], [], {}, {}, {}).success  # a step that never ran


def test_watched_port_passes_calls_through_and_records_them():
    inner = SimpleNamespace(learn=lambda obj, label: f"learned {label}", holding=None)
    log = []
    state = {"n": 0}

    def snapshot():  # taken before the call runs
        state["n"] += 1
        return f"scene {state['n']}"

    port = Watched(inner, "appearance", log, lambda: 1.5, snapshot)
    assert port.learn("o", "ball") == "learned ball"
    port.holding = "x"
    assert inner.holding == "x" and port.holding == "x"
    assert [(c.port, c.method, c.args, c.result, c.sim_time, c.before) for c in log] == [
        ("appearance", "learn", ("o", "ball"), "learned ball", 1.5, "scene 1")]


def test_definite_arabic_phrase():
    assert definite_ar("كرة مصمتة") == "الكرة المصمتة"
    assert definite_ar("الكوب") == "الكوب"


def test_description_judge_against_the_real_simulator():
    """Seen objects built from the true masks are judged right; a missing or
    mis-coloured one is caught."""
    from teachbot.robot.sim.scenes import random_scene
    from teachbot.robot.sim.world import SimWorld

    with SimWorld(random_scene(3)) as world:
        masks = tj.visible_objects(world)
        assert len(masks) >= 3
        seen = []
        for name, mask in masks.items():
            ys, xs = np.nonzero(mask)
            u, v = (xs.mean() + 0.5) / mask.shape[1], (ys.mean() + 0.5) / mask.shape[0]
            obj = world.scene.get(name)
            seen.append(SimpleNamespace(id=name, colour=obj.colour, kind=obj.kind,
                                        position=(u, v)))
        verdict = tj.judge_description(world, seen)
        assert verdict["ok"], verdict
        dropped = tj.judge_description(world, seen[1:])
        assert not dropped["ok"] and dropped["missed"] == [seen[0].id]
        wrong = [SimpleNamespace(**{**vars(seen[0]), "colour": "nonsense"}), *seen[1:]]
        verdict = tj.judge_description(world, wrong)
        assert not verdict["ok"] and verdict["wrong_colour"] == [seen[0].id]
        snap = tj.map_snapshot(world)
        assert {o["name"] for o in snap["objects"]} == {o.name for o in world.scene.objects}


def test_pid_figure_puts_the_simulated_joint_beside_the_model():
    from teachbot.agent.story_figures import pid_step

    pid = pid_step()
    assert len(pid["t"]) == len(pid["tuned"]) == len(pid["seed"])
    assert abs(pid["tuned"][-1] - 1.0) < 0.02  # the tuned loop settles on the step
    assert pid["seed"][-1] < 0.5  # the seed's gains are far slower
    joint = [k for k in pid["extra"] if k.startswith("MuJoCo")]
    assert joint and abs(pid["extra"][joint[0]]["y"][-1] - 1.0) < 0.05
    assert pid["sim_vs_model_max_error"] < 0.05


def test_annotated_frame_is_enlarged_and_labels_what_the_robot_found():
    from teachbot.agent.story import annotate_seen

    rgb = np.full((40, 60, 3), 128, np.uint8)
    seen = [SimpleNamespace(id="r0", colour="red", kind="cube", shape="square",
                            position=(0.5, 0.5))]
    out = annotate_seen(rgb, seen)
    assert out.shape == (80, 120, 3)
    assert (out[40, 60] == (0, 255, 0)).all()  # the object's centre is marked
    assert np.array_equal(annotate_seen(rgb, []), np.full((80, 120, 3), 128, np.uint8))
