"""Control benchmarks: PID update rate against simple-pid, in the same run;
the joint servo loop's cost inside MuJoCo against MuJoCo's native PD servo.

Each figure is the median of repeated runs of ``N`` updates on a closed servo
loop-like input sequence (no plant, so only the controller is timed).
Run: ``.venv/bin/python benchmarks/bench_control.py``.
"""

from __future__ import annotations

import statistics
import time

import numpy as np
from simple_pid import PID

from teachbot.control.pid import IncrementalPID, PositionalPID
from teachbot.control.servo import servo_plant, simulate_loop
from teachbot.control.servo_loop import JointServoLoop
from teachbot.control.tracking_env import TrackingEnv

N_UPDATES = 20_000
REPEATS = 7
DT = 0.001
GAINS = (5.8, 41.0, 0.00498)


def _median_rate(make_update, measurements) -> float:
    rates = []
    for _ in range(REPEATS):
        update = make_update()
        start = time.perf_counter()
        for y in measurements:
            update(y)
        rates.append(len(measurements) / (time.perf_counter() - start))
    return statistics.median(rates)


def main() -> None:
    rng = np.random.default_rng(0)
    measurements = [float(v) for v in np.cumsum(rng.normal(0, 0.01, N_UPDATES))]
    limits = (-10.0, 10.0)

    def ours_positional():
        pid = PositionalPID(*GAINS, dt=DT, output_limits=limits)
        return lambda y: pid.update(1.0, y)

    def ours_incremental():
        pid = IncrementalPID(*GAINS, dt=DT, output_limits=limits)
        return lambda y: pid.update(1.0, y)

    def simple():
        pid = PID(*GAINS, setpoint=1.0, sample_time=None, output_limits=limits)
        return lambda y: pid(y, dt=DT)

    rates = {
        "simple-pid 2.0.1 PID(y, dt=...)  [baseline]": _median_rate(simple, measurements),
        "teachbot PositionalPID.update": _median_rate(ours_positional, measurements),
        "teachbot IncrementalPID.update": _median_rate(ours_incremental, measurements),
    }
    base = rates["simple-pid 2.0.1 PID(y, dt=...)  [baseline]"]
    print(f"PID updates per second (median of {REPEATS} x {N_UPDATES} updates)")
    for name, rate in rates.items():
        print(f"  {name:46} {rate / 1e3:8.1f} k/s   ratio to simple-pid {rate / base:5.2f}")

    # Whole sampled servo loop (controller + ZOH plant state update), 1 ms samples.
    loop_rates = []
    for _ in range(REPEATS):
        start = time.perf_counter()
        simulate_loop(PositionalPID(*GAINS, dt=DT), servo_plant(), n_steps=5000)
        loop_rates.append(5000 / (time.perf_counter() - start))
    loop_rate = statistics.median(loop_rates) / 1e3
    print(f"  servo loop (PositionalPID + ZOH plant)         {loop_rate:8.1f} k steps/s")

    env = TrackingEnv()
    env_rates = []
    for _ in range(REPEATS):
        env.reset(seed=0)
        start = time.perf_counter()
        for k in range(5000):
            _, _, terminated, truncated, _ = env.step(1 + k % 4)
            if terminated or truncated:
                env.reset()
        env_rates.append(5000 / (time.perf_counter() - start))
    env_rate = statistics.median(env_rates) / 1e3
    print(f"  TrackingEnv.step                               {env_rate:8.1f} k steps/s")

    # The five-joint servo loop alone (one 1 kHz sample of all joints).
    loop = JointServoLoop(("yaw", "shoulder", "elbow", "wrist", "roll"))
    loop.setpoints[:] = 0.5
    y = np.zeros(5)
    tick_rates = []
    for _ in range(REPEATS):
        start = time.perf_counter()
        for _ in range(5000):
            loop.update(y)
        tick_rates.append(5000 / (time.perf_counter() - start))
    tick = statistics.median(tick_rates)
    print(f"  JointServoLoop.update (5 joints)               {tick / 1e3:8.1f} k samples/s "
          f"({1e6 / tick:.1f} us per 1 ms sample)")
    _sim_rates()


def _sim_rates() -> None:
    """Simulated seconds per wall second, arm moving, PID loop vs native PD (same model)."""
    try:
        from teachbot.robot.sim.world import SimWorld
    except Exception as exc:  # MuJoCo missing: the pure figures above still stand
        print(f"  (MuJoCo not available: {exc})")
        return
    rates = {}
    for mode in ("pid", "pd"):
        runs = []
        for _ in range(3):
            with SimWorld(mode=mode, scene_size=(32, 24), arm_size=(32, 24)) as world:
                world.set_joint_targets({"yaw": 0.0, "shoulder": 1.0, "elbow": -1.2})
                start = time.perf_counter()
                world.wait(1.0)
                runs.append(1.0 / (time.perf_counter() - start))
        rates[mode] = statistics.median(runs)
    print(f"  SimWorld.wait, mode pid (PID loop at 1 kHz)    {rates['pid']:8.1f} x real time")
    print(f"  SimWorld.wait, mode pd (MuJoCo native PD)      {rates['pd']:8.1f} x real time "
          f"[baseline]; pid/pd {rates['pid'] / rates['pd']:.2f}")


if __name__ == "__main__":
    main()
