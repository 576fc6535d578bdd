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


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--calls", type=int, default=200)
    parser.add_argument("--seconds", type=float, default=5.0)
    parser.add_argument("--frame-hz", type=float, default=100.0)
    parser.add_argument("--json", metavar="FILE")
    args = parser.parse_args(argv)
    result: dict = {}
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
    text = json.dumps(result, indent=2, ensure_ascii=False)
    print(text)
    if args.json:
        Path(args.json).parent.mkdir(parents=True, exist_ok=True)
        Path(args.json).write_text(text + "\n", encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
