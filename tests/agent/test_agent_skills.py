"""Pointing and tracking skills on the real simulator, judged by ground truth."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from teachbot.agent.skills import (
    GripParams,
    Target,
    TrackParams,
    point_at,
    pointing_error,
    pointing_pose,
    track,
)
from teachbot.control.kinematics import ArmGeometry
from teachbot.robot.sim.scenes import Scene, make_object, random_scene
from teachbot.robot.sim.world import SimWorld

SMALL = {"scene_size": (160, 120), "arm_size": (80, 60)}


def _true_pointing_errors(world: SimWorld, name: str) -> tuple[float, float]:
    """Degrees between the simulated gripper axis (hand body -> grasp site) and
    the line to the object's true centre: in 3-D and in the horizontal plane."""
    hand, grasp = world.body_position("hand"), world.grasp_site_position()
    axis = grasp - hand
    to_object = world.truth.object_position(name) - grasp

    def angle(a, b):
        cos = np.dot(a, b) / (np.linalg.norm(a) * np.linalg.norm(b))
        return math.degrees(math.acos(float(np.clip(cos, -1, 1))))

    return angle(axis, to_object), angle(axis[:2], to_object[:2])


def _free_joint(world: SimWorld, name: str) -> tuple[int, int]:
    mj = world._mj
    j = mj.mj_name2id(world.model, mj.mjtObj.mjOBJ_JOINT, f"{name}_free")
    return int(world.model.jnt_qposadr[j]), int(world.model.jnt_dofadr[j])


@pytest.mark.parametrize("seed", [0, 3, 7])
def test_points_at_an_object_of_a_seeded_scene_within_10_degrees_of_the_truth(seed):
    scene = random_scene(seed)
    obj = scene.objects[seed % len(scene.objects)]
    with SimWorld(scene, **SMALL) as world:
        before = world.truth.object_position(obj.name)
        outcome = point_at(world, Target("point", obj.colour, obj.kind))
        assert outcome.success, outcome
        error, bearing = _true_pointing_errors(world, obj.name)
        assert error < 10 and bearing < 10, (error, bearing, outcome)
        # pointing, not gripping: fingers open, object untouched, arm out in front
        assert world.gripper_opening() > 0.08
        assert np.linalg.norm(world.truth.object_position(obj.name) - before) < 0.005
        assert world.grasp_site_position()[2] > 0.05
        est = np.array(outcome.object_position)
        assert np.linalg.norm(est[:2] - before[:2]) < 0.03


def test_turns_to_search_and_points_at_an_object_beside_the_robot():
    disc = make_object("disc", "yellow", (0.1, 0.6), size=(0.06, 0.022))
    with SimWorld(Scene(objects=[disc]), **SMALL) as world:
        outcome = point_at(world, Target("point", "yellow", "disc"))
        assert outcome.success, outcome
        assert abs(world.base_pose()[2]) > math.radians(30)  # it had to turn to see it
        assert outcome.search_turns >= 1
        assert max(_true_pointing_errors(world, "yellow_disc")) < 10


def test_points_from_above_at_an_object_close_to_the_base():
    cube = make_object("cube", "red", (0.30, -0.05), size=(0.04, 0.04, 0.04))
    with SimWorld(Scene(objects=[cube]), **SMALL) as world:
        outcome = point_at(world, Target.parse("point at the red cube"))
        assert outcome.success and outcome.pointing_from_above, outcome
        assert max(_true_pointing_errors(world, "red_cube")) < 10
        assert np.linalg.norm(world.truth.object_position("red_cube")[:2] - (0.30, -0.05)) < 0.005


def test_pointing_at_an_absent_object_reports_not_found():
    cube = make_object("cube", "red", (0.6, 0.0))
    with SimWorld(Scene(objects=[cube]), **SMALL) as world:
        outcome = point_at(world, Target("point", "green", "ball"),
                           grip_params=GripParams(max_search_turns=1))
        assert not outcome.success and outcome.failure_cause == "not_found"
        outcome = track(world, Target("track", "green", "ball"), seconds=1.0,
                        grip_params=GripParams(max_search_turns=1))
        assert not outcome.success and outcome.failure_cause == "not_found"


@settings(max_examples=50, deadline=None)
@given(r=st.floats(0.25, 0.9), bearing=st.floats(-2.5, 2.5), z=st.floats(0.0, 0.12))
def test_pointing_pose_aims_the_gripper_axis_at_any_floor_target(r, bearing, z):
    g = ArmGeometry()
    target = np.array([g.mount[0] + r * math.cos(bearing), r * math.sin(bearing), z])
    q, _ = pointing_pose(target, g)
    error, horizontal = pointing_error(q, target, g)
    assert error < 1e-6 and horizontal < 1e-6


