"""Reading what is left of a damaged SQLite memory into an export.

The file is opened read-only with :mod:`sqlite3` (no SQLAlchemy, no
migration, no seeding: nothing is written into it). Each table is read row by
row; where a damaged page stops a scan, the rows after it are tried by rowid,
and if the damage is in an interior or root page (which hides every row
below it from queries), the table's rows are read from its leaf pages
directly (:mod:`.pages`). So one bad page costs only the rows on it. Rows
that point at a lost row (a word whose concept is unreadable) are dropped and
counted. The result is a
normal export that :meth:`KnowledgeStore.import_json` takes into a new memory.
"""

from __future__ import annotations

import json
import sqlite3
from collections.abc import Iterator
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import msgspec

from teachbot.knowledge.schema import SCHEMA_VERSION
from teachbot.knowledge.store import pages
from teachbot.knowledge.store.errors import KnowledgeStoreError
from teachbot.knowledge.store.records import EXPORT_FORMAT
from teachbot.knowledge.store.validation import SECTIONS, PropertyIn, WordIn

#: How far past the last readable rowid a scan looks for more rows.
ROWID_PROBE = 5000


@dataclass
class SalvageReport:
    """What a salvage read, lost and dropped, per table."""

    read: dict[str, int] = field(default_factory=dict)
    unreadable: dict[str, list[str]] = field(default_factory=dict)
    dropped: dict[str, int] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        return {"read": self.read, "unreadable": self.unreadable, "dropped": self.dropped}


def _time(value: Any) -> str | None:
    if value is None:
        return None
    try:
        moment = datetime.fromisoformat(str(value))
    except ValueError:
        return None
    if moment.tzinfo is None:
        moment = moment.replace(tzinfo=UTC)
    return moment.astimezone(UTC).isoformat()


class _LeafScan:
    """The page-level fallback (:mod:`.pages`), run at most once per file."""

    def __init__(self, con: sqlite3.Connection, path: Path, tables: set[str]) -> None:
        self.path = path
        self.schemas = {
            t: pages.table_columns(con, t) for t in sorted(tables) if not t.startswith("sqlite_")
        }
        self.found: dict[str, dict[int, dict[str, Any]]] | None = None

    def rows(self, table: str) -> dict[int, dict[str, Any]]:
        if self.found is None:
            try:
                self.found, _skipped = pages.scan_tables(self.path, self.schemas)
            except (OSError, ValueError, IndexError):
                self.found = {}
        return self.found.get(table, {})


def _rows(
    con: sqlite3.Connection,
    table: str,
    columns: str,
    report: SalvageReport,
    leaves: _LeafScan | None = None,
) -> list[tuple]:
    """Every readable row of ``table`` (rowid first), scanning past damaged pages:
    first by query, then rowid by rowid, then from the leaf pages themselves."""
    # table and columns are this module's own constants, never user text
    rows: list[tuple] = []
    errors: list[str] = []
    last = 0
    try:
        for row in con.execute(f"SELECT rowid, {columns} FROM {table} ORDER BY rowid"):
            rows.append(row)
            last = row[0]
    except sqlite3.DatabaseError as exc:
        errors.append(f"scan stopped after rowid {last}: {exc}")
        misses = 0
        rowid = last
        while misses < ROWID_PROBE:
            rowid += 1
            try:
                row = con.execute(
                    f"SELECT rowid, {columns} FROM {table} WHERE rowid = ?",
                    (rowid,),
                ).fetchone()
            except sqlite3.DatabaseError:
                row = None
            if row is None:
                misses += 1
                continue
            misses = 0
            rows.append(row)
        if leaves is not None:
            have = {row[0] for row in rows}
            names = [c.strip() for c in columns.split(",")]
            extra = [
                (rowid, *(values.get(n) for n in names))
                for rowid, values in sorted(leaves.rows(table).items())
                if rowid not in have
            ]
            rows.extend(extra)
            errors.append(f"{len(extra)} more rows read from the table's leaf pages")
    report.read[table] = len(rows)
    if errors:
        report.unreadable[table] = errors
    return rows


def _drop(report: SalvageReport, table: str) -> None:
    report.dropped[table] = report.dropped.get(table, 0) + 1


def _keep(rows: list[tuple], ok: Iterator[bool] | Any, report: SalvageReport, table: str) -> list:
    kept = []
    for row, good in zip(rows, ok, strict=True):
        if good:
            kept.append(row)
        else:
            _drop(report, table)
    return kept


def read_damaged(path: Path) -> tuple[dict[str, Any], SalvageReport]:
    """The readable part of the SQLite memory at ``path`` as export data, and a report.

    Raises
    ------
    KnowledgeStoreError
        The file is missing or not even its table list can be read.
    """
    if not path.is_file():
        raise KnowledgeStoreError(f"cannot salvage {str(path)!r}: no such file")
    report = SalvageReport()
    con = sqlite3.connect(f"{path.resolve().as_uri()}?mode=ro", uri=True)
    try:
        tables = {r[0] for r in con.execute("SELECT name FROM sqlite_master WHERE type = 'table'")}
    except sqlite3.DatabaseError as exc:
        con.close()
        raise KnowledgeStoreError(
            f"cannot salvage {str(path)!r}: not even the table list is readable ({exc})"
        ) from exc
    try:
        data = _assemble(con, tables, report, _LeafScan(con, path, tables))
    finally:
        con.close()
    return _well_formed(data, report), report


def _fits(record: Any, cls: type[msgspec.Struct]) -> bool:
    try:
        msgspec.convert(record, cls)
    except (msgspec.ValidationError, TypeError):
        return False
    return True


