"""Helpers of the node tests that are not fixtures."""

from __future__ import annotations

from teachbot.nodes import NODE_NAMES
from teachbot.nodes.config import NodesSettings


def wait_for_fleet(settings: NodesSettings, timeout: float = 120.0) -> None:
    """Wait until every node of the fleet answers: the dialogue node comes up before the
    camera and perception nodes of a non-sim scene, and a turn asked earlier is answered
    honestly ("my vision is not answering"), which is not what these tests look at."""
    from teachbot.nodes.bus import Bus

    with Bus(settings) as bus:
        missing = bus.wait_for(NODE_NAMES, timeout=timeout)
    assert not missing, f"nodes not up after {timeout:g} s: {sorted(missing)}"
