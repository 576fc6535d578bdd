"""Settings of the nodes: endpoints, timeouts, queues and access.

The project's :class:`~teachbot.config.Settings` rejects unknown TOML sections,
so the nodes read their own ``[nodes]`` table from a separate file
(``--nodes-config``) and ``TEACHBOT_NODES_<KEY>`` environment variables.
"""

from __future__ import annotations

import os
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass, field, fields, replace
from pathlib import Path
from typing import Any


@dataclass(frozen=True)
class NodesSettings:
    """Where the nodes listen, how long they wait, and who may join.

    Attributes
    ----------
    robot : str
        Name in every key expression: ``teachbot/<robot>/...``.
    host : str
        Address the nodes listen on (loopback by default: nothing is reachable
        from another machine unless this is changed on purpose).
    base_port : int
        Node ``i`` of :data:`~teachbot.nodes.NODE_NAMES` listens on ``base_port + i``.
    connect : tuple of str
        Extra endpoints to join (``tcp/HOST:7447``): nodes on other machines.
    multicast_scouting : bool
        Zenoh's multicast discovery (off: peers are found only by endpoint).
    timeout_s : float
        How long a request to a node waits before "not answering".
    motion_timeout_s : float
        The same for motion (a skill on the simulator takes seconds).
    turn_timeout_s : float
        How long ``chat --nodes`` waits for the dialogue node's reply.
    queue_size : int
        Requests a node holds before dropping the oldest (bounded).
    frame_hz : float
        Camera frame rate.
    stale_s : float
        A camera frame older than this counts as "camera not answering".
    user, password : str
        Zenoh user-password authentication (both empty: off): a node then
        accepts only peers with these credentials (or any in ``password_file``).
    password_file : str
        Zenoh's dictionary of ``user:password`` lines a node accepts (default:
        just ``user:password``).
    tls_root_ca, tls_cert, tls_key : str
        TLS files; with them the endpoints use ``tls/`` instead of ``tcp/``.
    zenoh_config : str
        A Zenoh JSON5 config file merged last (e.g. an ``access_control`` block).
    """

    robot: str = "robot"
    host: str = "127.0.0.1"
    base_port: int = 7447
    connect: tuple[str, ...] = ()
    multicast_scouting: bool = False
    timeout_s: float = 3.0
    motion_timeout_s: float = 120.0
    turn_timeout_s: float = 180.0
    queue_size: int = 16
    frame_hz: float = 5.0
    stale_s: float = 2.0
    user: str = ""
    password: str = ""
    password_file: str = ""
    tls_root_ca: str = ""
    tls_cert: str = ""
    tls_key: str = ""
    zenoh_config: str = ""
    extra: dict[str, Any] = field(default_factory=dict, compare=False)

    def __post_init__(self) -> None:
        if not self.robot or "/" in self.robot or "*" in self.robot:
            raise ValueError(f"nodes.robot must be a plain name (no / or *), got {self.robot!r}")
        if not 1 <= self.base_port <= 65535 - 16:
            raise ValueError(f"nodes.base_port must be in 1..65519, got {self.base_port}")
        for name in ("timeout_s", "motion_timeout_s", "turn_timeout_s", "frame_hz", "stale_s"):
            if not getattr(self, name) > 0:
                raise ValueError(f"nodes.{name} must be > 0, got {getattr(self, name)!r}")
        if self.queue_size < 1:
            raise ValueError(f"nodes.queue_size must be >= 1, got {self.queue_size}")
        if bool(self.user) != bool(self.password):
            raise ValueError("nodes.user and nodes.password go together (both or neither)")
        for endpoint in self.connect:
            if not endpoint.startswith(("tcp/", "tls/", "udp/", "quic/")):
                raise ValueError(
                    f"nodes.connect endpoint {endpoint!r} must look like tcp/HOST:PORT")

    @property
    def tls(self) -> bool:
        return bool(self.tls_root_ca)

    def port_of(self, node: str) -> int:
        from teachbot.nodes import NODE_NAMES

        if node not in NODE_NAMES:
            raise ValueError(f"unknown node {node!r}; known: {', '.join(NODE_NAMES)}")
        return self.base_port + NODE_NAMES.index(node)

    def endpoint_of(self, node: str) -> str:
        scheme = "tls" if self.tls else "tcp"
        return f"{scheme}/{self.host}:{self.port_of(node)}"


def _coerce(raw: str, like: Any) -> Any:
    if isinstance(like, bool):
        return raw.strip().lower() in {"1", "true", "yes", "on"}
    if isinstance(like, int):
        return int(raw)
    if isinstance(like, float):
        return float(raw)
    if isinstance(like, tuple):
        return tuple(p.strip() for p in raw.split(",") if p.strip())
    return raw


def load_nodes_settings(
    path: str | os.PathLike[str] | None = None,
    *,
    environ: Mapping[str, str] | None = None,
    **overrides: Any,
) -> NodesSettings:
    """Defaults, then a TOML file's ``[nodes]`` table, then ``TEACHBOT_NODES_*``, then overrides.

    Raises
    ------
    ValueError
        For an unreadable file, an unknown key or a bad value (the message names it).
    """
    values: dict[str, Any] = {}
    known = {f.name for f in fields(NodesSettings)} - {"extra"}
    if path is not None:
        try:
            data = tomllib.loads(Path(path).read_text(encoding="utf-8"))
        except (OSError, tomllib.TOMLDecodeError) as exc:
            raise ValueError(f"nodes settings file {path}: {exc}") from exc
        table = data.get("nodes", {})
        if not isinstance(table, dict):
            raise ValueError(f"{path}: [nodes] must be a table")
        unknown = set(table) - known
        if unknown:
            raise ValueError(f"unknown setting(s) {sorted(unknown)} in {path} [nodes]; "
                             f"known: {sorted(known)}")
        values.update(table)
    defaults = NodesSettings()
    for key, raw in (environ or {}).items():
        if key.startswith("TEACHBOT_NODES_"):
            name = key[len("TEACHBOT_NODES_"):].lower()
            if name in known:
                values[name] = _coerce(raw, getattr(defaults, name))
    values.update({k: v for k, v in overrides.items() if v is not None})
    if "connect" in values:
        values["connect"] = tuple(values["connect"])
    try:
        return replace(defaults, **values)
    except TypeError as exc:
        raise ValueError(f"nodes settings: {exc}") from exc
