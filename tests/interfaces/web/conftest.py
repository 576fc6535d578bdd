"""A real ``teachbot serve`` app (uvicorn on a loopback port, imagined scene, throw-away memory)."""

from __future__ import annotations

import socket
import threading
import time
from collections.abc import Iterator
from dataclasses import dataclass

import pytest

TOKEN = "test-token-0123456789abcdef"


@dataclass
class Served:
    url: str
    token: str
    server: object


def start_server(params=None, scene: str = "demo") -> tuple[object, threading.Thread, str]:
    import uvicorn

    from teachbot.agent.controller import Controller
    from teachbot.interfaces.web.app import create_app

    app = create_app(lambda: Controller.open("sqlite://", scene=scene), token=TOKEN,
                     params=params)
    sock = socket.socket()
    sock.bind(("127.0.0.1", 0))
    port = sock.getsockname()[1]
    config = uvicorn.Config(app, log_level="warning", ws_max_size=65536, lifespan="on")
    server = uvicorn.Server(config)
    thread = threading.Thread(target=server.run, kwargs={"sockets": [sock]}, daemon=True)
    thread.start()
    deadline = time.monotonic() + 60
    while not server.started:
        if time.monotonic() > deadline or not thread.is_alive():
            raise RuntimeError("the test server did not start")
        time.sleep(0.05)
    return server, thread, f"http://127.0.0.1:{port}"


def _serve(scene: str = "demo") -> Iterator[Served]:
    from teachbot.interfaces.web.config import WebParams

    server, thread, url = start_server(WebParams(watchdog_s=0.6, tick_s=0.05), scene=scene)
    yield Served(url, TOKEN, server)
    server.should_exit = True
    thread.join(timeout=20)


@pytest.fixture(scope="session")
def served() -> Iterator[Served]:
    """The server of the API tests."""
    yield from _serve()


@pytest.fixture(scope="module")
def served_alone() -> Iterator[Served]:
    """A server of a module's own (the browser tests: the API tests move the base, teach)."""
    yield from _serve()


@pytest.fixture(scope="module")
def sim_served() -> Iterator[Served]:
    """A server over the MuJoCo simulator (the default scene of ``teachbot serve``)."""
    yield from _serve("sim")


@pytest.fixture()
def fresh_sim_served() -> Iterator[Served]:
    """A simulator server of one test's own (its robot where the scene put it)."""
    yield from _serve("sim")
