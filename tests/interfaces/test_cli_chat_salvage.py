"""`chat --salvage`: a damaged memory is refused; what is readable is saved and restored."""

from __future__ import annotations

import json

from teachbot.interfaces.cli import main
from teachbot.knowledge.store import KnowledgeStore


def test_a_damaged_memory_is_salvaged_through_the_cli(tmp_path, capsys):
    db = tmp_path / "memory.db"
    with KnowledgeStore(f"sqlite:///{db}") as store:
        for i in range(300):
            store.record_object(type="ball", colour="red" if i % 2 else "blue")
    size = db.stat().st_size
    with open(db, "r+b") as f:  # damage one page in the middle, keep the header
        f.seek(size // 2 // 4096 * 4096 + 100)
        f.write(b"\xff" * 200)
    assert main(["chat", "--db", f"sqlite:///{db}", "--export", str(tmp_path / "x.json")]) == 2
    assert "damaged" in capsys.readouterr().err.lower()
    out = tmp_path / "saved.json"
    assert main(["chat", "--db", f"sqlite:///{db}", "--salvage", str(out)]) == 0
    report = capsys.readouterr()
    assert "some rows could not be read" in report.err
    saved = json.loads(out.read_text(encoding="utf-8"))
    assert [(o["type"], o["colour"]) for o in saved["objects"]] == [("ball", "blue"),
                                                                    ("ball", "red")]
    fresh = f"sqlite:///{tmp_path / 'new.db'}"
    assert main(["chat", "--db", fresh, "--import", str(out)]) == 0
    with KnowledgeStore(fresh) as store:
        assert len(store.objects()) == len(saved["objects"])


def test_a_locked_memory_fails_the_turn_plainly_and_loses_nothing(tmp_path):
    """Another program holds the database's write lock for the whole script: the chat says
    the memory is locked and exits non-zero; what was in the memory before is still there."""
    import sqlite3
    import subprocess
    import sys

    db = tmp_path / "memory.db"
    url = f"sqlite:///{db}"
    with KnowledgeStore(url) as store:
        store.record_object(type="cup", colour="green")
    script = tmp_path / "s.txt"
    script.write_text("this is a red ball\nyes\n", encoding="utf-8")
    holder = sqlite3.connect(db, timeout=1)
    holder.execute("BEGIN EXCLUSIVE")
    try:
        done = subprocess.run([sys.executable, "-m", "teachbot.interfaces.cli", "chat",
                               "--scene", "demo", "--db", url, "--script", str(script)],
                              capture_output=True, text=True, timeout=120)
    finally:
        holder.rollback()
        holder.close()
    assert done.returncode != 0
    assert "Traceback" not in done.stderr and "locked" in done.stderr
    with KnowledgeStore(url) as store:
        assert [(o.type, o.colour) for o in store.objects()] == [("cup", "green")]
