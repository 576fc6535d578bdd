"""``teachbot up``: start every node of the robot on this machine, show health, stop cleanly."""

from __future__ import annotations

import argparse
import sys
import time

from teachbot.config import Settings
from teachbot.nodes.options import add_robot_options, robot_settings


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "up", help="start all the robot's nodes on this machine (Zenoh), show their health",
        description="Start camera, perception, learning, knowledge, dialogue, motion and "
        "speech as processes on Zenoh (peer mode on 127.0.0.1 endpoints, multicast scouting "
        "off), print their health every few seconds, restart a node that dies, and stop "
        "them all cleanly on Ctrl-C. Talk to the robot with 'teachbot chat --nodes'.",
        epilog="Example: teachbot up --scene demo --db sqlite:///var/teachbot.db")
    add_robot_options(p)
    p.add_argument("--only", metavar="NAME", action="append",
                   help="start only these nodes (repeatable; others may run elsewhere)")
    p.add_argument("--no-respawn", action="store_true", help="do not restart a dead node")
    p.add_argument("--health-every", type=float, default=5.0, metavar="SECONDS")
    p.add_argument("--for", dest="for_s", type=float, metavar="SECONDS",
                   help="stop after this long (default: until Ctrl-C)")
    p.add_argument("--logs", metavar="DIR", help="write each node's output to DIR/NAME.log")
    p.set_defaults(func=run)


def run(args: argparse.Namespace, settings: Settings) -> int:
    from teachbot.nodes import NODE_NAMES
    from teachbot.nodes.bus import Bus
    from teachbot.nodes.launch import Fleet

    try:
        options, nodes = robot_settings(args, settings)
        names = tuple(args.only) if args.only else NODE_NAMES
        unknown = set(names) - set(NODE_NAMES)
        if unknown:
            raise ValueError(f"--only: unknown node(s) {sorted(unknown)}; known: {NODE_NAMES}")
    except ValueError as exc:
        print(f"teachbot up: {exc}", file=sys.stderr)
        return 2
    import signal

    def _terminate(*_: object) -> None:  # SIGTERM stops the nodes too, as Ctrl-C does
        raise KeyboardInterrupt

    signal.signal(signal.SIGTERM, _terminate)
    fleet = Fleet(nodes, options, config=getattr(args, "config", None),
                  nodes_config=args.nodes_config, log_dir=args.logs)
    fleet.start_all(names)
    bus = Bus(nodes)
    print(f"teachbot up: robot {nodes.robot!r}, nodes on {nodes.host} ports "
          f"{nodes.base_port}..{nodes.base_port + len(NODE_NAMES) - 1}", flush=True)
    start = time.monotonic()
    try:
        while args.for_s is None or time.monotonic() - start < args.for_s:
            alive = bus.alive(timeout=1.0)
            line = " ".join(f"{n}:{'up' if n in alive else 'DOWN'}" for n in names)
            print(f"[{time.monotonic() - start:6.1f}s] {line}", flush=True)
            for name in fleet.dead():
                if name in names and not args.no_respawn:
                    print(f"teachbot up: {name} exited ({fleet.procs[name].returncode}); "
                          "restarting", flush=True)
                    fleet.start(name)
            time.sleep(args.health_every)
    except KeyboardInterrupt:
        pass
    finally:
        bus.close()
        codes = fleet.stop()
        print("teachbot up: stopped " + " ".join(f"{n}={c}" for n, c in codes.items()),
              flush=True)
    return 0
