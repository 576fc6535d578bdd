"""The robot as Zenoh nodes against one process: latency per hop, per turn, frame throughput.

    python benchmarks/bench_nodes.py                 # all figures (about a minute)
    python benchmarks/bench_nodes.py --calls 100 --json out/bench_nodes.json

* per hop: one request / reply from a client to each node (``bus.call``), median
  and p95 over ``--calls`` calls, on loopback TCP (peer mode, scouting off);
* per turn: the dialogue scripts through the nodes (``chat --nodes`` path:
  client -> dialogue -> perception / learning / knowledge / motion) against
  ``Controller`` in one process, on the demo scene. ``teach_*`` are the scripts
  the tests use; ``learn_*`` and ``referents_*`` were used for nothing (held out);
* frames: camera -> perception frames per second with a 640x480 PNG image
  (camera at --frame-hz), and how many ``visible_objects`` per second the
  perception node answers on those frames (vision pipeline each new frame).
* ``--sim``: the simulator split into nodes (the motion node owns the world):
  camera -> perception frames per second of the simulator's head camera (PNG +
  float32 depth), the cost of a fresh frame through motion -> camera ->
  perception against the same perception in one process, and whole
  conversations on seeds: seed 0 with the test's script (tuned), seeds 1 and 2
  with another script (held out): replies and ground truth equal or not, and
  turn times, one process against nodes.
"""

from __future__ import annotations

import argparse
import json
import random
import socket
import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

from teachbot.agent.controller import Controller  # noqa: E402
from teachbot.dialogue.ports import SeenObject  # noqa: E402
from teachbot.nodes import NODE_NAMES  # noqa: E402
from teachbot.nodes.base import NodeOptions  # noqa: E402
from teachbot.nodes.bus import Bus  # noqa: E402
from teachbot.nodes.client import RemoteController  # noqa: E402
from teachbot.nodes.config import NodesSettings  # noqa: E402
from teachbot.nodes.launch import Fleet  # noqa: E402

EXAMPLES = ROOT / "examples" / "dialogues"
TUNED = ("teach_en.txt", "teach_ar.txt")
HELD_OUT = ("learn_en.txt", "learn_ar.txt", "referents_en.txt", "referents_ar.txt")


def free_base() -> int:
    while True:
        base = random.randint(20000, 60000)
        try:
            for port in range(base, base + len(NODE_NAMES)):
                with socket.socket() as s:
                    s.bind(("127.0.0.1", port))
            return base
        except OSError:
            continue


def lines_of(names: tuple[str, ...]) -> list[str]:
    out = []
    for name in names:
        for raw in (EXAMPLES / name).read_text(encoding="utf-8").splitlines():
            if raw.strip() and not raw.startswith("#"):
                out.append(raw.strip())
    return out


def stats(samples: list[float]) -> dict:
    ordered = sorted(samples)
    return {"n": len(ordered), "median_ms": round(1e3 * statistics.median(ordered), 3),
            "p95_ms": round(1e3 * ordered[int(0.95 * (len(ordered) - 1))], 3)}


def timed(fn, *args) -> float:
    start = time.perf_counter()
    fn(*args)
    return time.perf_counter() - start


def hops(bus: Bus, calls: int) -> dict:
    obj = SeenObject("o1", "red", "circle", (0.2, 0.55), 0.05)
    plan = {
        "perception.visible_objects": ("perception", "visible_objects", ()),
        "learning.recognise": ("learning", "recognise", (obj,)),
        "knowledge.has_concept": ("knowledge", "has_concept", ("ball",)),
        "motion.point_at": ("motion", "point_at", (obj,)),
        "speech.say (muted)": ("speech", "say", ("hello",)),
        "dialogue.state": ("dialogue", "state", ()),
    }
    return {name: stats([timed(bus.call, node, method, *args) for _ in range(calls)])
            for name, (node, method, args) in plan.items()}


def turns(client, lines: list[str]) -> list[float]:
    return [timed(client.respond, line) for line in lines]


