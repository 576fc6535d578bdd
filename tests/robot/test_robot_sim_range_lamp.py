"""The simulated base's range finder (HC-SR04 stand-in, seed 001) and lamp:
the reading against the scene's geometry, the drive that stops on it, and the
room light and lamp in the head camera's picture."""

from __future__ import annotations

import numpy as np
import pytest

from teachbot.agent.skills.motion import BaseParams, drive_by, range_limited
from teachbot.agent.skills.run import SkillFailure
from teachbot.robot.sim.scenes import Scene, make_object
from teachbot.robot.sim.world import SimWorld

SMALL = {"scene_size": (160, 120), "arm_size": (80, 60)}
#: The range finder's site on the base's front (robot.xml).
SENSOR_X = 0.152


def _box_ahead(x: float) -> Scene:
    return Scene(objects=[make_object("box", "red", (x, 0.0), size=(0.06, 0.12, 0.06),
                                      name="box")])


def test_range_is_the_distance_to_the_object_ahead_and_none_when_clear():
    with SimWorld(_box_ahead(0.55), **SMALL) as world:
        world.wait(0.02)
        assert world.range_m() == pytest.approx(0.55 - 0.03 - SENSOR_X, abs=0.003)
        world.drive(0.0, -1.5)  # turned away (not to the table): nothing within 4 m
        world.wait(1.2)
        world.stop()
        world.wait(0.05)
        assert world.range_m() is None


def test_a_drive_slows_on_the_range_and_stops_before_the_object():
    with SimWorld(_box_ahead(0.50), **SMALL) as world:
        world.wait(0.02)
        start = world.truth.object_position("box").copy()
        params = BaseParams()
        assert range_limited(world, 0.25, params) == pytest.approx(0.25)  # 0.32 m free
        with pytest.raises(SkillFailure) as failure:
            drive_by(world, 0.60, params)  # would end 0.1 m inside the box
        assert failure.value.cause == "blocked"
        r = world.range_m()
        assert r is not None and 0.02 <= r <= params.range_stop + 0.01
        assert np.linalg.norm(world.truth.object_position("box")[:2] - start[:2]) < 0.002
        assert range_limited(world, 0.25, params) == pytest.approx(0.0, abs=0.012)
        assert range_limited(world, -0.1, params) == -0.1  # backing off is never held


def test_room_light_and_lamp_change_the_head_cameras_picture():
    with SimWorld(_box_ahead(0.55), **SMALL, room_light=0.0) as world:
        assert world.light() == 0.0 and not world.lamp_on
        dark = world.frame("scene", depth=False).rgb.mean()
        assert world.set_lamp(True) and world.lamp_on
        lit = world.frame("scene", depth=False).rgb.mean()
        world.set_room_light(1.0)
        world.set_lamp(False)
        day = world.frame("scene", depth=False).rgb.mean()
        assert dark < 5 < 40 < lit < day
        with pytest.raises(ValueError, match="room light"):
            world.set_room_light(1.5)


def test_a_dark_room_turns_the_lamp_on_and_the_objects_are_then_found():
    from teachbot.agent.skills.sensing import SenseParams, look_for, search
    from teachbot.agent.skills.target import Target

    scene = Scene(objects=[make_object("cube", "red", (0.55, 0.10), name="cube"),
                           make_object("cylinder", "blue", (0.60, -0.15), name="cylinder")])
    target = Target.parse("grip the red cube")
    with SimWorld(scene, room_light=0.02) as world:
        # what the robot would see in the dark without a lamp: no red cube
        params = SenseParams()
        without = SenseParams(dark_below=0.0)
        assert not look_for(world, target, without).fits and not world.lamp_on
        look, turns = search(world, target, params)
        assert world.lamp_on and turns == 0
        assert len(look.fits) == 1
        assert np.linalg.norm(look.fits[0].centre[:2] - world.truth.object_position("cube")[:2]) \
            < 0.03
        colours = {s.region.colour for s in look.everything}
        assert {"red", "blue"} <= colours
        # the light sensor reads the room bright again: the lamp goes off
        world.set_room_light(1.0)
        look_for(world, target, params)
        assert not world.lamp_on


def test_the_approach_stops_on_the_range_for_an_object_it_did_not_plan_round():
    """The head camera's estimate put the target beyond a box it never saw
    (drive_to is given no obstacles): the range reading stops the approach."""
    from teachbot.agent.skills.motion import drive_to

    with SimWorld(_box_ahead(0.45), **SMALL) as world:
        world.wait(0.02)
        start = world.truth.object_position("box").copy()
        with pytest.raises(SkillFailure) as failure:
            drive_to(world, np.array([0.95, 0.0]), 0.20)
        assert failure.value.cause == "blocked"
        assert np.linalg.norm(world.truth.object_position("box")[:2] - start[:2]) < 0.002
        assert world.base_pose()[0] < 0.45 - 0.03 - 0.15  # the base's front short of the box
