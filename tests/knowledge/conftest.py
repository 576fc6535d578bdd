"""A throwaway PostgreSQL server for the knowledge tests, and a ``store_url``
fixture that runs a test on SQLite and on PostgreSQL.

The server is a real PostgreSQL 15 cluster (Debian package ``postgresql``,
installed by ``make``) created with ``initdb`` in a temporary folder, started
with ``pg_ctl`` on a free port of 127.0.0.1 (and a Unix socket in the same
folder), and stopped at the end of the session. PostgreSQL refuses to run as
root, so as root the cluster belongs to the unprivileged user ``nobody``.
Each test gets a database of its own, dropped afterwards.
"""

from __future__ import annotations

import itertools
import os
import shutil
import socket
import subprocess
import tempfile
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import pytest

PG_VERSIONS = ("17", "16", "15", "14", "13")
USER = "robot"  # the cluster's superuser (trust authentication on 127.0.0.1 only)


def pg_bindir() -> Path:
    """The folder of ``initdb`` and ``pg_ctl`` (Debian keeps them out of PATH)."""
    for version in PG_VERSIONS:
        folder = Path(f"/usr/lib/postgresql/{version}/bin")
        if (folder / "initdb").is_file():
            return folder
    found = shutil.which("initdb")
    if found:
        return Path(found).resolve().parent
    raise RuntimeError(
        "PostgreSQL is not installed (no initdb); `make` installs the Debian package "
        "postgresql, or run: apt-get install postgresql"
    )


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@dataclass
class PgServer:
    """A running throwaway cluster."""

    port: int
    folder: Path
    _counter: itertools.count

    def url(self, database: str) -> str:
        return f"postgresql+psycopg://{USER}@127.0.0.1:{self.port}/{database}"

    def admin(self, sql: str) -> None:
        import psycopg

        with psycopg.connect(host="127.0.0.1", port=self.port, user=USER, dbname="postgres",
                             autocommit=True) as conn:
            conn.execute(sql)

    def new_database(self) -> str:
        name = f"t{next(self._counter)}"
        self.admin(f"CREATE DATABASE {name}")
        return name


def _as_owner(cmd: list[str]) -> list[str]:
    return ["runuser", "-u", "nobody", "--", *cmd] if os.geteuid() == 0 else cmd


@pytest.fixture(scope="session")
def pg_server() -> Iterator[PgServer]:
    bindir = pg_bindir()
    folder = Path(tempfile.mkdtemp(prefix="teachbot-pg-"))
    if os.geteuid() == 0:
        shutil.chown(folder, user="nobody")
    data, log, port = folder / "data", folder / "server.log", _free_port()
    subprocess.run(
        _as_owner([str(bindir / "initdb"), "-D", str(data), "-A", "trust", "-U", USER,
                   "-E", "UTF8", "--no-sync", "--locale=C"]),
        check=True, capture_output=True, cwd=folder,
    )
    options = (f"-c listen_addresses=127.0.0.1 -c port={port} -k {folder} "
               "-c fsync=off -c max_connections=60")
    subprocess.run(
        _as_owner([str(bindir / "pg_ctl"), "-D", str(data), "-o", options, "-l", str(log),
                   "-w", "-t", "60", "start"]),
        check=True, capture_output=True, cwd=folder,
    )
    try:
        yield PgServer(port, folder, itertools.count())
    finally:
        subprocess.run(
            _as_owner([str(bindir / "pg_ctl"), "-D", str(data), "-m", "immediate", "-w", "stop"]),
            capture_output=True, cwd=folder,
        )
        shutil.rmtree(folder, ignore_errors=True)


@pytest.fixture
def pg_url(pg_server: PgServer) -> Iterator[str]:
    """A fresh, empty PostgreSQL database for one test."""
    name = pg_server.new_database()
    yield pg_server.url(name)
    pg_server.admin(f"DROP DATABASE IF EXISTS {name} WITH (FORCE)")


@pytest.fixture(params=["sqlite", "postgresql"])
def store_url(request: pytest.FixtureRequest, tmp_path: Path) -> str:
    """A fresh memory's URL: an SQLite file, then a PostgreSQL database."""
    if request.param == "sqlite":
        return f"sqlite:///{tmp_path}/memory.db"
    return request.getfixturevalue("pg_url")
