"""The command-line options every node, ``teachbot up`` and ``chat --nodes`` share,
and ``python -m teachbot.nodes NAME`` (the light entry point the launcher uses:
it skips loading every command of the ``teachbot`` CLI)."""

from __future__ import annotations

import argparse
import os

from teachbot.config import Settings


def add_robot_options(p: argparse.ArgumentParser) -> None:
    """The options ``node``, ``up`` and ``chat`` share."""
    p.add_argument("--db", metavar="URL", help="memory database URL (default: settings "
                   "knowledge.db_url)")
    p.add_argument("--scene", metavar="IMAGE|sim|demo|none", default="none",
                   help="what the camera sees: an image file, 'sim' (the MuJoCo robot, owned "
                   "by the motion node), 'demo' or 'none' (default)")
    p.add_argument("--seed", type=int, help="scene seed (as for teachbot chat)")
    p.add_argument("--lang", choices=("en", "ar"), default="en", help="default reply language")
    p.add_argument("--speaker", metavar="NAME", help="the person talking")
    p.add_argument("--timeout", type=float, default=60.0, metavar="SECONDS",
                   help="how long a question waits for an answer (default 60)")
    p.add_argument("--mute", action="store_true", help="speech node: do not synthesise")
    p.add_argument("--nodes-config", metavar="TOML", help="file with a [nodes] table "
                   "(endpoints, timeouts, queues, access; default: the --config file's "
                   "[nodes] section); TEACHBOT_NODES_<KEY> overrides")
    p.add_argument("--robot", metavar="NAME", help="robot name in the key expressions")
    p.add_argument("--base-port", type=int, metavar="PORT",
                   help="first node's port (default 7447)")
    p.add_argument("--connect", action="append", metavar="tcp/HOST:7447",
                   help="join nodes on another machine (repeatable)")


def nodes_config_file(args: argparse.Namespace) -> str | None:
    """Where the ``[nodes]`` table is read from: ``--nodes-config``, else the ``--config``
    file (the project's settings file may hold a ``[nodes]`` section too)."""
    return getattr(args, "nodes_config", None) or getattr(args, "config", None)


def robot_settings(args: argparse.Namespace, settings: Settings):
    """NodeOptions and NodesSettings from the shared options."""
    from teachbot.nodes.base import NodeOptions
    from teachbot.nodes.config import load_nodes_settings

    nodes = load_nodes_settings(nodes_config_file(args), environ=os.environ, robot=args.robot,
                                base_port=args.base_port,
                                connect=tuple(args.connect) if args.connect else None)
    options = NodeOptions(db_url=args.db or settings.knowledge.db_url, scene=args.scene,
                          seed=args.seed, language=args.lang, speaker=args.speaker,
                          timeout_s=args.timeout, mute=args.mute)
    return options, nodes


def main(argv: list[str] | None = None) -> int:
    """``python -m teachbot.nodes [--config TOML] NAME [options]``."""
    import sys

    from teachbot.config import load_settings
    from teachbot.nodes import NODE_NAMES
    from teachbot.nodes.base import run_node

    parser = argparse.ArgumentParser(prog="python -m teachbot.nodes")
    parser.add_argument("--config", metavar="TOML")
    parser.add_argument("name", choices=NODE_NAMES)
    add_robot_options(parser)
    args = parser.parse_args(argv)
    try:
        settings = load_settings(args.config, environ=os.environ)
        options, nodes = robot_settings(args, settings)
        return run_node(args.name, options, nodes, settings)
    except (OSError, ValueError) as exc:
        print(f"teachbot node {args.name}: {exc}", file=sys.stderr)
        return 2