def frames(base: int, seconds: float, frame_hz: float) -> dict:
    import cv2
    import numpy as np

    image = np.full((480, 640, 3), 230, np.uint8)
    cv2.circle(image, (160, 260), 50, (200, 30, 30), -1)
    cv2.rectangle(image, (300, 200), (400, 300), (30, 30, 200), -1)
    path = Path(tempfile.mkdtemp()) / "scene.png"
    cv2.imwrite(str(path), image[:, :, ::-1])
    settings = NodesSettings(robot="benchframes", base_port=base, frame_hz=frame_hz)
    fleet = Fleet(settings, NodeOptions(scene=str(path), db_url="sqlite://", mute=True))
    fleet.start_all(("knowledge", "camera", "perception"))
    bus = Bus(settings)
    try:
        bus.wait_for(["camera", "perception"], timeout=60)
        time.sleep(1.0)
        first = bus.call("perception", "frames")
        start = time.perf_counter()
        time.sleep(seconds)
        received = bus.call("perception", "frames") - first
        fps = received / (time.perf_counter() - start)
        answers, start = 0, time.perf_counter()
        while time.perf_counter() - start < seconds:
            objects = bus.call("perception", "visible_objects")
            answers += 1
        from teachbot.agent.controller import RegionPerception

        fresh = RegionPerception(lambda: image)  # no cache: the pipeline on every call
        vision = stats([timed(fresh.visible_objects) for _ in range(20)])
        return {"png_bytes": path.stat().st_size, "camera_hz": frame_hz,
                "vision_per_frame_one_process": vision,
                "frames_per_s_received": round(fps, 1),
                # a still image: regions computed once per distinct frame, then cached
                "visible_objects_per_s_still_image":
                    round(answers / (time.perf_counter() - start), 1),
                "objects_found": len(objects)}
    finally:
        bus.close()
        fleet.stop()


SIM_TUNED = ["describe the scene", "this is a yellow ball", "yes", "what is this?",
             "صف المشهد", "أمسك المكعب البرتقالي", "ما لون الكرة؟"]
SIM_HELD_OUT = ["what is this?", "it is a toy", "yes", "grab it", "describe the scene",
                "ما هذا؟", "where is the toy?"]


def sim_frames(seconds: float, frame_hz: float) -> dict:
    """Frame stream and fresh-frame cost of the simulator split into nodes."""
    from teachbot.agent.controller import sim_perception

    settings = NodesSettings(robot="benchsim", base_port=free_base(), frame_hz=frame_hz)
    fleet = Fleet(settings, NodeOptions(scene="sim", seed=0, db_url="sqlite://", mute=True))
    fleet.start_all(("knowledge", "motion", "camera", "perception"))
    bus = Bus(settings)
    try:
        bus.wait_for(["motion", "camera", "perception"], timeout=120)
        bus.call("perception", "visible_objects", timeout=30)  # warm: imports, first render
        time.sleep(1.0)
        first = bus.call("perception", "frames")
        start = time.perf_counter()
        time.sleep(seconds)
        fps = (bus.call("perception", "frames") - first) / (time.perf_counter() - start)
        frame = bus.call("camera", "grab")
        same = stats([timed(bus.call, "perception", "visible_objects") for _ in range(20)])
        fresh = []
        for _ in range(20):  # the world moves on: render, send, perceive anew
            bus.call("motion", "advance", 0.01)
            fresh.append(timed(bus.call, "perception", "visible_objects"))
    finally:
        bus.close()
        fleet.stop()
    perception, world = sim_perception(seed=0)
    try:
        perception.visible_objects()
        single = []
        for _ in range(20):
            world.wait(0.01)
            single.append(timed(perception.visible_objects))
    finally:
        world.close()
    return {"camera_hz": frame_hz, "frames_per_s_received": round(fps, 1),
            "frame_bytes": {"png": len(frame.png), "depth": len(frame.depth)},
            "visible_objects_unchanged_world": same,
            "visible_objects_after_the_world_moved_nodes": stats(fresh),
            "visible_objects_after_the_world_moved_one_process": stats(single)}


