"""Absent, ambiguous and other-kind targets; base motion; paths round objects
(real simulator, judged by ground truth)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from teachbot.agent.skills import Target, drive, find_approach_grip, look, point_at
from teachbot.agent.skills.drive import DIRECTIONS, DriveParams, check_motion
from teachbot.agent.skills.motion import Footprint, path_blocker, via_point
from teachbot.robot.sim.scenes import PLACES, Scene, make_object
from teachbot.robot.sim.world import SimWorld
from teachbot.types import BaseMotion

SMALL = {"scene_size": (160, 120)}


def test_sim_never_believes_it_gripped_an_absent_red_cube(capsys):
    """Seed 7101 has a red can and no red cube (issue 10 §5)."""
    from teachbot.interfaces.cli import main

    assert main(["sim", "--seed", "7101", "--task", "grip the red cube", "--json"]) == 1
    result = json.loads(capsys.readouterr().out)
    assert result["success"] is False and result["robot_believed_success"] is False
    assert result["failure_cause"] == "wrong_kind" and result["alternatives"] == ["red can"]
    assert result["displaced"] == {}


def test_pointing_at_a_cube_that_is_a_mug_is_judged_a_failure(capsys):
    """Seed 0 has a blue mug and no blue cube: the judge checks the kind too."""
    from teachbot.interfaces.cli import main

    assert main(["sim", "--seed", "0", "--task", "point at the blue cube", "--json"]) == 1
    result = json.loads(capsys.readouterr().out)
    assert result["success"] is False and result["robot_believed_success"] is False
    assert result["failure_cause"] == "wrong_kind" and "blue mug" in result["alternatives"]


def test_two_that_fit_make_the_robot_ask_which_not_grip_one():
    left = make_object("cube", "red", (0.55, 0.15), name="red_cube_l", size=(0.04,) * 3)
    right = make_object("cube", "red", (0.55, -0.15), name="red_cube_r", size=(0.04,) * 3)
    with SimWorld(Scene(objects=[left, right]), **SMALL) as world:
        outcome = find_approach_grip(world, Target("grip", "red", "cube"), places=PLACES)
        assert not outcome.success and outcome.failure_cause == "ambiguous"
        assert sorted(c["side"] for c in outcome.candidates) == ["left", "right"]
        for name, xy in (("red_cube_l", (0.55, 0.15)), ("red_cube_r", (0.55, -0.15))):
            assert np.linalg.norm(world.truth.object_position(name)[:2] - xy) < 0.005


def test_a_kind_without_a_colour_finds_the_one_object_of_that_kind():
    cube = make_object("cube", "green", (0.5, 0.1), size=(0.04,) * 3)
    can = make_object("can", "red", (0.55, -0.15))
    with SimWorld(Scene(objects=[cube, can])) as world:  # kinds need the full head camera
        seen = look(world, Target("point", None, "can"))
        assert seen.success and seen.seen_kind == "can", seen
        assert np.linalg.norm(np.array(seen.object_position[:2]) - (0.55, -0.15)) < 0.03
        pointed = point_at(world, Target("point", None, "cube"))
        assert pointed.success, pointed
        assert np.linalg.norm(np.array(pointed.object_position[:2]) - (0.5, 0.1)) < 0.03


def test_drive_turns_and_drives_by_odometry_and_refuses_bad_motions():
    with SimWorld(Scene(objects=[]), scene_size=(32, 24), arm_size=(32, 24)) as world:
        turned = drive(world, BaseMotion("right", 45.0))
        assert turned.success and turned.done == pytest.approx(45.0, abs=3)
        assert math.remainder(world.base_pose()[2], 2 * math.pi) == pytest.approx(
            -math.pi / 4, abs=math.radians(3))
        x0, y0, _ = world.base_pose()
        moved = drive(world, BaseMotion("forward", 0.2))
        assert moved.success
        x, y, _ = world.base_pose()
        assert math.hypot(x - x0, y - y0) == pytest.approx(0.2, abs=0.02)
        back = drive(world, BaseMotion("back", None))  # the default step
        assert back.success and back.amount == DriveParams().default_distance
        with pytest.raises(ValueError, match="direction"):
            drive(world, BaseMotion("up"))


@settings(max_examples=60, deadline=None)
@given(direction=st.text(max_size=8) | st.sampled_from(DIRECTIONS),
       amount=st.none() | st.floats(allow_nan=True, allow_infinity=True))
def test_base_motions_are_checked_never_crash(direction, amount):
    try:
        value = check_motion(BaseMotion(direction, amount))
    except ValueError as exc:
        assert "direction" in str(exc) or "amount" in str(exc)
    else:
        assert direction in DIRECTIONS and value > 0 and math.isfinite(value)


@settings(max_examples=60, deadline=None)
@given(ox=st.floats(0.2, 0.8), oy=st.floats(-0.3, 0.3))
def test_a_detour_goes_round_an_object_in_the_way(ox, oy):
    fp = Footprint()
    a, b, o = np.array([0.0, 0.0]), np.array([1.0, 0.0]), np.array([ox, oy])
    blocked = path_blocker(a, b, [o], fp) is not None
    assert blocked == (abs(oy) < fp.corridor)
    v = via_point(a, b, [o], fp)
    if blocked:
        assert v is not None
        assert path_blocker(a, v, [o], fp) is None and path_blocker(v, b, [o], fp) is None
    else:
        assert v is None


def test_the_approach_drives_round_an_object_in_the_way():
    target = make_object("cube", "red", (0.95, 0.0), size=(0.04,) * 3)
    blocker = make_object("can", "blue", (0.55, 0.02))
    with SimWorld(Scene(objects=[target, blocker]), **SMALL) as world:
        outcome = find_approach_grip(world, Target("grip", "red", "cube"), places=PLACES)
        assert outcome.success and world.truth.judge("red_cube")[0], outcome
        assert np.linalg.norm(world.truth.object_position("blue_can")[:2] - (0.55, 0.02)) < 0.02


def test_evaluate_skills_honesty_reports_no_believed_success(capsys):
    from teachbot.interfaces.cli import main

    assert main(["evaluate", "skills", "--skill", "honesty", "--scenes", "1", "--first", "4",
                 "--json"]) == 0
    result = json.loads(capsys.readouterr().out)["honesty"]
    assert result["scenes"] == 1 and result["believed_success_rate"] == 0.0
    row = result["rows"][0]  # seed 4: "point at the red cube" where a red can stands
    assert row["named_truly"] and row["cause"] == "wrong_kind", row
