"""Start nodes as processes on this machine, watch them, stop them cleanly.

Used by ``teachbot up`` and by the tests (real processes, real Zenoh).
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass, field, fields

from teachbot.nodes import NODE_NAMES
from teachbot.nodes.base import NodeOptions
from teachbot.nodes.config import NodesSettings


def node_command(name: str, options: NodeOptions, *, config: str | None = None,
                 nodes_config: str | None = None) -> list[str]:
    """The ``teachbot node NAME ...`` command line for one node."""
    # the same as `teachbot node NAME`, without importing every CLI command
    cmd = [sys.executable, "-m", "teachbot.nodes"]
    if config:
        cmd += ["--config", config]
    cmd += [name, "--db", options.db_url, "--scene", options.scene,
            "--lang", options.language, "--timeout", str(options.timeout_s)]
    if options.seed is not None:
        cmd += ["--seed", str(options.seed)]
    if options.speaker:
        cmd += ["--speaker", options.speaker]
    if options.mute:
        cmd += ["--mute"]
    if nodes_config:
        cmd += ["--nodes-config", nodes_config]
    return cmd


def settings_env(settings: NodesSettings) -> dict[str, str]:
    """Environment that gives a child process the same nodes settings."""
    env = dict(os.environ)
    for f in fields(settings):
        if f.name == "extra":
            continue
        value = getattr(settings, f.name)
        if isinstance(value, tuple):
            value = ",".join(value)
        elif isinstance(value, bool):
            value = str(value).lower()
        env[f"TEACHBOT_NODES_{f.name.upper()}"] = str(value)
    return env


@dataclass
class Fleet:
    """The node processes of one robot on this machine."""

    settings: NodesSettings
    options: NodeOptions
    config: str | None = None
    nodes_config: str | None = None
    log_dir: str | None = None
    procs: dict[str, subprocess.Popen] = field(default_factory=dict)
    restarts: dict[str, int] = field(default_factory=dict)

    def start(self, name: str) -> subprocess.Popen:
        """Start (or restart) node ``name``."""
        out = subprocess.DEVNULL
        if self.log_dir:
            os.makedirs(self.log_dir, exist_ok=True)
            out = open(os.path.join(self.log_dir, f"{name}.log"), "ab")
        proc = subprocess.Popen(
            node_command(name, self.options, config=self.config, nodes_config=self.nodes_config),
            env=settings_env(self.settings), stdout=out, stderr=subprocess.STDOUT,
            stdin=subprocess.DEVNULL)
        if name in self.procs:
            self.restarts[name] = self.restarts.get(name, 0) + 1
        self.procs[name] = proc
        return proc

    def start_all(self, names: Sequence[str] = NODE_NAMES) -> None:
        for name in names:
            self.start(name)

    def kill(self, name: str) -> None:
        """kill -9 one node (fault injection)."""
        proc = self.procs[name]
        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=10)

    def dead(self) -> list[str]:
        return [n for n, p in self.procs.items() if p.poll() is not None]

    def stop(self, timeout: float = 10.0) -> dict[str, int | None]:
        """SIGTERM every node (the dialogue first, the memory last), then SIGKILL
        what is still running after ``timeout``; the exit codes."""
        order = [n for n in reversed(NODE_NAMES) if n in self.procs]
        for name in order:
            if self.procs[name].poll() is None:
                self.procs[name].send_signal(signal.SIGTERM)
        deadline = time.monotonic() + timeout
        codes: dict[str, int | None] = {}
        for name in order:
            proc = self.procs[name]
            try:
                codes[name] = proc.wait(timeout=max(0.1, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                proc.kill()
                codes[name] = proc.wait()
        return codes
