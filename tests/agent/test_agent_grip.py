"""The find-approach-grip skill on the real simulator, judged by ground truth."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from teachbot.agent.skills import (
    GripParams,
    GripTask,
    Target,
    default_centring_policy,
    find_approach_grip,
)
from teachbot.control.qlearning import Action
from teachbot.robot.sim.scenes import PLACES, Scene, make_object
from teachbot.robot.sim.world import SimWorld


def _scene(*objects):
    return Scene(objects=list(objects))


def test_grips_a_cube_it_must_drive_to_and_lifts_it():
    cube = make_object("cube", "red", (0.85, -0.15), yaw=0.5, size=(0.04, 0.04, 0.04))
    ball = make_object("sphere", "blue", (0.5, 0.2), size=(0.05,))
    with SimWorld(_scene(cube, ball)) as world:
        outcome = find_approach_grip(world, GripTask("grip", "red", "cube"), places=PLACES)
        ok, cause = world.truth.judge("red_cube")
        assert outcome.success and ok, (outcome, cause)
        assert "approach" in [p for p, _ in outcome.phases]
        assert outcome.estimated_width == pytest.approx(0.04, abs=0.01)
        # the robot's own estimate of where the object is agrees with the truth
        est = np.array(outcome.final_object_position)
        assert np.linalg.norm(est - world.truth.object_position("red_cube")) < 0.03
        # the blue ball was not disturbed
        assert np.linalg.norm(world.truth.object_position("blue_sphere")[:2] - (0.5, 0.2)) < 0.01


def test_puts_a_turned_box_on_the_table():
    box = make_object("box", "green", (0.5, 0.05), yaw=1.0, size=(0.035, 0.07, 0.04))
    with SimWorld(_scene(box)) as world:
        task = Target.parse("put the green box on the table")
        outcome = find_approach_grip(world, task, places=PLACES)
        ok, cause = world.truth.judge("green_box", place="table")
        assert outcome.success and ok, (outcome, cause)
        assert outcome.sim_seconds > 5 and outcome.wall_seconds > 0


def test_searches_by_turning_when_the_object_is_not_in_view():
    disc = make_object("disc", "yellow", (0.1, 0.6), size=(0.06, 0.022))
    with SimWorld(_scene(disc)) as world:
        outcome = find_approach_grip(world, GripTask("grip", "yellow", "disc"), places=PLACES)
        assert world.truth.judge("yellow_disc")[0], outcome
        assert abs(world.base_pose()[2]) > math.radians(30)  # it had to turn


def test_reports_not_found_for_an_absent_object():
    cube = make_object("cube", "red", (0.6, 0.0))
    with SimWorld(_scene(cube), scene_size=(160, 120)) as world:
        params = GripParams(max_search_turns=2)
        outcome = find_approach_grip(world, GripTask("grip", "magenta", "ball"), params=params)
        assert not outcome.success and outcome.failure_cause == "not_found"


def test_default_policy_is_the_seed_tables_optimum():
    policy = default_centring_policy()
    assert [policy.greedy(s) for s in range(1, 6)] == list(Action)


def test_task_text_and_the_old_name():
    t = GripTask("put", "orange", "disc", "tray")
    assert t is not None and isinstance(t, Target)
    assert t.text == "put the orange disc in the tray"
    assert Target("grip", None, "cube").text == "grip the cube"
    with pytest.raises(ValueError, match=r"not where|known place"):
        Target.parse("put the red cube")


@settings(max_examples=50, deadline=None)
@given(st.text(max_size=60))
def test_task_parser_never_crashes_on_arbitrary_text(text):
    try:
        task = Target.parse(text)
    except ValueError as exc:
        assert "cannot run" in str(exc) or "not grip" in str(exc)
    else:
        assert task.verb in ("grip", "bring", "put", "point", "track")


def test_unknown_place_raises():
    with SimWorld(scene_size=(32, 24), arm_size=(32, 24)) as world:
        with pytest.raises(ValueError, match="unknown place"):
            find_approach_grip(world, GripTask("put", "red", "cube", "moon"), places=PLACES)


def test_head_camera_without_depth_locates_by_eq_24_25_and_the_q_policy_centres():
    cyl = make_object("cylinder", "orange", (0.75, 0.1), size=(0.045, 0.06))
    with SimWorld(_scene(cyl)) as world:
        outcome = find_approach_grip(world, GripTask("grip", "orange", "cylinder"),
                                     params=GripParams(head_depth=False))
        assert world.truth.judge("orange_cylinder")[0], outcome
        assert outcome.distance_depth is None
        # eq. 24-25 ground distance to the front foot, from the head camera
        cam = np.array([-0.08, 0.0])
        true_front = np.linalg.norm(np.array([0.75, 0.1]) - cam) - 0.0225
        assert outcome.distance_eq24 == pytest.approx(true_front, abs=0.03)


def test_two_tasks_in_a_row_in_one_world():
    cube = make_object("cube", "magenta", (0.55, -0.15), size=(0.04, 0.04, 0.04))
    ball = make_object("ball", "cyan", (0.7, 0.2))
    with SimWorld(_scene(cube, ball)) as world:
        first = find_approach_grip(world, Target("put", "magenta", "cube", "tray"),
                                   places=PLACES)
        second = find_approach_grip(world, Target.parse("bring the cyan ball"),
                                    places=PLACES)
        assert first.success and second.success, (first, second)
        assert world.truth.judge("magenta_cube", place="tray")[0]
        assert world.truth.judge("cyan_ball", place="user")[0]


def test_tasks_from_parsed_english_and_arabic_commands():
    from teachbot.agent.skills import task_from_command
    from teachbot.language.parsing import parse

    assert task_from_command(parse("grip the red cube")) == GripTask("grip", "red", "cube")
    assert task_from_command(parse("put the green box on the table")) == GripTask(
        "put", "green", "box", "table")
    arabic = task_from_command(parse("أحضر الكرة الحمراء"))  # bring the red ball
    assert (arabic.verb, arabic.colour, arabic.kind, arabic.place) == ("bring", "red", "ball",
                                                                       "user")
    assert task_from_command(parse("grip the cube")) == GripTask("grip", None, "cube")
    with pytest.raises(ValueError, match="not grip"):
        task_from_command(parse("where is the red cube?"))


def test_planned_drives_keep_clear_of_the_other_objects_by_ground_truth():
    """Seed 22: the straight approach once pushed its magenta box 34 cm, then
    (with the range finder) stopped ``blocked``. The planned drives take the
    approach off the straight bearing and back the carry out straight before
    it turns; every drive keeps a gap, and nothing else moves."""
    from teachbot.evaluation.episodes import run_episode

    episode = run_episode(22)
    assert episode.outcome["task"] == "put the white can in the tray"
    assert episode.truth_success, (episode.truth_cause, episode.outcome["failure_cause"])
    assert episode.displaced == {}
    approach, carry = episode.outcome["drives"]
    assert approach["heading_offset_deg"] != 0.0
    assert carry["back_off"] > 0.0 and carry["goal"] == [-0.1, -0.8]  # the tray
    assert all(d["clearance"] is not None and d["clearance"] > 0.0
               for d in episode.outcome["drives"])