def test_targets_come_from_parsed_commands_with_one_kind_table():
    assert Target.parse("point at the red cube") == Target("point", "red", "cube")
    assert Target.parse("track the red cube").verb == "track"
    assert Target.parse("grab the white mug").kinds == ("mug",)
    cube = Target.parse("grip the cube")  # no colour: any cube
    assert cube.colour is None and cube.accepts("cube") and not cube.accepts("cylinder")
    assert cube.accepts(None) is None  # a kind vision could not tell is not a no
    with pytest.raises(ValueError, match="not grip"):
        Target.parse("where is the red cube?")
    with pytest.raises(ValueError, match="unknown object word"):
        Target("grip", "red", "teapot")
    with pytest.raises(ValueError, match="colour or an object"):
        Target("grip", None, None)
    with pytest.raises(ValueError, match="must be text"):
        Target.parse(42)


def test_seen_shapes_and_kinds_map_through_one_table():
    from teachbot.agent.skills import SEEN_TO_KIND
    from teachbot.agent.skills.target import seen_kind

    assert seen_kind("cylinder", "rectangle") == "cylinder"  # the 3-D kind wins
    assert SEEN_TO_KIND["circle"] == "round"  # a circle may be a disc, a ball, a can ...
    round_ = Target("grip", "red", "round")
    assert all(round_.accepts(k) for k in ("disc", "ball", "sphere", "can", "cylinder", "mug"))
    assert not round_.accepts("cube")


@settings(max_examples=50, deadline=None)
@given(st.text(max_size=40))
def test_target_parse_never_crashes_on_arbitrary_text(text):
    try:
        task = Target.parse(text)
    except ValueError as exc:
        assert str(exc)
    else:
        assert task.colour or task.kind


def test_tracks_a_cube_pushed_sideways_keeping_it_centred_in_the_arm_camera():
    cube = make_object("cube", "red", (0.32, 0.0), size=(0.04, 0.04, 0.04))
    speed = 0.02  # m/s to the robot's left, 6 cm in 3 s
    with SimWorld(Scene(objects=[cube]), scene_size=(160, 120), arm_size=(160, 120)) as world:
        qadr, dadr = _free_joint(world, "red_cube")
        pushing = {"on": False}

        def push(w):
            if pushing["on"]:
                w.data.qpos[qadr + 1] += speed * w.control_dt
                w.data.qvel[dadr:dadr + 6] = 0.0

        world.listeners.append(push)
        outcome = track(world, Target.parse("track the red cube"), seconds=3.0,
                        params=TrackParams(rest_after=False),
                        on_phase=lambda name, _: pushing.update(on=name == "track"))
        assert outcome.success, outcome
        true_xy = world.truth.object_position("red_cube")[:2]
        assert true_xy[1] > 0.05  # it really moved
        assert outcome.frames >= 20 and outcome.lost_frames == 0 and outcome.moves > 0
        w = outcome.image_size[0]
        assert outcome.mean_offset_px < 0.15 * w and outcome.max_offset_px < 0.25 * w
        # ground truth: the grasp point followed the cube, and the cube's visible
        # pixels are centred in the arm camera
        assert np.linalg.norm(world.grasp_site_position()[:2] - true_xy) < 0.03
        mask = world.truth.segmentation("arm")["red_cube"]
        ys, xs = np.nonzero(mask)
        k = world.intrinsics("arm")
        assert math.hypot(xs.mean() - k.cx, ys.mean() - k.cy) < 0.2 * w


def test_tracking_follows_with_the_base_when_the_object_leaves_the_arms_reach():
    from teachbot.evaluation.skills import Pusher

    cube = make_object("cube", "green", (0.34, 0.0), size=(0.04, 0.04, 0.04))
    with SimWorld(Scene(objects=[cube]), scene_size=(160, 120), arm_size=(160, 120)) as world:
        pusher = Pusher(world, "green_cube", (0.04, 0.0))  # away from the robot, 12 cm
        world.listeners.append(pusher)
        outcome = track(world, Target("track", "green", "cube"), seconds=3.0,
                        params=TrackParams(rest_after=False),
                        on_phase=lambda name, _: setattr(pusher, "on", name == "track"))
        assert outcome.success and outcome.base_moves > 0 and outcome.lost_frames == 0, outcome
        assert world.base_pose()[0] > 0.03  # the base drove after it
        p = world.truth.object_position("green_cube")
        assert p[0] > 0.44 and np.linalg.norm(world.grasp_site_position()[:2] - p[:2]) < 0.03


def test_tracking_reports_a_lost_object_and_stows_the_arm():
    cube = make_object("cube", "blue", (0.33, 0.02), size=(0.04, 0.04, 0.04))
    with SimWorld(Scene(objects=[cube]), **SMALL) as world:
        qadr, dadr = _free_joint(world, "blue_cube")

        def on_phase(name, w):
            if name == "track":  # the object vanishes far behind the robot
                w.data.qpos[qadr:qadr + 2] = (-3.0, 3.0)
                w.data.qvel[dadr:dadr + 6] = 0.0

        outcome = track(world, Target("track", "blue", "cube"), seconds=3.0, on_phase=on_phase)
        assert not outcome.success and outcome.failure_cause == "lost_in_arm_camera"
        assert outcome.lost_frames > TrackParams().max_lost_frames
        assert world.joint_states().positions["yaw"] == pytest.approx(math.pi, abs=0.05)


