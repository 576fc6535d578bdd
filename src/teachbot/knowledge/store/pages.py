"""Rows read straight from SQLite's table leaf pages, for a salvage.

When a damaged interior (or root) page hides a table's rows from every query,
its leaf pages are usually intact. This reads the file as the SQLite file
format describes it (https://www.sqlite.org/fileformat2.html: the 100-byte
header, b-tree page headers, cells, varints, record serial types, overflow
chains), takes every table leaf page that is not on the freelist (freed pages
keep deleted rows, which must not come back), decodes its records and gives
each page to the one table whose columns (count, types, NOT NULL) its records
fit. A page that fits several tables, or none, is left out.
"""

from __future__ import annotations

import sqlite3
import struct
from dataclasses import dataclass
from pathlib import Path
from typing import Any

_LEAF_TABLE = 0x0D


@dataclass(frozen=True)
class Column:
    name: str
    affinity: str  # "int", "text", "real", "any"
    notnull: bool
    rowid_alias: bool  # INTEGER PRIMARY KEY: the record holds NULL, the value is the rowid


def _affinity(declared: str) -> str:
    kind = declared.upper()
    if "INT" in kind:
        return "int"
    if any(t in kind for t in ("CHAR", "TEXT", "CLOB")):
        return "text"
    if any(t in kind for t in ("REAL", "FLOA", "DOUB")):
        return "real"
    return "any"  # BLOB, NUMERIC (SQLAlchemy's DATETIME text, BOOLEAN 0/1)


def table_columns(con: sqlite3.Connection, table: str) -> list[Column]:
    """The columns of ``table`` from the schema (page 1), in stored order."""
    info = list(con.execute(f"PRAGMA table_info({table})"))  # our own table names
    keys = [row for row in info if row[5]]
    return [
        Column(
            name=row[1],
            affinity=_affinity(row[2] or ""),
            notnull=bool(row[3]) or bool(row[5]),
            rowid_alias=len(keys) == 1 and row[5] == 1 and (row[2] or "").upper() == "INTEGER",
        )
        for row in info
    ]


def _varint(data: bytes, at: int) -> tuple[int, int]:
    value = 0
    for i in range(8):
        byte = data[at + i]
        value = (value << 7) | (byte & 0x7F)
        if byte < 0x80:
            return value, at + i + 1
    return (value << 8) | data[at + 8], at + 9


def _value(serial: int, data: bytes, at: int) -> tuple[Any, int]:
    sizes = {1: 1, 2: 2, 3: 3, 4: 4, 5: 6, 6: 8}
    if serial == 0:
        return None, at
    if serial in sizes:
        size = sizes[serial]
        return int.from_bytes(data[at : at + size], "big", signed=True), at + size
    if serial == 7:
        return struct.unpack(">d", data[at : at + 8])[0], at + 8
    if serial in (8, 9):
        return serial - 8, at
    if serial >= 12:
        size = (serial - 12) // 2
        raw = data[at : at + size]
        if len(raw) != size:
            raise ValueError("record runs past its payload")
        return (raw.decode("utf-8") if serial % 2 else raw), at + size
    raise ValueError(f"reserved serial type {serial}")


def _record(payload: bytes) -> list[Any]:
    header_size, at = _varint(payload, 0)
    serials = []
    while at < header_size:
        serial, at = _varint(payload, at)
        serials.append(serial)
    values, at = [], header_size
    for serial in serials:
        value, at = _value(serial, payload, at)
        values.append(value)
    return values


