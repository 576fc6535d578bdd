"""The Controller with an image-backed perception port (real vision pipeline)."""

from __future__ import annotations

import math

import cv2
import numpy as np
import pytest

from teachbot.agent.controller import Controller, RegionPerception, seen_objects_from_regions
from teachbot.dialogue.ports import ScriptedScene


def _scene_image() -> np.ndarray:
    rgb = np.full((240, 320, 3), 235, np.uint8)
    cv2.circle(rgb, (70, 120), 35, (220, 20, 20), -1)  # red disc on the left (RGB)
    cv2.rectangle(rgb, (210, 85), (280, 155), (20, 40, 220), -1)  # blue square on the right
    return rgb


@pytest.fixture
def image_path(tmp_path):
    path = tmp_path / "scene.png"
    cv2.imwrite(str(path), cv2.cvtColor(_scene_image(), cv2.COLOR_RGB2BGR))
    return path


def test_region_perception_sees_colours_shapes_and_positions():
    image = _scene_image()
    perception = RegionPerception(lambda: image, static=True)
    objects = sorted(perception.visible_objects(), key=lambda o: o.position[0])
    assert [o.colour for o in objects] == ["red", "blue"]
    assert objects[0].position[0] < 0.4 < 0.6 < objects[1].position[0]
    assert objects[0].shape in ("circle", None) and objects[1].shape in (
        "square",
        "rectangle",
        None,
    )
    assert perception.visible_objects() == objects or len(perception.visible_objects()) == 2


def test_seen_objects_from_regions_rejects_bad_frame_shape():
    with pytest.raises(ValueError, match="frame_shape"):
        seen_objects_from_regions([], (0, 10))


def test_controller_on_an_image_describes_finds_and_learns(image_path):
    with Controller.open("sqlite://", scene=str(image_path)) as controller:
        turn = controller.respond("describe the scene")
        assert "red" in turn.reply and "blue" in turn.reply
        turn = controller.respond("find the red object")
        assert "on the left" in turn.reply
        turn = controller.respond("what is this red circle?")
        assert turn.state == "learn_type"
        turn = controller.respond("a ball")
        if turn.state == "learn_shape":  # no trained shape model on this machine
            turn = controller.respond("round")
        assert turn.state == "idle"
        turn = controller.respond("bring the red ball")
        assert not turn.action["ok"] and "cannot" in turn.reply  # a still image has no arm
        assert controller.store.objects(type="ball")


def test_controller_demo_scene_and_errors(tmp_path):
    with Controller.open(f"sqlite:///{tmp_path}/m.db", scene="demo", language="ar") as controller:
        assert isinstance(controller.perception, ScriptedScene)
        turn = controller.respond("🙂")
        assert turn.language == "ar"
        turn = controller.respond("bring the red circle")
        assert turn.action["ok"] and turn.action["imagined"]  # nothing physical moved
    with pytest.raises(ValueError, match="scene"):
        Controller.open("sqlite://", scene=str(tmp_path / "missing.png"))


def test_image_scene_learns_appearance_and_keeps_it_after_restart(image_path, tmp_path):
    from teachbot.agent.appearance import CameraAppearance

    url = f"sqlite:///{tmp_path}/img.db"
    with Controller.open(url, scene=str(image_path)) as controller:
        assert isinstance(controller.appearance, CameraAppearance)
        assert controller.respond("this is a red ball").state == "teach_confirm"
        assert controller.respond("yes").learned
        assert controller.respond("this is a blue box").state == "teach_confirm"
        assert controller.respond("yes").learned
        assert controller.appearance.ensemble.classes_.tolist() == ["ball", "box"]
    assert (tmp_path / "img.db.appearance.npz").is_file()
    with Controller.open(url, scene=str(image_path)) as controller:
        assert controller.appearance.ensemble.classes_.tolist() == ["ball", "box"]
        turn = controller.respond("what is this red object?")
        assert "ball" in turn.reply and turn.state == "classify_confirm"
        turn = controller.respond("find the box")
        assert "on the right" in turn.reply


def test_sim_scene_is_seen_and_fetched_through_the_skill():
    from teachbot.agent.controller import SimMotion

    with Controller.open("sqlite://", scene="sim") as controller:
        objects = controller.perception.visible_objects()
        assert objects and all(o.colour for o in objects)
        assert "I see" in controller.respond("describe the scene").reply
        assert isinstance(controller.motion, SimMotion)
        turn = controller.respond("bring the blue object")
        outcome = controller.motion.outcomes[-1]
        assert outcome["task"] == "bring the blue mug"  # the kind the head camera saw
        assert turn.reply.startswith("Here is") == outcome["success"]


def test_a_damaged_appearance_file_does_not_stop_the_chat(image_path, tmp_path):
    url = f"sqlite:///{tmp_path}/bad.db"
    (tmp_path / "bad.db.appearance.npz").write_bytes(b"not an npz")
    with Controller.open(url, scene=str(image_path)) as controller:
        assert controller.appearance.load_error
        controller.respond("this is a red ball")
        assert controller.respond("yes").learned
    assert (tmp_path / "bad.db.appearance.npz").read_bytes() == b"not an npz"  # kept as it was


