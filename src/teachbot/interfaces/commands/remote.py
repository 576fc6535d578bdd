"""``teachbot remote``: talk to (or drive) a robot served by ``teachbot serve``."""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

from teachbot.config import Settings


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "remote",
        help="say something to a served robot, or stop / read it (teachbot serve)",
        description="A client of 'teachbot serve': say TEXT and print the reply, or "
        "--state, --stop, --snapshot CAMERA --out FILE.",
    )
    p.add_argument("text", nargs="?", help="what to say, e.g. \"bring the red ball\"")
    p.add_argument("--url", default="http://127.0.0.1:8765", help="server URL")
    p.add_argument("--token", help="access token (default: TEACHBOT_WEB_TOKEN)")
    p.add_argument("--json", action="store_true", help="print the whole turn as JSON")
    p.add_argument("--state", action="store_true", help="print the robot's state")
    p.add_argument("--stop", action="store_true", help="stop all motion")
    p.add_argument("--snapshot", choices=("head", "arm"), help="save a camera snapshot")
    p.add_argument("--out", metavar="PNG", help="file for --snapshot")
    p.add_argument("--timeout", type=float, default=120.0, help="seconds per request")
    p.set_defaults(func=run)


def run(args: argparse.Namespace, settings: Settings) -> int:
    try:
        from teachbot.interfaces.remote import RemoteError, RemoteRobot
    except ImportError as exc:  # pragma: no cover - web extra missing
        print(f"teachbot remote: needs the web extra ({exc})", file=sys.stderr)
        return 2
    import httpx

    token = args.token or os.environ.get("TEACHBOT_WEB_TOKEN")
    if not token:
        print("teachbot remote: give --token (or set TEACHBOT_WEB_TOKEN)", file=sys.stderr)
        return 2
    if not (args.text or args.state or args.stop or args.snapshot):
        print("teachbot remote: say a TEXT, or use --state, --stop or --snapshot",
              file=sys.stderr)
        return 2
    if args.snapshot and not args.out:
        print("teachbot remote: --snapshot needs --out FILE.png", file=sys.stderr)
        return 2
    try:
        with RemoteRobot(args.url, token, timeout=args.timeout) as robot:
            if args.stop:
                robot.stop()
                print("stopped")
            if args.text:
                turn = robot.say(args.text)
                print(json.dumps(turn, ensure_ascii=False) if args.json else turn["reply"])
            if args.snapshot:
                Path(args.out).write_bytes(robot.snapshot(args.snapshot))
                print(f"wrote {args.out}")
            if args.state:
                print(json.dumps(robot.state(), ensure_ascii=False))
    except RemoteError as exc:
        print(f"teachbot remote: the server said {exc}", file=sys.stderr)
        return 1
    except (httpx.HTTPError, ValueError) as exc:
        print(f"teachbot remote: {exc}", file=sys.stderr)
        return 1
    return 0
