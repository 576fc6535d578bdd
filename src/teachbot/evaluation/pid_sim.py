"""``evaluate pid --sim``: unit steps of each arm joint in MuJoCo under the PID servo
loop (both forms), beside the sampled-plant figure of the same gains."""

from __future__ import annotations

from typing import Any

import numpy as np

from teachbot.control.servo import servo_plant, step_metrics
from teachbot.control.tuning import simulate_step

#: The arm pose each joint is stepped from (+1 rad).
STEP_POSE = {"yaw": 0.0, "shoulder": 0.8, "elbow": -1.0, "wrist": -0.5, "roll": 0.0}


def sim_step_rows(curves: dict[str, tuple[np.ndarray, np.ndarray]]) -> list[dict[str, Any]]:
    """One row per servo form for the sampled plant (``simulate_step``), then one per
    joint stepped in MuJoCo; the elbow's curves are added to ``curves`` for the plot.

    Parameters
    ----------
    curves : dict
        Label -> (t, y) of the plot; updated in place.

    Returns
    -------
    list of dict
        ``joint``, ``form``, gains, step metrics and ``max_gap_to_sampled_plant``.
    """
    from teachbot.control.servo_loop import ServoLoopConfig

    rows = []
    for form in ("positional", "incremental"):
        config = ServoLoopConfig.tuned(form)
        t_ref, y_ref, _ = simulate_step((config.kp, config.ki, config.kd), servo_plant(),
                                        dt=config.dt, duration=1.0,
                                        output_limits=(-config.u_limit, config.u_limit),
                                        form=form)
        reference = step_metrics(t_ref, y_ref)
        rows.append({"joint": "sampled plant (evaluate pid figure)", "form": form,
                     "kp": config.kp, "ki": config.ki, "kd": config.kd,
                     **reference.as_dict(), "max_gap_to_sampled_plant": 0.0})
        for joint in STEP_POSE:
            t_a, q_a = _joint_step(config, joint)
            row = {"joint": joint, "form": form, "kp": config.kp, "ki": config.ki,
                   "kd": config.kd, **step_metrics(t_a, q_a).as_dict(),
                   "max_gap_to_sampled_plant": float(np.abs(q_a - y_ref[: q_a.size]).max())}
            rows.append(row)
            if joint == "elbow":
                curves[f"tuned in MuJoCo ({form}), elbow"] = (t_a, q_a)
    return rows


def _joint_step(config: Any, joint: str) -> tuple[np.ndarray, np.ndarray]:
    """``joint``'s response to a +1 rad target step over 1000 simulator steps."""
    from teachbot.robot.sim.world import ServoParams, SimWorld

    with SimWorld(scene_size=(32, 24), arm_size=(32, 24),
                  servo=ServoParams(loop=config)) as w:
        w.set_arm_pose(STEP_POSE)
        q0 = w.joint_states().positions[joint]
        w.set_joint_targets({joint: q0 + 1.0})
        t, q = [0.0], [0.0]
        for _ in range(1000):
            w.step(1)
            t.append(len(t) * w.timestep)
            q.append(w.joint_states().positions[joint] - q0)
    return np.array(t), np.array(q)
