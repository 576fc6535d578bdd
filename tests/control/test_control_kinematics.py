"""Kinematics: seed 001 eq. 1-6 forward kinematics against MuJoCo, IK, reach."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from teachbot.control.kinematics import (
    ArmGeometry,
    direction_cosines,
    forward_kinematics,
    inverse_kinematics,
    radial_reach,
    seed_eq6_tan_alpha,
    within_reach,
)
from teachbot.robot.sim.world import SimWorld

BODY_OF_POINT = {
    "yaw": "turret",
    "shoulder": "upper_arm",
    "elbow": "forearm",
    "wrist": "wrist",
    "roll": "hand",
}


@pytest.fixture(scope="module")
def world():
    w = SimWorld(scene_size=(32, 24), arm_size=(32, 24))
    yield w
    w.close()


def test_forward_kinematics_matches_mujoco_bodies_to_a_millimetre(world):
    rng = np.random.default_rng(1)
    worst = 0.0
    for _ in range(25):
        q = {
            "yaw": rng.uniform(-3.0, 3.0),
            "shoulder": rng.uniform(-0.5, 2.5),
            "elbow": rng.uniform(-2.5, 2.5),
            "wrist": rng.uniform(-2.5, 2.5),
            "roll": rng.uniform(-1.5, 1.5),
        }
        base = (rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-3, 3))
        world.set_base_pose(*base)
        world.set_arm_pose(q)
        world_from_base = np.linalg.inv(world.base_from_world())
        points = forward_kinematics(q, world.geometry)
        for point, body in BODY_OF_POINT.items():
            p = (world_from_base @ np.r_[points[point], 1.0])[:3]
            worst = max(worst, float(np.linalg.norm(p - world.body_position(body))))
        p = (world_from_base @ np.r_[points["grasp"], 1.0])[:3]
        worst = max(worst, float(np.linalg.norm(p - world.grasp_site_position())))
    assert worst < 1e-3


def test_direction_cosines_are_unit_and_follow_eq_1_and_2():
    for delta, zeta in [(0.3, 0.7), (-2.0, 1.2), (1.0, -0.4)]:
        c = direction_cosines(delta, zeta)
        assert c @ c == pytest.approx(1.0)
        assert c[2] == pytest.approx(math.cos(math.pi / 2 - zeta))  # eq. 1
        assert c[1] == pytest.approx(math.cos(zeta) * math.sin(delta))  # eq. 2


def test_printed_eq6_is_not_the_angle_to_the_x_axis_at_zero_yaw():
    # At delta = 0 the link lies in the xz-plane at zeta above the x-axis, so
    # tan(alpha) must be tan(zeta); the printed eq. 6 gives cot(zeta).
    zeta = 0.4
    assert seed_eq6_tan_alpha(0.0, zeta) == pytest.approx(1 / math.tan(zeta))
    cos_alpha = direction_cosines(0.0, zeta)[0]
    assert math.acos(cos_alpha) == pytest.approx(zeta)


@settings(max_examples=50, deadline=None)
@given(
    r=st.floats(0.14, 0.30),
    angle=st.floats(-2.5, 2.5),
    z=st.floats(0.0, 0.12),
)
def test_inverse_kinematics_round_trips(r, angle, z):
    g = ArmGeometry()
    target = np.array([g.mount[0] + r * math.cos(angle), r * math.sin(angle), z])
    if not within_reach(target, g):
        with pytest.raises(ValueError):
            inverse_kinematics(target, g)
        return
    q = inverse_kinematics(target, g)
    points = forward_kinematics(q, g)
    assert np.linalg.norm(points["grasp"] - target) < 1e-9
    # top-down: the tool axis points straight down
    tool = points["grasp"] - points["roll"]
    assert tool[2] == pytest.approx(-g.roll_to_grasp)


def test_out_of_reach_raises_with_the_reach_in_the_message():
    with pytest.raises(ValueError, match="out of reach"):
        inverse_kinematics((1.0, 0.0, 0.0))
    with pytest.raises(ValueError, match="finite"):
        inverse_kinematics((float("nan"), 0.0, 0.0))
    assert not within_reach((1.0, 0.0, 0.0))
    assert within_reach((0.30, 0.0, 0.03))


def test_radial_reach_brackets_the_reachable_ring():
    g = ArmGeometry()
    inner, outer = radial_reach(0.03, g)
    assert inner < outer
    mid = (inner + outer) / 2
    assert within_reach((g.mount[0] + mid, 0.0, 0.03), g)
    assert not within_reach((g.mount[0] + outer + 0.01, 0.0, 0.03), g)
