"""``teachbot hardware check``: which real parts are connected and what each reports."""

from __future__ import annotations

import argparse
import json
from dataclasses import replace
from typing import Any

from teachbot.config import ArmSettings, BaseSettings, CameraSettings, Settings


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "hardware",
        help="real hardware: check what is connected",
        description="Check the real robot's parts: the camera, the LSC servo board of the arm "
        "and the base microcontroller (teachbot_base sketch). Ports and devices come from the "
        "settings sections [camera], [arm] and [base]; the options override them.",
    )
    sub = p.add_subparsers(dest="hardware_command", required=True)
    check = sub.add_parser("check", help="list what is connected and what each part reports")
    check.add_argument("--camera", metavar="DEVICE",
                       help="camera index, video file or stream URL ('none' to skip)")
    check.add_argument("--arm-port", metavar="PORT", help="serial port of the LSC servo board")
    check.add_argument("--base-port", metavar="PORT",
                       help="serial port of the base microcontroller")
    check.add_argument("--json", action="store_true", help="print one JSON object")
    check.set_defaults(func=run_check)


def _section(settings: Any, name: str, default: Any) -> Any:
    value = getattr(settings, name, None)
    return value if isinstance(value, type(default)) else default


def run_check(args: argparse.Namespace, settings: Settings) -> int:
    """Check every configured part; exit 0 when all of them answered, 1 otherwise."""
    cam = _section(settings, "camera", CameraSettings())
    arm = _section(settings, "arm", ArmSettings())
    base = _section(settings, "base", BaseSettings())
    if args.camera is not None:
        cam = replace(cam, device="" if args.camera == "none" else args.camera)
    if args.arm_port is not None:
        arm = replace(arm, port=args.arm_port)
    if args.base_port is not None:
        base = replace(base, port=args.base_port)
    from teachbot.agent.hardware_check import check_arm, check_base, check_camera

    results: list[dict[str, Any]] = []
    for configured, part, check in ((cam.device, "camera", lambda: check_camera(cam)),
                                    (arm.port, "arm", lambda: check_arm(arm)),
                                    (base.port, "base", lambda: check_base(base))):
        results.append(check() if configured else
                       {"part": part, "where": "", "ok": None, "report": "not configured"})
    if args.json:
        print(json.dumps({"parts": results}))
    else:
        for r in results:
            mark = {True: "ok  ", False: "FAIL", None: "--  "}[r["ok"]]
            where = f" {r['where']}" if r["where"] else ""
            print(f"{mark} {r['part']}{where}: {r['report']}")
    return 1 if any(r["ok"] is False for r in results) else 0
