"""``teachbot node NAME``: run one part of the robot as a process on Zenoh."""

from __future__ import annotations

import argparse
import sys

from teachbot.config import Settings
from teachbot.nodes.options import add_robot_options, robot_settings


def register(subparsers: argparse._SubParsersAction) -> None:
    from teachbot.nodes import NODE_NAMES

    p = subparsers.add_parser(
        "node", help="run one part of the robot (camera, perception, ...) as a Zenoh node",
        description="Run one part of the robot as a process on Zenoh (peer mode, loopback "
        "endpoints, multicast scouting off by default). 'teachbot up' starts them all.",
        epilog="Example: teachbot node knowledge --db sqlite:///var/teachbot.db")
    p.add_argument("name", choices=NODE_NAMES)
    add_robot_options(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace, settings: Settings) -> int:
    from teachbot.nodes.base import run_node

    try:
        options, nodes = robot_settings(args, settings)
        return run_node(args.name, options, nodes, settings)
    except ValueError as exc:
        print(f"teachbot node {args.name}: {exc}", file=sys.stderr)
        return 2
