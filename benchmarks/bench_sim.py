"""Benchmark the simulator: physics steps per second, frame render time, control
loop rates and the wall time of one whole grip, each against a raw MuJoCo
baseline in the same run (bare ``mujoco.mj_step`` loop, bare ``mujoco.Renderer``).

Run: ``.venv/bin/python benchmarks/bench_sim.py [--repeats 5]``. Prints medians
over the repeats and the ratios ours / baseline.
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import subprocess
import time

import numpy as np

from teachbot.robot.sim.gl import import_mujoco


def median_time(fn, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    mj = import_mujoco()
    from teachbot.agent.skills import default_centring_policy
    from teachbot.control.kinematics import TOP_DOWN, inverse_kinematics, nudge
    from teachbot.control.qlearning import SeedStateModel
    from teachbot.evaluation.episodes import run_episode
    from teachbot.robot.sim.scenes import random_scene, scene_mjcf
    from teachbot.robot.sim.world import SimWorld
    from teachbot.vision.segment import extract_regions

    r = args.repeats
    cpu = subprocess.run(["lscpu"], capture_output=True, text=True).stdout.splitlines()
    model_name = next((ln.split(":", 1)[1].strip() for ln in cpu if "Model name" in ln), "?")
    print(f"machine: {platform.machine()}, {model_name}, nproc={len(os.sched_getaffinity(0))}, "
          f"python {platform.python_version()}, mujoco {mj.__version__}, "
          f"MUJOCO_GL={os.environ.get('MUJOCO_GL')}")
    rows = []

    scene = random_scene(0)
    world = SimWorld(scene)
    raw_model = mj.MjModel.from_xml_string(scene_mjcf(scene))
    raw_data = mj.MjData(raw_model)

    # physics: 1000 steps of 2 ms (2 s simulated)
    n = 1000
    t_raw = median_time(lambda: [mj.mj_step(raw_model, raw_data) for _ in range(n)], r)
    t_raw_n = median_time(lambda: mj.mj_step(raw_model, raw_data, nstep=n), r)
    t_ours = median_time(lambda: world.wait(n * raw_model.opt.timestep), r)
    rows.append(("physics steps/s", n / t_ours, "raw mj_step loop", n / t_raw, t_raw / t_ours))
    rows.append(("physics steps/s", n / t_ours, "raw mj_step(nstep)", n / t_raw_n,
                 t_raw_n / t_ours))
    sim_rate = n * raw_model.opt.timestep / t_ours

    # rendering 320x240
    raw_r = mj.Renderer(raw_model, 240, 320)
    mj.mj_forward(raw_model, raw_data)

    def raw_render():
        raw_r.update_scene(raw_data, camera="scene")
        raw_r.render()

    k = 20
    for _ in range(5):  # warm up the GL context like the world's own renderer was
        raw_render()
    world.frame("scene")
    t_raw_r = median_time(lambda: [raw_render() for _ in range(k)], r) / k
    t_rgb = median_time(lambda: [world.frame("scene", depth=False) for _ in range(k)], r) / k
    t_rgbd = median_time(lambda: [world.frame("scene") for _ in range(k)], r) / k
    t_arm = median_time(lambda: [world.frame("arm") for _ in range(k)], r) / k
    rows.append(("scene frame RGB ms", t_rgb * 1e3, "raw Renderer ms", t_raw_r * 1e3,
                 t_raw_r / t_rgb))
    rows.append(("scene frame RGB+depth ms", t_rgbd * 1e3, "raw Renderer ms", t_raw_r * 1e3,
                 t_raw_r / t_rgbd))
    rows.append(("arm frame 160x120 RGB+depth ms", t_arm * 1e3, "raw Renderer 320x240 ms",
                 t_raw_r * 1e3, t_raw_r / t_arm))
    raw_r.close()

    # control loops: servo/wheel ticks, and the perception-action (Q-centring) loop
    ticks = 200
    t_tick = median_time(lambda: [world.wait(world.control_dt) for _ in range(ticks)], r) / ticks
    per_tick_raw = t_raw_n / n * world._n_sub
    rows.append(("control ticks/s (10 ms)", 1 / t_tick, "raw mj_step 5 steps/s", 1 / per_tick_raw,
                 per_tick_raw / t_tick))
    policy = default_centring_policy()
    model = SeedStateModel(threshold=0.1)
    point = np.array([0.30, 0.0, 0.12])
    world.set_joint_targets(inverse_kinematics(point, world.geometry, tool_pitch=TOP_DOWN))
    world.wait(0.5)

    def centring_iteration():
        nonlocal point
        frame = world.frame("arm")
        regions = extract_regions(frame.rgb, colour="red")
        ex = ey = 0.5
        if regions:
            ex = (regions[0].centroid[0] - frame.intrinsics.cx) / 80
            ey = (regions[0].centroid[1] - frame.intrinsics.cy) / 60
        action = policy.greedy(model((ex, ey, 0.2)))
        point = nudge(point, int(action) if int(action) < 5 else 1, step=0.001,
                      geometry=world.geometry)
        world.set_joint_targets(inverse_kinematics(point, world.geometry, tool_pitch=TOP_DOWN))

    k = 20
    t_loop = median_time(lambda: [centring_iteration() for _ in range(k)], r) / k
    rows.append(("perception-action loop Hz", 1 / t_loop, "arm frame alone Hz",
                 1 / t_arm, t_arm / t_loop))
    world.close()

    # one whole grip (seed 0: put on the table), versus bare physics + bare renders of
    # the same simulated duration and frame count
    frames = {"n": 0}
    original_frame = SimWorld.frame

    def counted_frame(self, camera, *, depth=True):
        frames["n"] += 1 + bool(depth)  # a depth image is a second render
        return original_frame(self, camera, depth=depth)

    SimWorld.frame = counted_frame
    grips = []
    for _ in range(max(1, r // 2)):
        frames["n"] = 0
        t0 = time.perf_counter()
        ep = run_episode(1)  # "put the black disc on the table": find, drive, grip, carry, place
        grips.append((time.perf_counter() - t0, ep.outcome["sim_seconds"], frames["n"]))
    SimWorld.frame = original_frame
    t_grip = statistics.median(g[0] for g in grips)
    sim_s, n_renders = grips[0][1], grips[0][2]
    steps = int(sim_s / raw_model.opt.timestep)
    t_phys = median_time(lambda: mj.mj_step(raw_model, raw_data, nstep=steps), 1)
    base = t_phys + n_renders * t_raw_r
    rows.append((f"whole task s (seed 1, {sim_s:.1f} s sim)", t_grip,
                 f"raw physics + {n_renders} raw renders s", base, base / t_grip))

    print(f"{'measure':38s} {'ours':>10s}   {'baseline':32s} {'value':>10s} {'base/ours':>9s}")
    for name, ours, bname, bval, ratio in rows:
        print(f"{name:38s} {ours:10.2f}   {bname:32s} {bval:10.2f} {ratio:9.2f}")
    print(f"simulated seconds per wall second (physics only, ours): {sim_rate:.0f}")


if __name__ == "__main__":
    main()
