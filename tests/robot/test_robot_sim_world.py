"""The MuJoCo robot: servo plant match, cameras with depth, base drive, errors."""

from __future__ import annotations

import math

import numpy as np
import pytest

import control as ct
from teachbot.robot.sim.scenes import Scene, make_object
from teachbot.robot.sim.world import STOW_POSE, ServoParams, SimWorld


def _step_trace(world, joint, seconds, setter):
    q0 = world.joint_states().positions[joint]
    setter(q0)
    times, values = [0.0], [0.0]
    t0 = world.time
    for _ in range(round(seconds / world.control_dt)):
        world.wait(world.control_dt)
        times.append(world.time - t0)
        values.append(world.joint_states().positions[joint] - q0)
    return np.array(times), np.array(values)


@pytest.mark.parametrize("joint", ["yaw", "shoulder", "elbow", "wrist"])
def test_open_loop_joint_step_matches_the_servo_plant_400_over_s2_plus_50s(joint):
    with SimWorld(mode="plant", scene_size=(32, 24), arm_size=(32, 24)) as world:
        u = 0.05
        t, q = _step_trace(world, joint, 0.3, lambda q0: world.set_plant_inputs({joint: u}))
    _, analytic = ct.step_response(ct.tf([400.0], [1.0, 50.0, 0.0]), T=t)
    analytic = u * analytic
    assert np.max(np.abs(q - analytic)) < 0.01 * np.max(np.abs(analytic))


def test_native_pd_servo_step_matches_the_closed_loop_of_the_plant():
    params = ServoParams()
    with SimWorld(mode="pd", scene_size=(32, 24), arm_size=(32, 24)) as world:
        t, q = _step_trace(
            world, "elbow", 0.4, lambda q0: world.set_joint_targets({"elbow": q0 + 0.2})
        )
    k = params.plant_gain
    loop = ct.tf([k * params.kp], [1.0, params.plant_pole + k * params.kd, k * params.kp])
    _, expected = ct.step_response(loop, T=t)
    assert np.max(np.abs(q - 0.2 * expected)) < 0.02 * 0.2
    assert q[-1] == pytest.approx(0.2, abs=0.004)  # settled within 2 %


@pytest.fixture(scope="module")
def cube_world():
    cube = make_object("cube", "red", (0.55, 0.05), size=(0.045, 0.045, 0.045))
    ball = make_object("sphere", "blue", (0.7, -0.2), size=(0.05,))
    world = SimWorld(Scene(objects=[cube, ball]))
    world.wait(0.3)
    yield world
    world.close()


def test_scene_frame_has_rgb_depth_and_back_projects_onto_the_object(cube_world):
    frame = cube_world.frame("scene")
    assert frame.rgb.shape == (240, 320, 3) and frame.rgb.dtype == np.uint8
    assert frame.depth.shape == (240, 320) and frame.depth.dtype == np.float32
    mask = cube_world.truth.segmentation("scene")["red_cube"]
    assert mask.sum() > 50
    ys, xs = np.nonzero(mask)
    u, v = float(np.median(xs)), float(np.median(ys))
    d = float(np.median(frame.depth[mask]))
    p = frame.point_in_world(u, v, d)
    centre = cube_world.truth.object_position("red_cube")
    # the visible surface lies within the cube's half-diagonal of its centre
    assert np.linalg.norm(p - centre) < 0.045
    # the red pixels of the frame are where the truth mask says
    red = (frame.rgb[..., 0] > 150) & (frame.rgb[..., 1] < 80)
    assert (red & mask).sum() > 0.8 * red.sum()


def test_arm_camera_points_along_the_gripper(cube_world):
    frame = cube_world.frame("arm")
    assert frame.rgb.shape == (120, 160, 3)
    optical_axis = frame.pose[:3, 2]
    grasp = cube_world.grasp_site_position()
    cam = frame.pose[:3, 3]
    along = (grasp - cam) / np.linalg.norm(grasp - cam)
    assert optical_axis @ along > 0.999


def test_ground_truth_boxes_cover_visible_objects(cube_world):
    boxes = cube_world.truth.boxes("scene")
    assert set(boxes) == {"red_cube", "blue_sphere"}
    x, y, w, h = boxes["red_cube"]
    assert 0 <= x < 320 and 0 <= y < 240 and w > 5 and h > 5


def test_driving_forward_and_turning_follow_the_differential_drive():
    with SimWorld(scene_size=(32, 24), arm_size=(32, 24)) as world:
        world.drive(0.2, 0.0)
        world.wait(1.0)
        x, y, yaw = world.base_pose()
        assert x == pytest.approx(0.2, abs=0.01) and abs(y) < 1e-3 and abs(yaw) < 1e-3
        world.drive(0.0, 0.5)
        world.wait(1.0)
        assert world.base_pose()[2] == pytest.approx(0.5, abs=0.02)
        world.stop()
        world.wait(0.3)
        before = world.base_pose()
        world.wait(0.5)
        assert np.allclose(before, world.base_pose(), atol=1e-3)


