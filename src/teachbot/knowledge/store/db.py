"""The connection: one SQLAlchemy engine, its transactions and SQLite's behaviour.

SQLite (the default, a file) runs in WAL mode with foreign keys on. Python's
``sqlite3`` module does not open a transaction before DDL, so the engine
emits ``BEGIN`` itself (the SQLAlchemy "pysqlite serializable" recipe): a
schema upgrade is then all-or-nothing like every other step.

Before the engine touches an SQLite file, :func:`preflight_sqlite` looks at it
through a read-only connection: a file that is not SQLite, fails
``PRAGMA quick_check`` or holds another application's tables is refused
with a clear error and is not written into (not even the WAL switch).
"""

from __future__ import annotations

import os
import sqlite3
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from sqlalchemy import Engine, create_engine, event
from sqlalchemy.engine import URL, make_url
from sqlalchemy.exc import ArgumentError, DBAPIError
from sqlalchemy.orm import Session, sessionmaker

from teachbot.knowledge.store.errors import (
    DamagedMemoryError,
    ForeignDatabaseError,
    KnowledgeStoreError,
    ReadOnlyMemoryError,
)

ACCEPTED_URLS = (
    "sqlite:///path/to/memory.db (a file), sqlite:// (in memory, lost at exit), "
    "postgresql+psycopg://user@host/dbname"
)
_SQLITE_HEADER = b"SQLite format 3\x00"
#: Tables that make a database teachbot's (any version).
TEACHBOT_TABLES = frozenset(
    {
        "schema_version",
        "concepts",
        "concept_parents",
        "concept_properties",
        "words",
        "places",
        "objects",
        "learning_events",
        "policies",
    }
)
#: The first prototype's flat layout (version 1).
VERSION_1_TABLES = frozenset({"schema_version", "objects", "words"})
VERSION_1_OBJECT_COLUMNS = frozenset({"id", "name", "colour", "shape", "place"})


def parse_url(url: Any) -> URL:
    """The SQLAlchemy URL of ``url``, or a :class:`KnowledgeStoreError` saying what is accepted."""
    if not isinstance(url, str) or not url.strip():
        raise KnowledgeStoreError(
            f"database URL must be a non-empty string, got {url!r}; accepted: {ACCEPTED_URLS}"
        )
    try:
        parsed = make_url(url)
    except ArgumentError:
        raise KnowledgeStoreError(
            f"{url!r} is not a database URL; accepted: {ACCEPTED_URLS}"
        ) from None
    return parsed


def shown(url: str | URL) -> str:
    """A URL as it may be printed: the password masked."""
    try:
        return (make_url(url) if isinstance(url, str) else url).render_as_string(hide_password=True)
    except ArgumentError:
        return "<not a URL>"


def sqlite_file(parsed: URL) -> Path | None:
    """The file behind an SQLite URL, or None (memory, ``file:`` URIs, other backends)."""
    database = parsed.database
    if parsed.get_backend_name() != "sqlite" or not database or database == ":memory:":
        return None
    if database.startswith("file:"):
        return None
    return Path(database).expanduser()


def _tables_and_check(path: Path) -> tuple[list[str], set[str], set[str]]:
    """(quick_check problems, table names, columns of ``objects``) read without writing."""
    try:
        con = sqlite3.connect(f"{path.resolve().as_uri()}?mode=ro", uri=True)
    except sqlite3.OperationalError:
        return [], set(), set()  # cannot open read-only (no -shm yet ...): the engine tells
    try:
        rows = [str(r[0]) for r in con.execute("PRAGMA quick_check")]
        problems = [] if rows == ["ok"] else rows
        tables = {
            str(r[0])
            for r in con.execute(
                "SELECT name FROM sqlite_master WHERE type = 'table' AND name NOT LIKE 'sqlite_%'"
            )
        }
        columns = (
            {str(r[1]) for r in con.execute("PRAGMA table_info(objects)")}
            if "objects" in tables
            else set()
        )
        return problems, tables, columns
    except sqlite3.OperationalError as exc:
        if "locked" in str(exc) or "unable to open" in str(exc):
            return [], set(), set()  # busy or unreadable as read-only: the engine decides
        return [str(exc)], set(), set()
    except sqlite3.DatabaseError as exc:  # "database disk image is malformed" ...
        return [str(exc)], set(), set()
    finally:
        con.close()