def test_chat_find_points_the_arm_and_track_follows(tmp_path, capsys, monkeypatch):
    """``teachbot chat --scene sim --script``: find reports pointing and the arm points."""
    from teachbot.agent import controller as controller_module
    from teachbot.interfaces.cli import main

    # what the robot will see: the first object with a shape label in scene 0
    perception, world = controller_module.sim_perception(size=(320, 240))
    seen = [o for o in perception.visible_objects() if o.shape]
    world.close()
    colour, shape = seen[0].colour, seen[0].shape
    name = next(o.name for o in world.scene.objects if o.colour == colour)

    opened, pointing = [], []
    real_open = controller_module.Controller.open.__func__

    def keep(cls, *args, **kwargs):  # the real controller, kept and watched by ground truth
        controller = real_open(cls, *args, **kwargs)
        sim = controller.motion.world
        sim.listeners.append(lambda w: pointing.append(
            (w.time, max(_true_pointing_errors(w, name)))))
        opened.append(controller)
        return controller

    monkeypatch.setattr(controller_module.Controller, "open", classmethod(keep))
    script = tmp_path / "talk.txt"
    script.write_text(f"find the {colour} {shape}\n", encoding="utf-8")
    assert main(["chat", "--scene", "sim", "--script", str(script), "--json",
                 "--db", "sqlite://"]) == 0
    turn = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert "pointing" in turn["reply"], turn
    motion = opened[-1].motion
    outcome = motion.outcomes[-1]
    assert outcome["skill"] == "point" and outcome["success"]
    assert [p for p, _ in outcome["phases"]] == ["find", "point", "rest", "done"]
    # ground truth: the real gripper axis was on the object for at least a second
    on_target = [t for t, error in pointing if error < 10]
    assert on_target and on_target[-1] - on_target[0] >= 1.0
    assert abs(outcome["joints"]["yaw"]) < math.pi / 2  # turned from the stowed pose
    # then the arm was lowered out of the head camera's view again
    q = motion.world.joint_states().positions
    assert q["yaw"] == pytest.approx(motion.world.rest_pose["yaw"], abs=0.02)


def test_chat_track_follows_the_object_in_the_arm_camera():
    from teachbot.agent.controller import Controller

    with Controller.open("sqlite://", scene="sim") as controller:
        seen = [o for o in controller.perception.visible_objects() if o.shape]
        obj = seen[-1]
        turn = controller.respond(f"track the {obj.colour} {obj.shape}")
        outcome = controller.motion.outcomes[-1]
        assert outcome["skill"] == "track" and outcome["success"], outcome
        assert "following" in turn.reply
        assert outcome["frames"] > 10 and outcome["mean_offset_px"] < 20


def test_evaluate_skills_command_reports_ground_truth_figures(capsys):
    from teachbot.interfaces.cli import main

    assert main(["evaluate", "skills", "--scenes", "2", "--tracks", "1", "--seconds", "1",
                 "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    pointing, tracking = result["pointing"], result["tracking"]
    assert pointing["scenes"] == 2 and pointing["error_deg_max"] < 10
    assert pointing["success_rate"] == 1.0
    assert tracking["q_policy"]["frames"] >= 5
    assert tracking["q_policy"]["mean_offset_px"] <= tracking["hold_still"]["max_offset_px"] + 1
    assert main(["evaluate", "skills", "--tracks", "-1"]) == 2


def test_sim_command_points_and_tracks(tmp_path, capsys):
    from teachbot.interfaces.cli import main

    assert main(["sim", "--seed", "0", "--task", "point at the cyan prism", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["skill"] == "point" and result["success"]
    assert result["true_error_deg"] < 10 and result["target"] == "cyan prism"
    out = tmp_path / "track"
    assert main(["sim", "--seed", "0", "--task", "track the magenta mug", "--seconds", "1",
                 "--out", str(out), "--fps", "3", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["skill"] == "track" and result["success"] and result["true_in_arm_view_at_end"]
    assert result["outcome"]["frames"] >= 5 and (out / "sim.mp4").stat().st_size > 0
    assert any("track" in p.name for p in out.glob("phase_*.png"))
    assert main(["sim", "--seed", "0", "--task", "point at the red cube", "--json"]) == 1
    assert json.loads(capsys.readouterr().out)["failure_cause"] == "not_found"
    assert main(["sim", "--task", "track the"]) == 2
    assert "cannot run" in capsys.readouterr().err