def test_gripper_opens_and_closes():
    with SimWorld(scene_size=(32, 24), arm_size=(32, 24)) as world:
        world.set_gripper(0.02)
        world.wait(0.5)
        assert world.gripper_opening() == pytest.approx(0.02, abs=0.002)


def test_stow_pose_is_held():
    with SimWorld(scene_size=(32, 24), arm_size=(32, 24)) as world:
        world.wait(0.5)
        q = world.joint_states().positions
        assert all(math.isclose(q[j], v, abs_tol=1e-3) for j, v in STOW_POSE.items())


def test_bad_requests_raise_clear_errors():
    with SimWorld(scene_size=(32, 24), arm_size=(32, 24)) as world:
        with pytest.raises(ValueError, match="unknown camera"):
            world.frame("nose")
        with pytest.raises(ValueError, match="unknown arm joint"):
            world.set_joint_targets({"knee": 0.0})
        with pytest.raises(ValueError, match="finite"):
            world.set_joint_targets({"elbow": float("nan")})
        with pytest.raises(ValueError, match="plant"):
            world.set_plant_inputs({"elbow": 0.1})
        with pytest.raises(ValueError, match="wait"):
            world.wait(-1)
    with pytest.raises(ValueError, match="mode"):
        SimWorld(mode="magic")


def test_the_robots_own_body_is_never_white_or_black_to_the_colour_table():
    # otherwise the robot would find "the white cube" on its own chassis
    from teachbot.vision.colour import COLOUR_NAMES, colour_labels

    with SimWorld() as world:
        m = world.model
        base_root = m.body_rootid[m.body("base").id]
        robot_geoms = [g for g in range(m.ngeom) if m.body_rootid[m.geom_bodyid[g]] == base_root]
        bad = {COLOUR_NAMES.index("white"), COLOUR_NAMES.index("black")}
        for heading in (0.0, 1.5, 3.0, -2.0):
            world.set_base_pose(0.0, 0.0, heading)
            world.set_joint_targets({"yaw": heading / 3, "shoulder": 0.8, "elbow": -1.5})
            world.wait(0.4)
            for camera in ("scene", "arm"):  # the robot's own cameras
                frame = world.frame(camera, depth=False)
                robot = np.isin(world.truth.geom_ids(camera), robot_geoms)
                labels = colour_labels(frame.rgb)[robot]
                assert robot.sum() > 0 or camera == "arm"
                assert np.isin(labels, list(bad)).mean() < 0.01, (camera, heading)


def test_set_arm_pose_teleports_at_rest_and_the_servo_holds_it():
    pose = {"yaw": 0.4, "shoulder": 1.0, "elbow": -1.2, "wrist": -0.5, "roll": 0.3}
    with SimWorld(scene_size=(32, 24), arm_size=(32, 24)) as world:
        world.set_arm_pose(pose)
        states = world.joint_states()
        assert all(states.positions[j] == pytest.approx(v, abs=1e-9) for j, v in pose.items())
        assert all(abs(states.velocities[j]) < 1e-9 for j in pose)
        assert world.joint_targets() == pytest.approx(pose)
        world.wait(0.3)
        q = world.joint_states().positions
        assert all(q[j] == pytest.approx(v, abs=2e-3) for j, v in pose.items())
        with pytest.raises(ValueError, match="outside its range"):
            world.set_arm_pose({"shoulder": 3.5})
        with pytest.raises(ValueError, match="unknown arm joint"):
            world.set_arm_pose({"knee": 0.0})


def test_step_advances_whole_physics_steps_and_rejects_bad_counts():
    with SimWorld(scene_size=(32, 24), arm_size=(32, 24)) as world:
        t0 = world.time
        world.step(7)
        assert world.time - t0 == pytest.approx(7 * world.timestep)
        for bad in (-1, 1.5, True):
            with pytest.raises(ValueError, match="physics steps"):
                world.step(bad)


def test_move_object_teleports_and_shifts_an_object_at_rest():
    cube = make_object("cube", "red", (0.5, 0.0), size=(0.04, 0.04, 0.04))
    with SimWorld(Scene(objects=[cube]), scene_size=(32, 24), arm_size=(32, 24)) as world:
        world.wait(0.2)
        z = world.truth.object_position("red_cube")[2]
        world.truth.move_object("red_cube", (0.6, 0.1, z))
        assert world.truth.object_position("red_cube") == pytest.approx([0.6, 0.1, z])
        world.truth.move_object("red_cube", shift=(0.0, -0.05))
        world.wait(0.2)
        assert world.truth.object_position("red_cube")[:2] == pytest.approx([0.6, 0.05], abs=2e-3)
        with pytest.raises(ValueError, match="exactly one"):
            world.truth.move_object("red_cube")
        with pytest.raises(ValueError, match="no object"):
            world.truth.move_object("blue_ball", shift=(0, 0))
