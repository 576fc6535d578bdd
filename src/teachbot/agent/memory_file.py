"""The robot's memory as a file: export, import and salvage (``teachbot chat --export``,
``--import``, ``--salvage``).

Each function opens the knowledge store at ``url`` for the one job and closes it;
a problem comes back as :class:`OSError` (a file) or :class:`ValueError` (a URL,
a locked or damaged memory, a bad export), with a message naming what was wrong.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from teachbot.knowledge.store import KnowledgeStore

__all__ = ["MemoryExchange", "exchange_memory", "export_memory", "import_memory",
           "salvage_memory"]


@dataclass(frozen=True)
class MemoryExchange:
    """What :func:`exchange_memory` did: counts imported by kind, the exported JSON."""

    imported: dict[str, int] | None = None
    exported: str | None = None


def exchange_memory(url: str, *, import_from: str | Path | None = None, replace: bool = False,
                    export: bool = False, export_to: str | Path | None = None) -> MemoryExchange:
    """Import ``import_from`` (when given), then export (when ``export``; written to
    ``export_to`` when given), on one open memory: a throw-away memory (``sqlite://``)
    exports what was just imported into it."""
    with KnowledgeStore(url) as store:
        added = store.import_json(Path(import_from), replace=replace) if import_from else None
        text = None
        if export:
            text = store.export_json(Path(export_to)) if export_to else store.export_json()
        return MemoryExchange(added, text)


def export_memory(url: str, path: str | Path | None = None) -> str:
    """The whole memory as JSON text; also written atomically to ``path`` when given
    (a failed write leaves an older backup at ``path`` whole)."""
    with KnowledgeStore(url) as store:
        return store.export_json(Path(path)) if path is not None else store.export_json()


def import_memory(url: str, path: str | Path, *, replace: bool = False) -> dict[str, int]:
    """Merge the export in ``path`` into the memory (``replace``: replace it); the counts
    of what was added, by kind."""
    with KnowledgeStore(url) as store:
        return store.import_json(Path(path), replace=replace)


def salvage_memory(url: str, path: str | Path) -> dict[str, Any]:
    """Write what is readable of a damaged SQLite memory to ``path`` as an export
    (read-only); the report of what was read, unreadable or dropped."""
    return KnowledgeStore.salvage_export(url, Path(path))
