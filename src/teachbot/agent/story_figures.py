"""Figures of the demo report: interactive Q-learning (seed 000 §2D) guided by a
person's words in the simulator, and the servo's PID step response (seed 001)
on the model and on a simulated joint."""

from __future__ import annotations

from typing import Any

import numpy as np

from teachbot.config import Settings


def guided_learning(*, budget: int | None, seed: int, language: str = "en",
                    max_episodes: int | None = None, quick: bool = False) -> dict:
    """Seed 000's interactive Q-learning in the simulator: the arm camera centres an
    object while a scripted person says where to move and "good" / "bad"
    (:func:`teachbot.robot.sim.guided.train_guided`), until the greedy policy is
    optimal for the camera as mounted. An empty dict when that part is missing."""
    try:
        from teachbot.robot.sim.guided import GuidedSimConfig, train_guided
    except ImportError:
        return {}
    # The simulator's own guided-learning set-up (its episode cap unless given).
    options: dict[str, Any] = {"budget": budget, "language": language}
    if max_episodes is not None:
        options["max_episodes"] = max_episodes
    if quick:
        options["max_steps"] = 20
    run = train_guided(GuidedSimConfig(**options), seed)
    history = list(getattr(run, "history", []))
    optimal = [bool(h["optimal"]) for h in history]
    return {"reward": [round(float(h["reward"]), 3) for h in history], "optimal": optimal,
            "guided_steps": int(run.guidance), "steps": int(run.steps),
            "first_optimal_episode": run.episodes if run.optimal else None,
            "words": list(run.words), "learner": run.learner}


def qlearning_curve(*, episodes: int = 60, seed: int = 0) -> dict:
    """Reward per episode of the seed's interactive Q-learning, with and without a
    (simulated) teacher's guidance, on the tracking environment."""
    from teachbot.control.qlearning import (
        QLearner,
        SeedStateModel,
        SimulatedTeacher,
        greedy_is_optimal,
        run_episode,
    )
    from teachbot.control.tracking_env import TrackingEnv

    out: dict[str, Any] = {"episodes": episodes, "source": "control.tracking_env (abstract)"}
    for name, guided in (("guided", True), ("unguided", False)):
        env, model = TrackingEnv(threshold=0.1), SeedStateModel(threshold=0.1)
        learner = QLearner(seed=seed)
        teacher = SimulatedTeacher(threshold=0.1, budget=200, seed=seed) if guided else None
        rewards, optimal = [], []
        for k in range(1, episodes + 1):
            log = run_episode(env, learner, model, teacher=teacher, seed=seed * 100_003 + k)
            rewards.append(round(log.total_reward, 3))
            optimal.append(bool(greedy_is_optimal(learner, model)))
        first = optimal.index(True) + 1 if True in optimal else None
        out[name] = {"reward": rewards, "optimal": optimal, "first_optimal_episode": first}
    return out


def servo_gains(plant: Any, dt: float) -> tuple[tuple[float, float, float], str]:
    """The project's tuned servo gains: the stored ones of the joint servo loop when
    it exists, else a short run of the tuner."""
    try:
        from teachbot.control.servo_loop import TUNED_SERVO_GAINS

        return tuple(TUNED_SERVO_GAINS), "control.servo_loop.TUNED_SERVO_GAINS"
    except ImportError:
        from teachbot.control.tuning import tune_pid

        return tune_pid(plant, dt=dt, maxiter=15).gains, "control.tuning.tune_pid"


def sim_joint_step(settings: Settings, *, joint: str = "yaw", step: float = 0.1,
                   duration: float = 0.3) -> dict | None:
    """Step response of one simulated arm joint under the servo loop the
    simulator runs (physics rate), normalised to a unit step; None if the
    simulator cannot start here."""
    from teachbot.robot.sim.world import SimWorld

    try:
        world = SimWorld(gl_backend=settings.sim.gl_backend or None)
    except Exception:  # MuJoCo / GL start-up errors come in many types
        return None
    with world:
        q0 = world.joint_states().positions[joint]
        world.set_joint_targets({joint: q0 - step})
        dt = float(world.model.opt.timestep)
        t, y = [0.0], [0.0]
        for k in range(1, round(duration / dt) + 1):
            world.step(1)
            t.append(round(k * dt, 5))
            y.append(round((q0 - world.joint_states().positions[joint]) / step, 4))
        return {"t": t[::2], "y": y[::2], "mode": getattr(world, "mode", "?"), "joint": joint}


def pid_step(settings: Settings | None = None, *, dt: float = 0.001, duration: float = 0.3
             ) -> dict:
    """Unit step of the servo plant 400/(s^2+50s) under the tuned PID and the seed's
    gains (sampled loop), and of a simulated joint when the simulator runs."""
    from teachbot.control.servo import servo_plant, step_metrics
    from teachbot.control.tuning import simulate_step

    plant = servo_plant()
    gains, source = servo_gains(plant, dt)
    limits = (-10.0, 10.0)
    t, y, _ = simulate_step(gains, plant, dt=dt, duration=duration, output_limits=limits)
    seed_gains = (5.8, 0.041, 4.98)
    _, ys, _ = simulate_step(seed_gains, plant, dt=dt, duration=duration, output_limits=limits)
    keep = slice(None, None, 2)
    metrics = step_metrics(t, y, final_value=1.0).as_dict()
    out = {"dt": dt, "tuned_gains": [round(g, 4) for g in gains], "gains_from": source,
           "tuned_metrics": {k: round(float(v), 4) for k, v in metrics.items()},
           "t": t[keep].round(4).tolist(), "tuned": y[keep].round(4).tolist(),
           "seed_gains": list(seed_gains), "seed": ys[keep].round(4).tolist(), "extra": {}}
    step = 0.1
    joint = sim_joint_step(settings or Settings(), step=step)
    if joint is not None:
        label = f"MuJoCo {joint['joint']} joint, {step:g} rad step (mode {joint['mode']})"
        out["extra"][label] = {"t": joint["t"], "y": joint["y"]}
        # The same step size on the model: |u| <= 10 saturates a unit step far more.
        scaled = (limits[0] / step, limits[1] / step)
        tm, ym, _ = simulate_step(gains, plant, dt=dt, duration=duration, output_limits=scaled)
        out["extra"][f"model, tuned gains, {step:g} rad step"] = {
            "t": tm[keep].round(4).tolist(), "y": ym[keep].round(4).tolist()}
        n = min(len(joint["y"]), len(ym[keep]))
        out["sim_vs_model_max_error"] = round(float(np.max(np.abs(
            np.asarray(joint["y"][:n]) - ym[keep][:n]))), 4)
    return out
