"""Issue 14 items 1-3, 5, 6, 10 as a before/after check: prints OK or FAIL per item.

Not collected by pytest (the tests are ``test_knowledge_safety.py``); it uses
only the store's old public API, so it runs on the commit before the fixes too.
Run as root for the real tmpfs (item 3)::

    PYTHONPATH=<checkout>/src .venv/bin/python tests/knowledge/reproduce_issue14.py
"""

from __future__ import annotations

import hashlib
import json
import sqlite3
import subprocess
import tempfile
from pathlib import Path

from teachbot.knowledge.store import KnowledgeStore


def report(name: str, ok: bool, detail: str = "") -> None:
    print(f"{'OK  ' if ok else 'FAIL'} {name} {detail}".rstrip())


def merge(store: KnowledgeStore) -> None:
    data = store.export_data()
    fresh = KnowledgeStore("sqlite://")
    fresh.import_data(data)
    report(
        "1 merge keeps a learned word of a known concept",
        fresh.concept_for_word("glorp", "en") == "ball",
    )
    before = store.counts()
    for _ in range(2):
        store.import_data(data)
    after = store.counts()
    report(
        "2 merge of own export twice changes nothing",
        before == after,
        f"(objects {before['objects']} -> {after['objects']}, "
        f"events {before['learning_events']} -> {after['learning_events']})",
    )


def full_disk(store: KnowledgeStore, tmp: Path) -> None:
    mount = tmp / "fs"
    mount.mkdir()
    if subprocess.run(
        ["mount", "-t", "tmpfs", "-o", "size=1m", "tmpfs", str(mount)],
        capture_output=True,
        check=False,
    ).returncode:
        report("3 full disk", False, "(not run: cannot mount a tmpfs here)")
        return
    try:
        backup = mount / "memory.json"
        store.export_json(backup)
        old = backup.read_bytes()
        for i in range(300):
            store.add_word(f"extra{i}", "en", "ball")
        with (mount / "fill").open("wb", buffering=0) as handle:
            try:
                while True:
                    handle.write(b"\0" * 4096)
            except OSError:
                pass
        try:
            store.export_json(backup)
        except OSError as exc:
            print(f"     export said: {exc}")
        try:
            json.loads(backup.read_bytes())
            valid = True
        except ValueError:
            valid = False
        report(
            "3 backup intact after an export on a full disk",
            backup.read_bytes() == old,
            f"(backup is valid JSON: {valid})",
        )
    finally:
        subprocess.run(["umount", str(mount)], check=False)


def damaged(tmp: Path) -> None:
    path = tmp / "m.db"
    store = KnowledgeStore(f"sqlite:///{path}")
    for i in range(40):
        store.add_concept(f"thing{i:03d}", parents=["toy"], words=[(f"wug{i:03d}", "en")])
    store.close()
    con = sqlite3.connect(path)
    con.execute("PRAGMA wal_checkpoint(TRUNCATE)")
    root = con.execute("SELECT rootpage FROM sqlite_master WHERE name='learning_events'")
    page, size = root.fetchone()[0], con.execute("PRAGMA page_size").fetchone()[0]
    con.close()
    with path.open("r+b") as handle:
        handle.seek((page - 1) * size)
        handle.write(b"\xff" * size)
    digest = hashlib.sha256(path.read_bytes()).hexdigest()
    try:
        KnowledgeStore(f"sqlite:///{path}").add_word("more", "en", "ball")
        said = "opened and learned into it"
    except ValueError as exc:
        said = f"ValueError: {str(exc)[:90]}"
    except Exception as exc:  # the traceback a user saw
        said = f"traceback {type(exc).__name__}"
    clear = said.startswith("ValueError") and "damaged" in said
    report(
        "5 damaged database refused clearly, file unchanged",
        clear and digest == hashlib.sha256(path.read_bytes()).hexdigest(),
        f"({said})",
    )


def foreign(tmp: Path) -> None:
    path = tmp / "invoices.db"
    con = sqlite3.connect(path)
    con.execute("CREATE TABLE invoices (id INTEGER PRIMARY KEY)")
    con.commit()
    con.close()
    try:
        KnowledgeStore(f"sqlite:///{path}").close()
        refused = False
    except ValueError:
        refused = True
    con = sqlite3.connect(path)
    tables = len(con.execute("SELECT name FROM sqlite_master WHERE type='table'").fetchall())
    con.close()
    report(
        "6 another application's database refused, no table added",
        refused and tables == 1,
        f"(tables now {tables})",
    )


BAD = {
    "unknown kind": {"concepts": [{"name": "x1", "kind": "spaceship"}]},
    "kind null": {"concepts": [{"name": "x2", "kind": None}]},
    "language klingon": {
        "concepts": [{"name": "x3", "kind": "type", "words": [{"text": "x", "language": "kl"}]}]
    },
    "empty name": {"concepts": [{"name": "", "kind": "type"}]},
    "numeric name": {"concepts": [{"name": "12345", "kind": "type"}]},
    "100,000-character word": {
        "concepts": [
            {"name": "x4", "kind": "type", "words": [{"text": "w" * 100_000, "language": "en"}]}
        ]
    },
    "duplicate word": {
        "concepts": [
            {
                "name": "x5",
                "kind": "type",
                "words": [{"text": "dup", "language": "en"}, {"text": "dup", "language": "en"}],
            }
        ]
    },
    "is-a cycle": {
        "concepts": [
            {"name": "a1", "kind": "type", "parents": ["b1"]},
            {"name": "b1", "kind": "type", "parents": ["a1"]},
        ]
    },
    "place cycle": {"places": [{"name": "p1", "parent": "p2"}, {"name": "p2", "parent": "p1"}]},
    "colour as an object": {"objects": [{"type": "ball", "colour": {"r": 255}}]},
}


def bad_imports(version: int) -> None:
    for label, sections in BAD.items():
        target = KnowledgeStore("sqlite://")
        before = target.counts()
        data = {"format": "teachbot-memory", "schema_version": version, **sections}
        try:
            target.import_data(data)
            said = "accepted"
        except ValueError:
            said = "refused"
        except Exception as exc:
            said = f"traceback {type(exc).__name__}"
        report(
            f"10 import with {label} refused, nothing changed",
            said == "refused" and target.counts() == before,
            f"({said})",
        )


def main() -> None:
    tmp = Path(tempfile.mkdtemp())
    store = KnowledgeStore("sqlite://")
    store.add_word("glorp", "en", "ball", speaker="Sara")
    store.add_place("table", parent="kitchen")
    store.record_object("ball", colour="red", shape="circle", place="table")
    merge(store)
    full_disk(store, tmp)
    damaged(tmp)
    foreign(tmp)
    bad_imports(store.export_data()["schema_version"])


if __name__ == "__main__":
    main()
