"""``teachbot serve``: the robot's web page and remote API on one server (FastAPI + uvicorn)."""

from __future__ import annotations

import argparse
import os
import secrets
import sys
from dataclasses import dataclass
from typing import Any

from teachbot.config import Settings

#: Environment variable with a fixed access token (else one is made at start).
TOKEN_ENV = "TEACHBOT_WEB_TOKEN"


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "serve",
        help="serve the robot's web page and remote API (http://127.0.0.1:8765)",
        description="One server for the browser page (camera views, conversation, memory, "
        "teacher's panel, base and arm buttons) and the remote API (JSON over HTTP, events "
        "over a WebSocket; OpenAPI at /docs). Every route needs the access token printed at "
        f"start ({TOKEN_ENV} or settings web.token to fix it; the [web] settings section "
        "holds the host, port, watchdog and limits, and these options win over it).",
    )
    p.add_argument("--host", default=None,
                   help="address to bind (default: settings web.host, 127.0.0.1: this "
                   "machine only)")
    p.add_argument("--port", type=int, default=None,
                   help="port (default: settings web.port, 8765; 0 picks one)")
    p.add_argument("--scene", default="sim",
                   help="'sim' (the MuJoCo simulator, default), 'demo' (an imagined scene), "
                   "'camera[:INDEX|:PATH|:URL]' (a live camera, no arm), 'none' or an image file")
    p.add_argument("--db", metavar="URL",
                   help="memory database URL (default: settings knowledge.db_url)")
    p.add_argument("--lang", choices=("en", "ar"), default="en",
                   help="reply language for utterances without letters (default en)")
    p.add_argument("--seed", type=int, default=None, help="the simulated scene's seed")
    p.add_argument("--watchdog", type=float, default=None, metavar="SECONDS",
                   help="stop motion when its client is silent this long (default: settings "
                   "web.watchdog_s, 1)")
    p.add_argument("--no-speech", action="store_true", help="do not synthesise replies")
    p.add_argument("--nodes", action="store_true",
                   help="serve the robot started by 'teachbot up' (its parts as Zenoh nodes) "
                   "instead of opening one here; --scene/--db/--seed are then the robot's")
    p.add_argument("--nodes-config", metavar="TOML",
                   help="with --nodes: a file with a [nodes] table (endpoints, robot name)")
    p.set_defaults(func=run)


@dataclass(frozen=True)
class WebChoice:
    """Where and how to serve: the settings' [web] section with the options applied."""

    host: str
    port: int
    token: str
    params: Any  # teachbot.interfaces.web.config.WebParams


def web_choices(args: argparse.Namespace, settings: Settings) -> WebChoice:
    """The options win over ``settings.web``; an empty token makes a new one.

    Raises
    ------
    ValueError
        For an option out of range (the settings were checked when loaded).
    """
    from teachbot.interfaces.web.config import WebParams

    web = settings.web
    port = web.port if args.port is None else args.port
    if not 0 <= port <= 65535:
        raise ValueError(f"--port must be 0..65535, got {port}")
    params = WebParams.from_settings(web, watchdog_s=args.watchdog,
                                     speak=False if args.no_speech else None)
    token = web.token or secrets.token_urlsafe(24)
    return WebChoice(args.host or web.host, port, token, params)


def run(args: argparse.Namespace, settings: Settings) -> int:
    try:
        import uvicorn

        from teachbot.interfaces.web.app import create_app
    except ImportError as exc:
        print(f"teachbot serve: the web extra is not installed ({exc}); "
              "pip install 'teachbot[web]'", file=sys.stderr)
        return 2
    from teachbot.agent.controller import Controller

    try:
        chosen = web_choices(args, settings)
    except ValueError as exc:
        print(f"teachbot serve: {exc}", file=sys.stderr)
        return 2
    params, token, host = chosen.params, chosen.token, chosen.host
    db = args.db or settings.knowledge.db_url
    camera = args.scene == "camera" or args.scene.startswith("camera:")
    if args.scene not in ("sim", "demo", "none") and not camera and not os.path.isfile(args.scene):
        print(f"teachbot serve: --scene must be 'sim', 'demo', 'none', "
              f"'camera[:INDEX|:PATH|:URL]' or an image file; "
              f"got {args.scene!r} (no such file)", file=sys.stderr)
        return 2

    def open_controller() -> Controller:
        return Controller.open(db, scene=args.scene, language=args.lang, seed=args.seed,
                               settings=settings)

    open_access = None
    if getattr(args, "nodes", False):
        def open_access():  # a client of the running robot's nodes
            from teachbot.interfaces.web.node_access import NodeAccess
            from teachbot.nodes.client import open_remote
            from teachbot.nodes.options import nodes_config_file

            remote = open_remote(os.environ, nodes_config=nodes_config_file(args))
            print(f"teachbot serve: the memory of robot {remote.settings.robot!r} is "
                  f"{remote.memory_url()} (the knowledge node's)", file=sys.stderr)
            return NodeAccess(remote)

    app = create_app(open_controller, token=token, params=params, open_access=open_access)
    if host not in ("127.0.0.1", "localhost", "::1"):
        print(f"teachbot serve: WARNING: listening on {host}, not only this machine: "
              "anyone who can reach it and has the token can move the robot. The traffic is "
              "plain HTTP (put a TLS proxy in front for other networks).", file=sys.stderr)
    config = uvicorn.Config(app, host=host, port=chosen.port, log_level="error",
                            ws_max_size=params.max_ws_message_bytes, lifespan="on")
    server = uvicorn.Server(config)
    shown = "127.0.0.1" if host in ("0.0.0.0", "::") else host

    async def announce() -> None:
        import asyncio

        while not server.started:
            await asyncio.sleep(0.05)
        port = server.servers[0].sockets[0].getsockname()[1] if server.servers else chosen.port
        print(f"teachbot serve: open http://{shown}:{port}/?token={token}", flush=True)
        print(f"teachbot serve: API docs at http://{shown}:{port}/docs "
              "(after opening the link above)", flush=True)

    async def main() -> None:
        import asyncio

        waiter = asyncio.create_task(announce())
        try:
            await server.serve()
        finally:
            waiter.cancel()

    import asyncio

    try:
        asyncio.run(main())
    except SystemExit:  # uvicorn exits when the app's start-up failed
        pass
    if app.startup_error is not None:
        print(f"teachbot serve: could not start the robot: {app.startup_error}", file=sys.stderr)
        return 2
    return 0