def _well_formed(data: dict[str, Any], report: SalvageReport) -> dict[str, Any]:
    """``data`` without the records a damaged page garbled (a null name, a kind
    the store does not know), so the export imports: rows decoded from a bad
    leaf page can be readable yet wrong. Links to a dropped record go too."""
    for concept in data["concepts"]:
        for key, cls, table in (("words", WordIn, "words"),
                                ("properties", PropertyIn, "concept_properties")):
            good = [r for r in concept[key] if _fits(r, cls)]
            for _ in range(len(concept[key]) - len(good)):
                _drop(report, table)
            concept[key] = good
    for section, cls in SECTIONS.items():
        good = [r for r in data[section] if _fits(r, cls)]
        for _ in range(len(data[section]) - len(good)):
            _drop(report, section)
        data[section] = good
    names = {c["name"] for c in data["concepts"]}
    for concept in data["concepts"]:
        concept["parents"] = [p for p in concept["parents"] if p in names]
    kept = [o for o in data["objects"] if o["type"] in names]
    for _ in range(len(data["objects"]) - len(kept)):
        _drop(report, "objects")
    data["objects"] = kept
    places = {p["name"] for p in data["places"]}
    for place in data["places"]:
        if place["parent"] not in places:
            place["parent"] = None
    for obj in data["objects"]:
        if obj["place"] not in places:
            obj["place"] = obj["place_source"] = obj["place_at"] = None
    return data


def _read(leaves, con, tables, table, columns, report) -> list[tuple]:
    if table not in tables:
        report.unreadable[table] = ["table missing"]
        return []
    return _rows(con, table, columns, report, leaves)


def _assemble(
    con: sqlite3.Connection, tables: set[str], report: SalvageReport, leaves: _LeafScan
) -> dict[str, Any]:
    concepts = _read(
        leaves, con, tables, "concepts", "id, name, kind, origin, created_at, created_by", report
    )
    arcs = _read(leaves, con, tables, "concept_parents", "child_id, parent_id", report)
    props = _read(
        leaves, con, tables, "concept_properties", "concept_id, key, value, origin", report
    )
    words = _read(
        leaves,
        con,
        tables,
        "words",
        "concept_id, text, language, form, is_synonym, origin, learned_at, learned_from",
        report,
    )
    entries: dict[int, dict[str, Any]] = {}
    for _rowid, cid, name, kind, origin, created_at, created_by in concepts:
        entries[cid] = {
            "name": name,
            "kind": kind,
            "origin": origin,
            "created_at": _time(created_at),
            "created_by": created_by,
            "parents": [],
            "properties": [],
            "words": [],
        }
    for _rowid, child, parent in _keep(
        arcs, (a[1] in entries and a[2] in entries for a in arcs), report, "concept_parents"
    ):
        entries[child]["parents"].append(entries[parent]["name"])
    for _rowid, cid, key, value, origin in _keep(
        props, (p[1] in entries for p in props), report, "concept_properties"
    ):
        entries[cid]["properties"].append({"key": key, "value": value, "origin": origin})
    for _rowid, cid, text_, language, form, synonym, origin, learned_at, learned_from in _keep(
        words, (w[1] in entries for w in words), report, "words"
    ):
        entries[cid]["words"].append(
            {
                "text": text_,
                "language": language,
                "form": form,
                "is_synonym": bool(synonym),
                "origin": origin,
                "learned_at": _time(learned_at),
                "learned_from": learned_from,
            }
        )
    for entry in entries.values():
        entry["parents"].sort()
    places_rows = _read(leaves, con, tables, "places", "id, name, level, parent_id, origin", report)
    place_names = {row[1]: row[2] for row in places_rows}
    places = [
        {
            "name": name,
            "level": level,
            "origin": origin,
            "parent": place_names.get(parent),
        }
        for _rowid, _pid, name, level, parent, origin in places_rows
    ]
    objects_rows = _read(
        leaves,
        con,
        tables,
        "objects",
        "id, concept_id, colour, shape, size, appearance_ref, origin, first_seen_at, "
        "last_seen_at, place_id, place_source, place_at, taught_by",
        report,
    )
    objects = []
    for row in objects_rows:
        (
            _rowid,
            oid,
            cid,
            colour,
            shape,
            size,
            ref,
            origin,
            first,
            last,
            pid,
            source,
            at,
            taught_by,
        ) = row
        if cid not in entries:
            _drop(report, "objects")
            continue
        objects.append(
            {
                "id": oid,
                "type": entries[cid]["name"],
                "colour": colour,
                "shape": shape,
                "size": size,
                "appearance_ref": ref,
                "origin": origin,
                "first_seen_at": _time(first),
                "last_seen_at": _time(last),
                "place": place_names.get(pid),
                "place_source": source if pid in place_names else None,
                "place_at": _time(at) if pid in place_names else None,
                "taught_by": taught_by,
            }
        )
    events = [
        {"at": _time(at), "speaker": speaker, "kind": kind, "summary": summary}
        for _rowid, at, speaker, kind, summary in _read(
            leaves, con, tables, "learning_events", "at, speaker, kind, summary", report
        )
    ]
    policy_rows = (
        _read(leaves, con, tables, "policies", "name, table_json, meta_json, updated_at", report)
        if "policies" in tables
        else []
    )
    policies = []
    for _rowid, name, table_json, meta_json, updated_at in policy_rows:
        try:
            policies.append(
                {
                    "name": name,
                    "table": json.loads(table_json),
                    "meta": json.loads(meta_json or "{}"),
                    "updated_at": _time(updated_at),
                }
            )
        except ValueError:
            _drop(report, "policies")
    return {
        "format": EXPORT_FORMAT,
        "schema_version": SCHEMA_VERSION,
        "concepts": list(entries.values()),
        "places": places,
        "objects": objects,
        "events": events,
        "policies": policies,
    }
