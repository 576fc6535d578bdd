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