def sim_conversations(seeds: dict[int, list[str]]) -> dict:
    """Each seed's script in one process and through the nodes: equal replies and truth?"""
    out = {}
    work = Path(tempfile.mkdtemp())
    for seed, lines in seeds.items():
        single, t_single = [], []
        with Controller.open(f"sqlite:///{work / f'single{seed}.db'}", scene="sim",
                             seed=seed) as c:
            for line in lines:
                start = time.perf_counter()
                turn = c.respond(line).to_dict()
                t_single.append(time.perf_counter() - start)
                single.append({**turn, "truth": c.truth()})
        settings = NodesSettings(robot=f"benchsim{seed}", base_port=free_base())
        fleet = Fleet(settings, NodeOptions(db_url=f"sqlite:///{work / f'nodes{seed}.db'}",
                                            scene="sim", seed=seed, mute=True))
        fleet.start_all()
        remote, t_nodes = [], []
        try:
            with RemoteController(settings, wait_s=180) as client:
                for line in lines:
                    start = time.perf_counter()
                    turn = client.respond(line).to_dict()
                    t_nodes.append(time.perf_counter() - start)
                    remote.append({**turn, "truth": client.truth()})
        finally:
            fleet.stop()
        pairs = list(zip(single, remote, strict=True))
        out[f"seed_{seed}"] = {
            "turns": len(lines),
            "same_replies": sum(a["reply"] == b["reply"] for a, b in pairs),
            "same_turns_and_truth": sum(a == b for a, b in pairs),
            "one_process": stats(t_single), "nodes": stats(t_nodes)}
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--calls", type=int, default=200)
    parser.add_argument("--seconds", type=float, default=5.0)
    parser.add_argument("--frame-hz", type=float, default=100.0)
    parser.add_argument("--json", metavar="FILE")
    parser.add_argument("--sim", action="store_true",
                        help="only the simulator figures (a few minutes)")
    args = parser.parse_args(argv)
    result: dict = {}
    if args.sim:
        result["sim_frames"] = sim_frames(args.seconds, min(args.frame_hz, 30.0))
        result["sim_conversations"] = sim_conversations(
            {0: SIM_TUNED, 1: SIM_HELD_OUT, 2: SIM_HELD_OUT})
        return _write(result, args.json)
    work = Path(tempfile.mkdtemp())
    for group, names in (("tuned", TUNED), ("held_out", HELD_OUT)):
        lines = lines_of(names)
        with Controller.open("sqlite://", scene="demo") as warm:  # imports, caches: not timed
            turns(warm, lines[:3])
        with Controller.open(f"sqlite:///{work / (group + '_single.db')}", scene="demo") as c:
            single = turns(c, lines)
        settings = NodesSettings(robot=f"bench{group}", base_port=free_base())
        fleet = Fleet(settings, NodeOptions(db_url=f"sqlite:///{work / (group + '_nodes.db')}",
                                            scene="demo", mute=True))
        start = time.perf_counter()
        fleet.start_all()
        try:
            with RemoteController(settings, wait_s=120) as client:
                result.setdefault("startup_s", round(time.perf_counter() - start, 2))
                client.respond("hello")  # the same warm-up for the nodes (throw-away turn)
                nodes = turns(client, lines)
                if group == "tuned":
                    result["hops"] = hops(client.bus, args.calls)
        finally:
            stop_start = time.perf_counter()
            codes = fleet.stop()
            result.setdefault("stop_s", round(time.perf_counter() - stop_start, 2))
            result.setdefault("stop_codes", codes)
        result[f"turn_{group}"] = {"scripts": list(names), "one_process": stats(single),
                                   "nodes": stats(nodes)}
    result["frames"] = frames(free_base(), args.seconds, args.frame_hz)
    return _write(result, args.json)


def _write(result: dict, path: str | None) -> int:
    text = json.dumps(result, indent=2, ensure_ascii=False)
    print(text)
    if path:
        Path(path).parent.mkdir(parents=True, exist_ok=True)
        Path(path).write_text(text + "\n", encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
