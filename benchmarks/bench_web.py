"""Load test of ``teachbot serve`` on loopback: N concurrent clients say things for S seconds.

Each client sends one turn at a time (``POST /api/say`` with its own id) and
checks the reply is its own (same id, same utterance): a reply that is missing
or belongs to another request is counted as lost or crossed. Bounded and
self-stopping: every client stops at the deadline, every request has a
timeout. Reports p50 / p99 turn latency (wall, at the client) and throughput.

    python benchmarks/bench_web.py                     # 50 clients, 60 s, imagined scene
    python benchmarks/bench_web.py --clients 10 --seconds 10
    python benchmarks/bench_web.py --screenshots docs/images   # the page in both languages

The server runs in this process (uvicorn in a thread, throw-away memory),
like ``teachbot serve --scene demo --db sqlite://``.
"""

from __future__ import annotations

import argparse
import asyncio
import json
import os
import secrets
import socket
import statistics
import sys
import tempfile
import threading
import time
from pathlib import Path

UTTERANCES = [
    "what colour is the square?", "where is the triangle?", "what is this?", "a ball",
    "what shape is the red one?", "point at the blue square", "ما لون المربع؟",
    "how many objects do you see?", "no", "is the ball red?",
]
#: Written after the server was built and never run while it was changed (held out).
HELDOUT = [
    "what colour is the triangle?", "where is the blue square?", "what is that?", "a cup",
    "show me the yellow one", "is the square blue?", "أين المثلث؟", "what do you see?",
    "yes", "what shape is the yellow one?",
]
TOKEN = secrets.token_urlsafe(24)


def start(scene: str, params) -> tuple[object, threading.Thread, str]:
    import uvicorn

    from teachbot.agent.controller import Controller
    from teachbot.interfaces.web.app import create_app

    app = create_app(lambda: Controller.open("sqlite://", scene=scene), token=TOKEN,
                     params=params)
    sock = socket.socket()
    sock.bind(("127.0.0.1", 0))
    server = uvicorn.Server(uvicorn.Config(app, log_level="warning", lifespan="on"))
    thread = threading.Thread(target=server.run, kwargs={"sockets": [sock]}, daemon=True)
    thread.start()
    while not server.started:
        if not thread.is_alive():
            raise SystemExit("the server did not start")
        time.sleep(0.05)
    return server, thread, f"http://127.0.0.1:{sock.getsockname()[1]}"


async def one_client(url: str, index: int, deadline: float, out: dict,
                     utterances: list[str]) -> None:
    import httpx

    headers = {"Authorization": f"Bearer {TOKEN}", "X-Teachbot-Client": f"load-{index}"}
    async with httpx.AsyncClient(base_url=url, headers=headers, timeout=30) as client:
        n = 0
        while time.monotonic() < deadline:
            text = utterances[(index + n) % len(utterances)]
            rid = f"{index}-{n}"
            n += 1
            started = time.perf_counter()
            try:
                response = await client.post("/api/say", json={"text": text, "id": rid,
                                                               "speak": False})
            except httpx.HTTPError as exc:
                out["lost"].append(f"{rid}: {type(exc).__name__}")
                continue
            elapsed = time.perf_counter() - started
            if response.status_code != 200:
                out["errors"][response.status_code] = out["errors"].get(response.status_code,
                                                                        0) + 1
                await asyncio.sleep(0.2)
                continue
            data = response.json()
            if data.get("id") != rid or data["turn"].get("utterance") != text:
                out["crossed"].append(rid)
            elif not data["turn"].get("reply"):
                out["lost"].append(f"{rid}: empty reply")
            else:
                out["latency"].append(elapsed)


async def stop_probe(url: str, deadline: float, out: dict) -> None:
    """While the turns queue up: start the base, stop it, time the stop (every 2 s)."""
    import httpx

    headers = {"Authorization": f"Bearer {TOKEN}", "X-Teachbot-Client": "stop-probe"}
    async with httpx.AsyncClient(base_url=url, headers=headers, timeout=30) as client:
        await asyncio.sleep(1.0)
        while time.monotonic() < deadline - 2:
            await client.post("/api/base", json={"angular": 0.3, "seconds": 5})
            started = time.perf_counter()
            response = await client.post("/api/stop")
            out["stop"].append(time.perf_counter() - started)
            if response.status_code != 200 or response.json()["moving"]:
                out["stop_failed"] += 1
            await asyncio.sleep(2.0)


async def watchdog_probe(url: str, repeats: int, watchdog_s: float) -> list[float]:
    """Start the base and go silent: seconds until the watchdog's stop event."""
    import httpx
    from websockets.asyncio.client import connect

    headers = {"Authorization": f"Bearer {TOKEN}", "X-Teachbot-Client": "dog-probe"}
    times = []
    async with connect("ws" + url[4:] + "/api/events?events=moved",
                       additional_headers={"Authorization": f"Bearer {TOKEN}"}) as ws, \
            httpx.AsyncClient(base_url=url, headers=headers, timeout=30) as client:
        await ws.recv()
        for _ in range(repeats):
            await client.post("/api/base", json={"linear": 0.05, "seconds": 10})
            started = time.perf_counter()
            while True:
                event = json.loads(await asyncio.wait_for(ws.recv(), timeout=10))
                if event["data"].get("cause") == "watchdog":
                    times.append(time.perf_counter() - started)
                    break
    return times


