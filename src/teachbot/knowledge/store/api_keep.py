"""The keeping part of the :class:`~teachbot.knowledge.store.KnowledgeStore` API:
export and import (:mod:`.transfer`), salvage (:mod:`.salvage`) and learned
tables (:mod:`.policies`)."""

from __future__ import annotations

import json
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from teachbot.io_atomic import atomic_write
from teachbot.knowledge.store import policies, salvage, transfer
from teachbot.knowledge.store.core import StoreCore
from teachbot.knowledge.store.db import parse_url, shown, sqlite_file
from teachbot.knowledge.store.errors import KnowledgeStoreError


class KeepingAPI(StoreCore):
    """Backups of the memory and what else it keeps."""

    def export_data(self) -> dict[str, Any]:
        """The whole memory as JSON-ready data (see :meth:`import_data`)."""
        with self._read() as session:
            return transfer.export_data(session)

    def export_json(self, path: str | Path | None = None) -> str:
        """The whole memory as a JSON text; also written to ``path`` if given.

        The file is replaced atomically (:func:`teachbot.io_atomic.atomic_write`):
        a failed write leaves an older backup at ``path`` intact.
        """
        payload = json.dumps(self.export_data(), ensure_ascii=False, indent=1)
        if path is not None:
            atomic_write(path, payload)
        return payload

    def import_data(self, data: Mapping[str, Any], *, replace: bool = False) -> dict[str, int]:
        """Load an export. ``replace`` empties the memory first (an exact restore);
        otherwise the export is merged in: what the memory lacks is added,
        importing the same export again changes nothing (see :mod:`.transfer`).

        Returns counts of what was added. The whole import is one transaction.

        Raises
        ------
        KnowledgeStoreError
            If ``data`` is not a teachbot memory export of a known version.
        ImportRefused
            If any record breaks the rules (all are listed); nothing is changed.
        """
        with self.transaction() as session:
            return transfer.import_data(
                session, self.clock, self._db.dialect, data, replace=replace
            )

    @staticmethod
    def salvage_export(url: str, path: str | Path) -> dict[str, Any]:
        """Write what is readable of a damaged SQLite memory to ``path`` as an export.

        The database is only read (read-only ``sqlite3``, no upgrade, no seeding);
        the export is written atomically. Import it into a new memory with
        :meth:`import_json`.

        Returns
        -------
        dict
            ``read`` (rows per table), ``unreadable`` (tables whose scan hit damage,
            with the error), ``dropped`` (rows pointing at lost rows).

        Raises
        ------
        KnowledgeStoreError
            Not an SQLite file URL, or nothing at all is readable.
        """
        file = sqlite_file(parse_url(url))
        if file is None:
            raise KnowledgeStoreError(
                f"salvage reads SQLite memory files only, got {shown(url)!r}; "
                "for a server database use its own dump tool"
            )
        data, report = salvage.read_damaged(file)
        atomic_write(path, json.dumps(data, ensure_ascii=False, indent=1))
        return report.to_dict()

    def save_policy(
        self,
        name: str,
        table: list[list[float]],
        meta: dict[str, Any] | None = None,
    ) -> None:
        """Keep a learned table (e.g. the tracking Q-table) under ``name``; replaces
        an older one. Exports carry it.

        Raises
        ------
        KnowledgeStoreError
            An empty name, a table that is not rows of finite numbers, meta that is
            not plain JSON data.
        """
        with self.transaction() as session:
            policies.save(session, self.clock, name, table, meta)

    def load_policy(self, name: str) -> tuple[list[list[float]], dict[str, Any]] | None:
        """The table and meta saved under ``name``, or None."""
        with self._read() as session:
            return policies.load(session, name)

    def import_json(self, source: str | Path, *, replace: bool = False) -> dict[str, int]:
        """:meth:`import_data` from a JSON text or a path to a JSON file."""
        raw = str(source)
        if not raw.lstrip().startswith("{"):
            raw = Path(source).read_text(encoding="utf-8")
        try:
            data = json.loads(raw)
        except json.JSONDecodeError as exc:
            raise KnowledgeStoreError(f"memory import: not valid JSON ({exc})") from exc
        return self.import_data(data, replace=replace)
