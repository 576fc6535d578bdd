"""Controller.body: direct base, arm and gripper motion for remote controls,
on the imagined body and on the simulator (ground truth: the simulated pose)."""

from __future__ import annotations

import math

import pytest

from teachbot.agent.controller import Controller


def test_imagined_body_moves_and_refuses_what_it_cannot_do():
    with Controller.open("sqlite://", scene="demo") as c:
        body = c.body
        assert body.imagined
        result = body.set_velocity(0.0, 0.5)
        assert result.ok and result.imagined and result.name == "drive"
        body.advance(1.0)
        assert math.isclose(body.pose()["base_pose"][2], 0.5, abs_tol=1e-3)
        assert body.halt().name == "stop"
        body.advance(1.0)
        assert math.isclose(body.pose()["base_pose"][2], 0.5, abs_tol=1e-3)  # halted
        assert body.set_arm({"shoulder": 0.3}).ok
        assert body.pose()["joints"]["shoulder"] == 0.3
        assert body.grip().ok and body.pose()["gripper_opening"] == 0.0
        assert body.release().ok and body.pose()["gripper_opening"] == 1.0
        for bad, message in (((0.9, 0.0), "linear must be"), ((0.0, float("nan")), "angular")):
            with pytest.raises(ValueError, match=message):
                body.set_velocity(*bad)
        with pytest.raises(ValueError, match="known: yaw, shoulder"):
            body.set_arm({"knee": 0.1})
        with pytest.raises(ValueError, match="finite radians"):
            body.set_arm({"elbow": 99.0})


def test_sim_body_drives_the_simulated_base_and_halts_it():
    with Controller.open("sqlite://", scene="sim", seed=0) as c:
        body = c.body
        start = c.world.base_pose()
        assert not body.set_velocity(0.0, 1.0).imagined
        body.advance(0.5)
        turned = c.world.base_pose()
        assert turned[2] - start[2] > 0.2  # it turned left
        body.halt()
        body.advance(0.5)
        assert abs(c.world.base_pose()[2] - turned[2]) < 0.05
        shoulder = body.pose()["joints"]["shoulder"]
        body.set_arm({"shoulder": shoulder + 0.3})
        assert body.pose()["joints"]["shoulder"] > shoulder + 0.2
