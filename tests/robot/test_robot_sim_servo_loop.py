"""The seed's PID servo loop drives the simulated joints (issue 10 §2).

A joint's unit step in MuJoCo (mode "pid", 1 ms physics, motor actuators) is
compared with the figure ``teachbot evaluate pid`` gives for the same gains:
:func:`teachbot.control.tuning.simulate_step` on the sampled plant
400/(s^2+50s). Stated tolerance: rise time within 10 %, overshoot within 1
percentage point, 2 % settling within 15 ms (the settling time jumps when the
overshoot sits at the 2 % band edge, as it does here), and the whole trace
within 2 % of the step. Measured (``teachbot evaluate pid --sim``): rise within
2 %, overshoot 0.1-0.2 pp (positional) and 0.7-0.8 pp (incremental) above the
figure, traces within 1.5 %; the links' own inertia (1-3 % of the armature)
is the plant mismatch.
"""

from __future__ import annotations

import numpy as np
import pytest

from teachbot.control.servo import servo_plant, step_metrics
from teachbot.control.servo_loop import ServoLoopConfig
from teachbot.control.tuning import simulate_step
from teachbot.robot.sim.world import ServoParams, SimWorld

POSE = {"yaw": 0.0, "shoulder": 0.8, "elbow": -1.0, "wrist": -0.5, "roll": 0.0}


def _unit_step(joint: str, config: ServoLoopConfig, seconds: float = 0.4):
    with SimWorld(scene_size=(32, 24), arm_size=(32, 24), servo=ServoParams(loop=config)) as w:
        assert w.mode == "pid" and w.timestep == pytest.approx(0.001)
        w.set_arm_pose(POSE)
        q0 = w.joint_states().positions[joint]
        w.set_joint_targets({joint: q0 + 1.0})
        t0, times, values = w.time, [0.0], [0.0]
        for _ in range(round(seconds / w.timestep)):
            w.step(1)
            times.append(w.time - t0)
            values.append(w.joint_states().positions[joint] - q0)
    return np.array(times), np.array(values)


@pytest.mark.parametrize("joint", ["shoulder", "elbow", "roll"])
def test_joint_step_in_mujoco_matches_the_evaluate_pid_figure(joint):
    config = ServoLoopConfig()
    t, q = _unit_step(joint, config)
    _, y, _ = simulate_step((config.kp, config.ki, config.kd), servo_plant(), dt=config.dt,
                            duration=t[-1], output_limits=(-config.u_limit, config.u_limit))
    sim, ref = step_metrics(t, q), step_metrics(t, y[: t.size])
    assert sim.rise_time == pytest.approx(ref.rise_time, rel=0.10)
    assert sim.overshoot == pytest.approx(ref.overshoot, abs=1.0)
    assert sim.settling_time == pytest.approx(ref.settling_time, abs=0.015)
    assert np.max(np.abs(q - y[: t.size])) < 0.02


@pytest.mark.parametrize("joint", ["shoulder", "elbow"])
def test_incremental_form_with_its_own_tuned_gains_matches_its_figure_too(joint):
    config = ServoLoopConfig.tuned("incremental")
    t, q = _unit_step(joint, config)
    _, y, _ = simulate_step((config.kp, config.ki, config.kd), servo_plant(), dt=config.dt,
                            duration=t[-1], output_limits=(-config.u_limit, config.u_limit),
                            form="incremental")
    sim, ref = step_metrics(t, q), step_metrics(t, y[: t.size])
    assert sim.rise_time == pytest.approx(ref.rise_time, rel=0.10)
    assert sim.overshoot == pytest.approx(ref.overshoot, abs=1.0)
    assert sim.settling_time == pytest.approx(ref.settling_time, abs=0.015)
    assert np.max(np.abs(q - y[: t.size])) < 0.02


def test_the_positional_gains_in_the_incremental_form_are_slow():
    # eq. 10 under |u| <= 10 loses the clamped part of each P increment
    t, q = _unit_step("elbow", ServoLoopConfig(form="incremental"), seconds=1.0)
    m = step_metrics(t, q)
    assert q[-1] == pytest.approx(1.0, abs=0.05) and m.rise_time > 0.1


def test_pid_mode_holds_targets_and_the_stow_pose_and_reports_targets():
    with SimWorld(scene_size=(32, 24), arm_size=(32, 24)) as w:
        w.set_joint_targets({"shoulder": 1.2, "elbow": -3.5})  # elbow clamped to its limit
        w.wait(0.3)
        q = w.joint_states().positions
        # within 2 % of the 0.7 rad step; the integral's slow tail is about 2 mrad here
        assert q["shoulder"] == pytest.approx(1.2, abs=0.014)
        low = w.geometry.limit("elbow")[0]
        assert w.joint_targets()["elbow"] == pytest.approx(low)
        assert q["elbow"] == pytest.approx(low, abs=0.02)
        assert np.all(np.abs(w.servo_loop.output) <= w.servo.loop.u_limit)
        w.wait(1.0)
        assert w.joint_states().positions["shoulder"] == pytest.approx(1.2, abs=1e-3)


def test_bad_servo_settings_are_refused_with_a_clear_error():
    with pytest.raises(ValueError, match="form"):
        ServoLoopConfig(form="velocity")
    with pytest.raises(ValueError, match="timestep"):
        SimWorld(servo=ServoParams(loop=ServoLoopConfig(dt=0.01)))


def test_sim_settings_choose_the_drive_and_the_pid_form():
    from dataclasses import replace

    from teachbot.config import SimSettings
    from teachbot.robot.sim.world import sim_options

    options = sim_options(replace(SimSettings(), servo="pd", pid_form="incremental",
                                  width=64, height=48))
    assert options["mode"] == "pd" and options["scene_size"] == (64, 48)
    assert options["servo"].loop.form == "incremental"
    with SimWorld(**{**options, "mode": "pid", "arm_size": (32, 24)}) as w:
        assert w.servo_loop is not None and w.servo_loop.config.form == "incremental"