def test_sim_settings_reach_the_chat_scene_and_truth_reports_what_moved():
    from teachbot.config import load_settings
    from teachbot.robot.sim.scenes import random_scene

    settings = load_settings(environ={"TEACHBOT_SIM_WIDTH": "160", "TEACHBOT_SIM_HEIGHT": "120",
                                      "TEACHBOT_GRIP_LIFT": "0.15"})
    with Controller.open("sqlite://", scene="sim", seed=3, settings=settings) as controller:
        world = controller.motion.world
        assert world.intrinsics("scene").width == 160  # TEACHBOT_SIM_WIDTH has effect
        assert [o.name for o in world.scene.objects] == [o.name for o in random_scene(3).objects]
        assert controller.motion.params.grip.lift == 0.15
        truth = controller.truth()
        assert truth["held"] is None and truth["moved"] == {}
        assert set(truth["objects"]) == {o.name for o in world.scene.objects}
    with Controller.open("sqlite://", scene="demo") as controller:
        assert controller.truth() is None


def test_sim_motion_results_carry_real_causes_and_the_robot_goes_home():
    from teachbot.agent.controller import SimMotion
    from teachbot.dialogue.ports import SeenObject
    from teachbot.robot.sim.scenes import Scene, make_object
    from teachbot.robot.sim.world import SimWorld
    from teachbot.types import BaseMotion

    can = make_object("can", "red", (0.5, 0.1))
    with SimWorld(Scene(objects=[can]), scene_size=(160, 120)) as world:
        motion = SimMotion(world)
        result = motion.put("table")
        assert not result and result.cause == "not_holding"
        result = motion.grip(SeenObject("r0", "red", "circle", kind="cube"))
        assert not result.ok and result.cause == "wrong_kind" and result.target == "r0"
        assert motion.outcomes[-1]["alternatives"] == ["red can"]
        x, y, yaw = world.base_pose()
        assert abs(x) < 0.02 and abs(y) < 0.02  # back home, facing the table again
        assert abs(math.remainder(yaw, 2 * math.pi)) < 0.03
        turned = motion.drive(BaseMotion("left", 30.0))
        assert turned.ok and turned.name == "drive"
        assert math.remainder(world.base_pose()[2], 2 * math.pi) == pytest.approx(
            math.radians(30), abs=math.radians(3))
        assert motion.drive(BaseMotion("up", None)).cause == "bad_motion"


def test_teachbot_sim_width_reaches_chat_scene_sim(tmp_path, capsys, monkeypatch):
    """``TEACHBOT_SIM_WIDTH`` once had no effect on ``chat --scene sim``."""
    from teachbot.agent import controller as controller_module
    from teachbot.interfaces.cli import main

    widths = []
    real_open = controller_module.Controller.open.__func__

    def watch(cls, *args, **kwargs):
        controller = real_open(cls, *args, **kwargs)
        widths.append(controller.motion.world.intrinsics("scene").width)
        return controller

    monkeypatch.setattr(controller_module.Controller, "open", classmethod(watch))
    monkeypatch.setenv("TEACHBOT_SIM_WIDTH", "160")
    monkeypatch.setenv("TEACHBOT_SIM_HEIGHT", "120")
    script = tmp_path / "talk.txt"
    script.write_text("describe the scene\n", encoding="utf-8")
    assert main(["chat", "--scene", "sim", "--script", str(script), "--db", "sqlite://"]) == 0
    assert widths == [160]
    capsys.readouterr()


def test_what_the_robot_holds_is_carried_straight_to_the_place():
    from teachbot.agent.controller import SimMotion
    from teachbot.dialogue.ports import SeenObject
    from teachbot.robot.sim.scenes import Scene, make_object
    from teachbot.robot.sim.world import SimWorld

    cube = make_object("cube", "green", (0.5, -0.05), size=(0.04, 0.04, 0.04))
    with SimWorld(Scene(objects=[cube]), scene_size=(160, 120)) as world:
        motion = SimMotion(world)
        held = SeenObject("r0", "green", "square", kind="cube")
        assert motion.grip(held).ok and world.truth.judge("green_cube")[0]
        result = motion.put("tray")
        assert result.ok and result.target == "tray", motion.outcomes[-1]
        assert [p for p, _ in motion.outcomes[-1]["phases"]][:3] == ["hold", "carry", "place"]
        assert world.truth.judge("green_cube", place="tray")[0]
        assert motion.holding is None


def test_the_taught_tracking_table_in_the_memory_drives_tracking(tmp_path):
    """A Q-table a person taught (train-tracking --memory, the demo) is what track uses."""
    from teachbot.agent.controller import TRACKING_POLICY, SimMotion, stored_policy
    from teachbot.knowledge.store import KnowledgeStore

    class StillWorld:  # only what SimMotion's constructor asks of a world
        def base_pose(self):
            return (0.0, 0.0, 0.0)

    with KnowledgeStore(f"sqlite:///{tmp_path}/m.db") as store:
        motion = SimMotion(StillWorld(), taught_policy=lambda: stored_policy(store,
                                                                             TRACKING_POLICY))
        default = motion._track_policy()
        taught = [[0.0] * 5 for _ in range(5)]
        for state, action in enumerate([3, 2, 1, 4, 5]):  # a camera mounted otherwise
            taught[state][action - 1] = 1.0
        store.save_policy(TRACKING_POLICY, taught, {"alpha": 0.5, "taught_by": "test"})
        used = motion._track_policy()
        assert used.to_table() == taught and default.to_table() != taught
        store.save_policy(TRACKING_POLICY, [[1.0, 2.0]], {})  # not the seed's 5 x 5
        assert stored_policy(store, TRACKING_POLICY) is None
        assert motion._track_policy().to_table() == default.to_table()