def is_teachbot(tables: set[str], object_columns: set[str]) -> bool:
    """True for an empty database or one whose tables are teachbot's (any version)."""
    if not tables or {"concepts", "schema_version"} <= tables:
        return True
    if "objects" in tables and tables <= VERSION_1_TABLES:
        return object_columns <= VERSION_1_OBJECT_COLUMNS
    return False


def preflight_sqlite(path: Path, url_shown: str) -> None:
    """Refuse a file that is not SQLite, is damaged, or is another application's.

    Raises
    ------
    KnowledgeStoreError
        The file is not an SQLite database.
    DamagedMemoryError
        ``PRAGMA quick_check`` finds damage.
    ForeignDatabaseError
        The database has tables and none of them is teachbot's.
    """
    if not path.is_file() or path.stat().st_size == 0:
        return
    with path.open("rb") as handle:
        header = handle.read(len(_SQLITE_HEADER))
    if header != _SQLITE_HEADER:
        raise KnowledgeStoreError(
            f"cannot open the knowledge database {url_shown!r}: the file is not an SQLite "
            f"database (it does not start with the SQLite header); accepted: {ACCEPTED_URLS}"
        )
    problems, tables, columns = _tables_and_check(path)
    if problems:
        raise DamagedMemoryError(
            f"cannot open the knowledge database {url_shown!r}: the file is damaged "
            f"(PRAGMA quick_check: {'; '.join(problems[:3])}). Nothing was written into it. "
            "Save what is readable with KnowledgeStore.salvage_export(url, path), then start "
            "a new memory and import the salvaged file",
            problems,
        )
    if not is_teachbot(tables, columns):
        raise ForeignDatabaseError(foreign_message(url_shown, tables))


def foreign_message(url_shown: str, tables: set[str]) -> str:
    listed = ", ".join(sorted(tables)[:8]) + (" ..." if len(tables) > 8 else "")
    return (
        f"refusing to use {url_shown!r} as the robot's memory: it holds another "
        f"application's tables ({listed}) and none of teachbot's; nothing was added to it. "
        "Point --db at a new file or at a teachbot memory"
    )


def read_only_reason(path: Path) -> str | None:
    """Why the SQLite file at ``path`` can only be read, or None when it can be written.

    A read-only file system (``ST_RDONLY``), or a file or folder this user may
    not write (SQLite needs the folder for its WAL and journal files).
    """
    folder = path.parent
    try:
        if os.statvfs(folder).f_flag & os.ST_RDONLY:
            return f"its folder {str(folder)!r} is on a read-only file system"
    except OSError:
        return None
    if path.exists() and not os.access(path, os.W_OK):
        return f"this user may not write the file {str(path)!r}"
    if not os.access(folder, os.W_OK | os.X_OK):
        return f"this user may not write in its folder {str(folder)!r}"
    return None


def _read_only_connector(path: Path, immutable: bool) -> Any:
    # A WAL database opens read-only only while its -shm file exists, or as
    # "immutable" (safe on a read-only file system: nobody can change it there).
    uri = f"{path.resolve().as_uri()}?mode=ro" + ("&immutable=1" if immutable else "")

    def connect() -> sqlite3.Connection:
        return sqlite3.connect(uri, uri=True, check_same_thread=False)

    return connect


