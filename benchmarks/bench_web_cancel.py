"""Stopping a running skill through the Controller's cancel token, and the cost of
Controller.view, measured in the MuJoCo simulator.

Each trial opens the scene of a seed, starts "bring the <colour> one" for an
object in view, and cancels from another thread after a random delay. Ground
truth from a world listener behind the Controller's own: the control ticks that
ran after the token was set, the simulated and wall time from cancel() until
the turn returned, and how far the base and arm moved after the cancel.

    python benchmarks/bench_web_cancel.py --seeds 0 --trials 5        # tuned seed
    python benchmarks/bench_web_cancel.py --seeds 1 2 3 --trials 4    # held-out seeds
"""

from __future__ import annotations

import argparse
import os
import random
import statistics
import threading
import time

import numpy as np

os.environ.setdefault("MUJOCO_GL", "osmesa")
os.environ.setdefault("PYOPENGL_PLATFORM", "osmesa")


def _pose(world) -> np.ndarray:
    q = world.joint_states().positions
    return np.array([*world.base_pose(), *(q[k] for k in sorted(q) if not k.startswith("finger"))])


def trial(seed: int, delay: float) -> dict:
    from teachbot.agent.controller import Controller

    with Controller.open("sqlite://", scene="sim", seed=seed) as c:
        world = c.world
        rows: list[tuple[bool, float, np.ndarray]] = []
        world.listeners.append(lambda w: rows.append((c.cancel_token.is_set(), w.time, _pose(w))))
        colour = next(o.colour for o in c.view("head").objects if o.colour)
        marks: dict[str, float] = {}

        def stopper() -> None:
            time.sleep(delay)
            marks["pose"] = len(rows)
            marks["at"] = time.perf_counter()
            c.cancel("bench")

        thread = threading.Thread(target=stopper)
        thread.start()
        turn = c.respond(f"bring the {colour} one")
        returned = time.perf_counter()
        thread.join()
        cause = (turn.action or {}).get("cause")
        after = [r for r in rows if r[0]]
        base = rows[marks["pose"] - 1][2] if marks["pose"] else _pose(world)
        drift = float(np.max(np.abs(np.array([r[2] for r in after]) - base))) if after else 0.0
        stopped = _pose(world)
        world.wait(1.0)  # does the robot hold still afterwards (1 s simulated)?
        hold = float(np.max(np.abs(_pose(world) - stopped)))
        return {"seed": seed, "delay": delay, "cause": cause, "ok": (turn.action or {}).get("ok"),
                "ticks_after": len(after), "wall_to_return": returned - marks["at"],
                "drift_after": drift, "hold_1s": hold}


def view_costs(seed: int, n: int = 10) -> dict[str, float]:
    from teachbot.agent.controller import Controller

    out = {}
    with Controller.open("sqlite://", scene="demo") as c:
        out["demo head"] = _median(lambda: c.view("head"), n)
    with Controller.open("sqlite://", scene="sim", seed=seed) as c:
        out["sim head frame only"] = _median(lambda: c.view("head", perceive=False), n)
        for cam in ("head", "arm"):
            def look(cam=cam):
                c.world.wait(0.01)  # a new instant: no cached perception
                c.view(cam)
            out[f"sim {cam} + perception"] = _median(look, n)
        out["sim head drawn"] = _median(lambda: c.view("head").drawn(), n)
    return out


def _median(fn, n: int) -> float:
    times = []
    for _ in range(n):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times) * 1000


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, nargs="+", default=[0])
    ap.add_argument("--trials", type=int, default=3, help="trials per seed")
    ap.add_argument("--views", action="store_true", help="also time Controller.view")
    args = ap.parse_args()
    rng = random.Random(7)
    results = []
    for seed in args.seeds:
        for _ in range(args.trials):
            r = trial(seed, rng.uniform(0.3, 2.5))
            results.append(r)
            print(f"seed {r['seed']} cancel at {r['delay']:.2f} s: cause {r['cause']}, "
                  f"{r['ticks_after']} ticks after, returned {r['wall_to_return'] * 1000:.1f} ms "
                  f"later, drift {r['drift_after']:.5f}, then {r['hold_1s']:.5f} in 1 s")
    cancelled = [r for r in results if r["cause"] == "cancelled"]
    print(f"\n{len(cancelled)}/{len(results)} cancelled (the others had ended before the cancel)")
    if cancelled:
        wall = [r["wall_to_return"] * 1000 for r in cancelled]
        print(f"ticks after cancel: max {max(r['ticks_after'] for r in cancelled)}; "
              f"turn returned after cancel: median {statistics.median(wall):.1f} ms, "
              f"max {max(wall):.1f} ms; drift after cancel max "
              f"{max(r['drift_after'] for r in cancelled):.5f}; held still for 1 s: max "
              f"{max(r['hold_1s'] for r in cancelled):.5f} (m / rad)")
    if args.views:
        for name, ms in view_costs(args.seeds[0]).items():
            print(f"view {name}: {ms:.1f} ms (median of 10)")


if __name__ == "__main__":
    main()
