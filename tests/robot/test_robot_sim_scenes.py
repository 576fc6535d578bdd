"""Scenes: seeded, valid, every kind loads in MuJoCo and rests on the floor."""

from __future__ import annotations

import math

import numpy as np
import pytest

from teachbot.robot.sim.scenes import KINDS, Scene, make_object, random_scene
from teachbot.robot.sim.world import SimWorld


def test_the_same_seed_gives_the_same_scene_and_others_differ():
    assert random_scene(7) == random_scene(7)
    assert random_scene(7) != random_scene(8)


@pytest.mark.parametrize("seed", range(20))
def test_random_scenes_have_unique_colours_and_spacing(seed):
    scene = random_scene(seed)
    colours = [o.colour for o in scene.objects]
    assert len(colours) == len(set(colours))
    for i, a in enumerate(scene.objects):
        for b in scene.objects[i + 1 :]:
            assert math.dist(a.position, b.position) >= 0.13
        assert a.grip_width < 0.08  # fits the open gripper with a margin


def test_every_kind_loads_and_rests_where_it_was_put():
    objects = [
        make_object(kind, colour, (0.4 + 0.15 * (i % 5), -0.35 + 0.2 * (i // 5)), yaw=0.3 * i)
        for i, (kind, colour) in enumerate(zip(KINDS, ["red", "green", "blue", "yellow", "cyan",
                                                       "magenta", "orange", "black", "white",
                                                       "red"], strict=True))
    ]
    objects[-1] = make_object(KINDS[-1], "green", objects[-1].position, name="green_banana")
    with SimWorld(Scene(objects=objects), scene_size=(32, 24), arm_size=(32, 24)) as world:
        world.wait(1.0)
        for obj in objects:
            p = world.truth.object_position(obj.name)
            assert np.linalg.norm(p[:2] - np.array(obj.position)) < 0.01, obj.name
            assert p[2] == pytest.approx(obj.height / 2, abs=0.005), obj.name


def test_bad_scene_requests_raise():
    with pytest.raises(ValueError, match="kind"):
        make_object("dragon", "red", (0.5, 0.0))
    with pytest.raises(ValueError, match="colour"):
        make_object("cube", "plaid", (0.5, 0.0))
    with pytest.raises(ValueError, match="n_objects"):
        random_scene(0, n_objects=20)
    with pytest.raises(ValueError, match="no object"):
        random_scene(0).get("nothing")