def _install_sqlite_behaviour(engine: Engine, *, read_only: bool = False) -> None:
    @event.listens_for(engine, "connect")
    def _on_connect(dbapi_connection: Any, _record: Any) -> None:
        # We emit BEGIN ourselves (below), so DDL is transactional too.
        dbapi_connection.isolation_level = None
        cursor = dbapi_connection.cursor()
        cursor.execute("PRAGMA foreign_keys=ON")
        if not read_only:
            cursor.execute("PRAGMA journal_mode=WAL")
        cursor.execute("PRAGMA busy_timeout=5000")
        cursor.close()

    @event.listens_for(engine, "begin")
    def _on_begin(connection: Any) -> None:
        # A step that may write takes the write lock at once (IMMEDIATE): a
        # deferred transaction that reads first and writes later fails with
        # "database is locked" at once, without waiting, when another process
        # wrote in between (SQLite's WAL snapshot rule).
        immediate = connection.get_execution_options().get("teachbot_write", False)
        immediate = immediate and not read_only  # a read-only file takes no write lock
        connection.exec_driver_sql("BEGIN IMMEDIATE" if immediate else "BEGIN")


class Database:
    """One engine and the session handling of the store.

    Parameters
    ----------
    url : str
        SQLAlchemy URL (see :data:`ACCEPTED_URLS`).
    """

    def __init__(self, url: str) -> None:
        parsed = parse_url(url)
        self.url = url
        self.shown_url = shown(parsed)
        path = sqlite_file(parsed)
        #: why this memory can only be read (None: it can be written)
        self.read_only: str | None = None
        if path is not None:
            if path.is_dir():
                raise KnowledgeStoreError(
                    f"cannot open the knowledge database {self.shown_url!r}: it is a folder"
                )
            try:
                path.parent.mkdir(parents=True, exist_ok=True)
            except OSError as exc:
                raise KnowledgeStoreError(
                    f"cannot open the knowledge database {self.shown_url!r}: cannot create "
                    f"its folder {str(path.parent)!r} ({exc.strerror or exc})"
                ) from exc
            preflight_sqlite(path, self.shown_url)
            self.read_only = read_only_reason(path)
            if self.read_only and not path.is_file():
                raise KnowledgeStoreError(
                    f"cannot create the knowledge database {self.shown_url!r}: "
                    f"{self.read_only}; point --db at a folder this user can write"
                )
        try:
            if self.read_only and path is not None:
                immutable = "read-only file system" in self.read_only
                self.engine = create_engine(
                    "sqlite://", creator=_read_only_connector(path, immutable)
                )
            else:
                self.engine = create_engine(parsed)
        except Exception as exc:  # sqlalchemy.exc.ArgumentError, missing driver ...
            raise KnowledgeStoreError(
                f"cannot use database URL {self.shown_url!r}: {exc}; accepted: {ACCEPTED_URLS}"
            ) from exc
        if self.engine.dialect.name == "sqlite":
            _install_sqlite_behaviour(self.engine, read_only=self.read_only is not None)
        self._sessions = sessionmaker(self.engine, expire_on_commit=False)
        self._active: Session | None = None

    @property
    def dialect(self) -> str:
        return self.engine.dialect.name

    @contextmanager
    def transaction(self) -> Iterator[Session]:
        """One atomic step: every update inside commits together or not at all.

        Nested calls join the outer transaction.
        """
        if self._active is not None:
            yield self._active
            return
        session = self._sessions()
        self._active = session
        try:
            with session.begin():
                session.connection(execution_options={"teachbot_write": True})
                yield session
        except DBAPIError as exc:
            if self.read_only and "readonly" in str(exc.orig).replace("-", ""):
                raise ReadOnlyMemoryError(
                    f"the memory {self.shown_url!r} can only be read ({self.read_only}): "
                    "nothing new was kept; everything learned before is still there"
                ) from exc
            raise
        finally:
            self._active = None
            session.close()

    @contextmanager
    def read(self) -> Iterator[Session]:
        """A session for reading (the open transaction's, if one is open)."""
        if self._active is not None:
            yield self._active
            return
        with self._sessions() as session:
            yield session

    def close(self) -> None:
        """Release the connection pool (the file stays)."""
        self.engine.dispose()


__all__ = ["ACCEPTED_URLS", "Database", "ForeignDatabaseError", "parse_url", "shown"]
