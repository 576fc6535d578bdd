"""Learned tables kept with the memory (the tracking learner's Q-table).

A table is a list of rows of finite numbers, stored as JSON text beside a
free JSON object of metadata; a name holds one table, saving again replaces
it. Exports carry them (``policies``), so a backup keeps what was learned.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from typing import Any

from sqlalchemy import select
from sqlalchemy.orm import Session

from teachbot.knowledge.schema import Policy
from teachbot.knowledge.store.errors import KnowledgeStoreError
from teachbot.knowledge.store.graph import Clock
from teachbot.knowledge.store.records import iso

#: Largest table kept (cells): a tracking Q-table is a few thousand.
MAX_CELLS = 1_000_000
#: Longest policy name (the column's width).
MAX_POLICY_NAME = 64


def check_name(name: Any) -> str:
    if not isinstance(name, str) or not name.strip() or len(name) > MAX_POLICY_NAME:
        raise KnowledgeStoreError(
            f"policy name must be a non-empty text of at most {MAX_POLICY_NAME} characters, "
            f"got {name!r}"
        )
    return name.strip()


def check_table(table: Any) -> list[list[float]]:
    """``table`` as a list of rows of floats, or a clear error."""
    if isinstance(table, str | bytes) or not isinstance(table, Sequence) or not table:
        raise KnowledgeStoreError(
            f"policy table must be a non-empty list of rows of numbers, got {type(table).__name__}"
        )
    rows: list[list[float]] = []
    cells = 0
    for index, row in enumerate(table):
        if isinstance(row, str | bytes) or not isinstance(row, Sequence):
            raise KnowledgeStoreError(
                f"policy table row {index} must be a list of numbers, got {type(row).__name__}"
            )
        values = []
        for value in row:
            if isinstance(value, bool) or not isinstance(value, int | float):
                raise KnowledgeStoreError(
                    f"policy table row {index} holds {value!r}; only finite numbers are kept"
                )
            if not math.isfinite(value):
                raise KnowledgeStoreError(
                    f"policy table row {index} holds {value!r}; only finite numbers are kept"
                )
            values.append(float(value))
        cells += len(values)
        rows.append(values)
    if cells > MAX_CELLS:
        raise KnowledgeStoreError(f"policy table has {cells} cells; at most {MAX_CELLS} are kept")
    return rows


def check_meta(meta: Any) -> dict[str, Any]:
    if meta is None:
        return {}
    if not isinstance(meta, Mapping):
        raise KnowledgeStoreError(f"policy meta must be a mapping, got {type(meta).__name__}")
    try:
        return json.loads(json.dumps(dict(meta), allow_nan=False))
    except (TypeError, ValueError) as exc:
        raise KnowledgeStoreError(f"policy meta must be plain JSON data: {exc}") from exc


def save(
    session: Session,
    clock: Clock,
    name: str,
    table: Sequence[Sequence[float]],
    meta: Mapping[str, Any] | None,
    *,
    at: Any = None,
) -> None:
    """Store (or replace) the table ``name``."""
    name, rows, extra = check_name(name), check_table(table), check_meta(meta)
    record = session.get(Policy, name)
    if record is None:
        record = Policy(name=name)
        session.add(record)
    record.table_json = json.dumps(rows)
    record.meta_json = json.dumps(extra, ensure_ascii=False)
    record.updated_at = at or clock()
    session.flush()


def load(session: Session, name: str) -> tuple[list[list[float]], dict[str, Any]] | None:
    record = session.get(Policy, name)
    if record is None:
        return None
    return json.loads(record.table_json), json.loads(record.meta_json or "{}")


def export_all(session: Session) -> list[dict[str, Any]]:
    return [
        {
            "name": p.name,
            "table": json.loads(p.table_json),
            "meta": json.loads(p.meta_json or "{}"),
            "updated_at": iso(p.updated_at),
        }
        for p in session.scalars(select(Policy).order_by(Policy.name))
    ]
