"""Fixtures for the node tests: free ports and a running fleet of real node processes."""

from __future__ import annotations

import random
import socket

import pytest

from teachbot.nodes import NODE_NAMES
from teachbot.nodes.config import NodesSettings


def free_base_port(count: int = len(NODE_NAMES)) -> int:
    """A first port such that ``count`` consecutive loopback ports are free now."""
    for _ in range(200):
        base = random.randint(20000, 60000)
        sockets = []
        try:
            for port in range(base, base + count):
                s = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
                s.bind(("127.0.0.1", port))
                sockets.append(s)
        except OSError:
            continue
        finally:
            for s in sockets:
                s.close()
        return base
    raise RuntimeError("no run of free loopback ports found")


@pytest.fixture()
def node_settings() -> NodesSettings:
    # a robot name per test: two fleets can never answer each other; a timeout
    # generous enough for a loaded machine's first answers
    return NodesSettings(robot=f"test{random.randint(0, 10**6)}", base_port=free_base_port(),
                         timeout_s=3.0, stale_s=1.0, frame_hz=10.0)