async def load(url: str, clients: int, seconds: float, utterances: list[str]) -> dict:
    out: dict = {"latency": [], "lost": [], "crossed": [], "errors": {}, "stop": [],
                 "stop_failed": 0}
    deadline = time.monotonic() + seconds
    started = time.monotonic()
    await asyncio.wait_for(
        asyncio.gather(*(one_client(url, i, deadline, out, utterances) for i in range(clients)),
                       stop_probe(url, deadline, out)),
        timeout=seconds + 60)
    wall = time.monotonic() - started
    stops = sorted(out["stop"])
    lat = sorted(out["latency"])
    q = statistics.quantiles(lat, n=100) if len(lat) >= 2 else [float("nan")] * 99
    return {"clients": clients, "seconds": round(wall, 1), "turns": len(lat),
            "turns_per_s": round(len(lat) / wall, 1), "p50_ms": round(q[49] * 1000, 1),
            "p99_ms": round(q[98] * 1000, 1), "max_ms": round(max(lat) * 1000, 1) if lat else None,
            "lost": len(out["lost"]), "crossed": len(out["crossed"]),
            "stop_max_ms": round(stops[-1] * 1000, 1) if stops else None,
            "stop_p50_ms": round(stops[len(stops) // 2] * 1000, 1) if stops else None,
            "stops": len(stops), "stops_failed": out["stop_failed"],
            "http_errors": out["errors"], "cpu_s": round(time.process_time(), 1)}


def screenshots(url: str, folder: Path, suffix: str = "") -> list[Path]:
    """The page after a short conversation, in English and in Arabic."""
    from playwright.sync_api import sync_playwright

    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests/interfaces/web"))
    from browser import launch

    folder.mkdir(parents=True, exist_ok=True)
    written = []
    with sync_playwright() as p, tempfile.TemporaryDirectory() as profile:
        context = launch(p, Path(profile), width=1400, height=1000)
        page = context.new_page()
        page.goto(f"{url}/?token={TOKEN}")
        for lang, lines in (("en", ["what is this?", "a ball"]),
                            ("ar", ["ما هذا؟", "نعم"])):
            page.click(f"#lang-{lang}")
            for line in lines:
                count = page.locator("#log li.robot").count()
                page.fill("#say-text", line)
                page.click("#say-send")
                page.locator("#log li.robot").nth(count).wait_for(timeout=15_000)
            for word in ("left", "good", "up", "bad"):
                page.click(f"[data-teach={word}]")
            page.wait_for_timeout(1500)
            path = folder / f"web_{lang}{suffix}.png"
            page.screenshot(path=str(path), full_page=True)
            written.append(path)
        context.close()
    return written


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--clients", type=int, default=50)
    parser.add_argument("--seconds", type=float, default=60.0)
    parser.add_argument("--scene", default="demo")
    parser.add_argument("--set", choices=("tuned", "heldout"), default="tuned",
                        help="the utterances used while building (tuned) or held out")
    parser.add_argument("--watchdog", type=int, metavar="N",
                        help="instead: time the watchdog N times (silent client)")
    parser.add_argument("--screenshots", metavar="DIR", help="only take the page screenshots")
    parser.add_argument("--json", metavar="FILE", help="also write the figures here")
    args = parser.parse_args()
    if not 1 <= args.clients <= 500 or not 0 < args.seconds <= 600:
        parser.error("--clients must be 1..500 and --seconds in (0, 600]")
    os.environ.setdefault("MUJOCO_GL", "osmesa")
    os.environ.setdefault("PYOPENGL_PLATFORM", "osmesa")
    from teachbot.interfaces.web.config import WebParams

    params = WebParams(max_pending=max(64, args.clients + 8), rate_per_s=50, rate_burst=100)
    server, thread, url = start(args.scene, params)
    try:
        if args.screenshots:
            suffix = "" if args.scene == "demo" else f"_{args.scene}"
            for path in screenshots(url, Path(args.screenshots), suffix):
                print(f"wrote {path}")
            return 0
        if args.watchdog:
            times = asyncio.run(watchdog_probe(url, args.watchdog, params.watchdog_s))
            print(json.dumps({"watchdog_s": params.watchdog_s, "n": len(times),
                              "stopped_after_s": [round(t, 3) for t in times],
                              "max_s": round(max(times), 3)}))
            return 0
        utterances = UTTERANCES if args.set == "tuned" else HELDOUT
        report = asyncio.run(load(url, args.clients, args.seconds, utterances))
        report["set"] = args.set
    finally:
        server.should_exit = True
        thread.join(timeout=30)
    print(json.dumps(report))
    if args.json:
        Path(args.json).write_text(json.dumps(report, indent=1) + "\n", encoding="utf-8")
    return 0 if report["lost"] == 0 and report["crossed"] == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
