"""View-taking that keeps clear of the other objects (issue 10 §6): the plan's
geometry on its own, and the whole skill in the simulator judged by ground truth."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from teachbot.agent.recognition import locate
from teachbot.agent.skills.views import (
    ClearanceParams,
    Neighbour,
    interpolated,
    plan_gap,
    plan_views,
    sweep_gap,
    take_views,
)
from teachbot.control.kinematics import ArmGeometry
from teachbot.dialogue.ports import SeenObject
from teachbot.robot.sim.scenes import Scene, make_object
from teachbot.robot.sim.world import STOW_POSE, SimWorld


@dataclass
class Planar:
    """Only what the planner reads of a robot: its pose and arm geometry."""

    pose: tuple[float, float, float] = (0.0, 0.0, 0.0)
    geometry: ArmGeometry = field(default_factory=ArmGeometry)

    def base_pose(self):
        return self.pose

    def base_from_world(self):
        x, y, yaw = self.pose
        c, s = math.cos(yaw), math.sin(yaw)
        t = np.eye(4)
        t[:2, :2] = [[c, s], [-s, c]]
        t[:2, 3] = -t[:2, :2] @ np.array([x, y])
        return t


def _points(plan, start=(0.0, 0.0, 0.0)):
    """The plan's moves turned into the polyline the base drives."""
    x, y, yaw = start
    pts = [np.array([x, y])]
    for kind, amount in plan.moves:
        if kind == "turn":
            yaw += amount
        else:
            x, y = x + amount * math.cos(yaw), y + amount * math.sin(yaw)
            pts.append(np.array([x, y]))
    return pts, yaw


def test_a_turn_is_checked_over_the_arc_it_sweeps_not_a_full_circle():
    """An object right behind the base is clear of a small turn, not of a half turn."""
    params = ClearanceParams()
    behind = Neighbour(np.array([-0.26, 0.0]), 0.03, 0.05)
    ahead = [np.zeros(2), np.array([0.3, 0.02])]
    assert plan_gap(ahead, np.array([1.0, 0.0]), np.array([0.7, 0.0]), [behind], params, 0.10,
                    0.0) >= params.clearance
    back = [np.zeros(2), np.array([0.0, 0.3])]
    assert plan_gap(back, np.array([1.0, 0.0]), np.array([0.3, 0.3]), [behind], params, 0.10,
                    0.0) < params.clearance


def test_nothing_in_the_way_means_the_straight_approach():
    plan = plan_views(Planar(), np.array([0.7, 0.0]), 0.24, [])
    pts, yaw = _points(plan)
    assert plan.heading_offset_deg == 0.0 and len(pts) == 2
    assert np.allclose(pts[-1], [0.7 - 0.34, 0.0], atol=1e-6) and abs(yaw) < 1e-6


def test_an_object_on_the_straight_line_is_driven_round():
    sphere = Neighbour(np.array([0.40, 0.02]), 0.03, 0.06, "sphere")
    params = ClearanceParams()
    plan = plan_views(Planar(), np.array([0.78, 0.0]), 0.24, [sphere], params)
    pts, yaw = _points(plan)
    # the stand point is stand-off ahead of the object, facing it ...
    mount = pts[-1] + 0.10 * np.array([math.cos(yaw), math.sin(yaw)])
    assert plan.stand_off_change in params.stand_off_steps
    assert abs(np.linalg.norm(np.array([0.78, 0.0]) - mount) - 0.24 - plan.stand_off_change) \
        < 1e-6
    # ... and the planned route keeps the clearance the straight one broke
    u = np.array([math.cos(yaw), math.sin(yaw)])
    straight = plan_gap([np.zeros(2), np.array([0.44, 0.0])], np.array([1.0, 0.0]),
                        np.array([0.78, 0.0]), [sphere], params, 0.10)
    assert straight < 0 <= params.clearance <= plan.clearance
    assert plan_gap(pts, u, np.array([0.78, 0.0]), [sphere], params, 0.10, 0.0) \
        >= params.clearance
    assert plan.slow  # a sphere near the way: the base goes slowly


@settings(max_examples=40, deadline=None)
@given(st.floats(0.45, 1.0), st.floats(-0.4, 0.4),
       st.lists(st.tuples(st.floats(-1.2, 1.2), st.floats(-1.2, 1.2), st.floats(0.0, 0.08)),
                max_size=6))
def test_plan_never_crashes_and_ends_at_the_stand_off(tx, ty, others):
    neighbours = [Neighbour(np.array([x, y]), r, 0.05) for x, y, r in others]
    plan = plan_views(Planar(), np.array([tx, ty]), 0.24, neighbours)
    pts, yaw = _points(plan)
    mount = pts[-1] + 0.10 * np.array([math.cos(yaw), math.sin(yaw)])
    assert abs(np.linalg.norm(np.array([tx, ty]) - mount) - 0.24 - plan.stand_off_change) < 1e-6
    if not neighbours:
        assert plan.clearance == math.inf


def test_bad_clearance_is_refused():
    with pytest.raises(ValueError, match="clearance"):
        ClearanceParams(clearance=-0.01)
    with pytest.raises(ValueError, match="headings_deg"):
        ClearanceParams(headings_deg=())


def test_a_low_arm_move_past_a_neighbour_is_seen_as_a_touch():
    robot = Planar()
    low = {"yaw": 0.0, "shoulder": 0.2, "elbow": -1.0, "wrist": -0.8, "roll": 0.0}
    params = ClearanceParams()
    hand = np.array([0.35, 0.0])  # about where the low pose puts the hand
    near = Neighbour(hand, 0.03, 0.06)
    far = Neighbour(np.array([0.35, 0.4]), 0.03, 0.06)
    path = interpolated(STOW_POSE | {"yaw": 0.0}, low)
    assert sweep_gap(robot, path, [near], params) < 0
    assert sweep_gap(robot, path, [far], params) > params.clearance


def test_views_round_a_sphere_in_the_way_move_nothing():
    """A sphere on the straight line to the object: the old approach rolled it away."""
    scene = Scene(objects=[make_object("cube", "red", (0.78, 0.0), size=(0.045, 0.045, 0.045),
                                       name="target"),
                           make_object("sphere", "blue", (0.42, 0.02), size=(0.05,),
                                       name="sphere"),
                           make_object("box", "green", (0.70, 0.22), name="box")])
    with SimWorld(scene, scene_size=(240, 180), arm_size=(120, 90)) as world:
        world.wait(0.3)
        start_pose = np.array(world.base_pose())
        before = {o.name: world.truth.object_position(o.name).copy() for o in scene.objects}
        mask = world.truth.segmentation("scene")["target"]
        ys, xs = np.nonzero(mask)
        k = world.intrinsics("scene")
        seen = SeenObject(id="t", colour="red", shape=None,
                          position=(xs.mean() / k.width, ys.mean() / k.height))
        centre = locate(world, seen)
        views = take_views(world, centre)
        assert views.ok and len(views.rois) >= 4
        for name, p in before.items():
            moved = np.linalg.norm(world.truth.object_position(name)[:2] - p[:2])
            assert moved < 0.01, f"{name} moved {moved:.3f} m"
        pose = np.array(world.base_pose())
        assert np.linalg.norm(pose[:2] - start_pose[:2]) < 0.02
        assert abs(math.remainder(pose[2] - start_pose[2], 2 * math.pi)) < 0.03