class FileReader:
    """The pages of one SQLite file, read once."""

    def __init__(self, path: Path) -> None:
        self.data = path.read_bytes()
        size = int.from_bytes(self.data[16:18], "big")
        self.page_size = 65536 if size == 1 else size
        self.usable = self.page_size - self.data[20]
        self.pages = len(self.data) // self.page_size
        self.free = self._freelist()

    def page(self, number: int) -> bytes:
        start = (number - 1) * self.page_size
        return self.data[start : start + self.page_size]

    def _freelist(self) -> set[int]:
        free: set[int] = set()
        trunk = int.from_bytes(self.data[32:36], "big")
        while 0 < trunk <= self.pages and trunk not in free:
            free.add(trunk)
            page = self.page(trunk)
            count = int.from_bytes(page[4:8], "big")
            for i in range(min(count, (self.usable - 8) // 4)):
                free.add(int.from_bytes(page[8 + 4 * i : 12 + 4 * i], "big"))
            trunk = int.from_bytes(page[0:4], "big")
        return free

    def _payload(self, page: bytes, at: int, size: int) -> bytes:
        limit = self.usable - 35
        if size <= limit:
            return page[at : at + size]
        least = (self.usable - 12) * 32 // 255 - 23
        local = least + (size - least) % (self.usable - 4)
        local = local if local <= limit else least
        parts = [page[at : at + local]]
        following = int.from_bytes(page[at + local : at + local + 4], "big")
        remaining, seen = size - local, set()
        while remaining > 0 and 0 < following <= self.pages and following not in seen:
            seen.add(following)
            overflow = self.page(following)
            chunk = overflow[4 : 4 + min(remaining, self.usable - 4)]
            parts.append(chunk)
            remaining -= len(chunk)
            following = int.from_bytes(overflow[0:4], "big")
        if remaining > 0:
            raise ValueError("overflow chain broken")
        return b"".join(parts)

    def leaf_rows(self, number: int) -> list[tuple[int, list[Any]]]:
        """(rowid, values) of every cell of a table leaf page; [] for other pages."""
        page = self.page(number)
        head = 100 if number == 1 else 0
        if page[head] != _LEAF_TABLE:
            return []
        cells = int.from_bytes(page[head + 3 : head + 5], "big")
        rows = []
        for i in range(cells):
            pointer = int.from_bytes(page[head + 8 + 2 * i : head + 10 + 2 * i], "big")
            size, at = _varint(page, pointer)
            rowid, at = _varint(page, at)
            rows.append((rowid, _record(self._payload(page, at, size))))
        return rows


def _fits(values: list[Any], columns: list[Column]) -> bool:
    if len(values) > len(columns):
        return False
    values = values + [None] * (len(columns) - len(values))  # columns added later
    for value, column in zip(values, columns, strict=True):
        if column.rowid_alias:
            if value is not None:
                return False
            continue
        if value is None:
            if column.notnull:
                return False
        elif column.affinity == "int" and not isinstance(value, int):
            return False
        elif column.affinity == "text" and not isinstance(value, str):
            return False
        elif column.affinity == "real" and not isinstance(value, int | float):
            return False
    return True


def scan_tables(
    path: Path, schemas: dict[str, list[Column]]
) -> tuple[dict[str, dict[int, dict[str, Any]]], int]:
    """Rows of the tables in ``schemas`` found on live leaf pages, by rowid.

    Returns
    -------
    rows : dict
        ``table -> rowid -> {column: value}``.
    skipped : int
        Leaf pages that fit no table or more than one (left out).
    """
    reader = FileReader(path)
    found: dict[str, dict[int, dict[str, Any]]] = {table: {} for table in schemas}
    skipped = 0
    for number in range(1, reader.pages + 1):
        if number in reader.free:
            continue
        try:
            cells = reader.leaf_rows(number)
        except (ValueError, IndexError, UnicodeDecodeError, struct.error):
            skipped += 1
            continue
        if not cells:
            continue
        fits = [
            table
            for table, columns in schemas.items()
            if all(_fits(values, columns) for _rowid, values in cells)
        ]
        if len(fits) != 1:
            skipped += 1
            continue
        columns = schemas[fits[0]]
        for rowid, values in cells:
            values = values + [None] * (len(columns) - len(values))
            found[fits[0]][rowid] = {
                c.name: (rowid if c.rowid_alias else v)
                for c, v in zip(columns, values, strict=True)
            }
    return found, skipped
