"""Issue 14's read-only folder fault: the memory and the outputs on a folder that
cannot be written. As root (CI) the folder is a real read-only bind mount (root
ignores permission bits); otherwise its permissions are taken away.

The memory still answers from what it knows; a turn that would learn is
refused whole with a reply that says why, and the file is not changed;
exports, new memories and command outputs there are refused with one clear
line, and nothing is lost.
"""

from __future__ import annotations

import hashlib
import json
import os
import subprocess

import numpy as np
import pytest

from teachbot.interfaces.cli import main
from teachbot.knowledge.store import KnowledgeStore, ReadOnlyMemoryError


@pytest.fixture
def read_only_folder(tmp_path):
    """(folder, make_read_only): the folder is writable until the call."""
    folder = tmp_path / "ro"
    folder.mkdir()
    mounted = {"bind": False}

    def make_read_only() -> None:
        if os.geteuid() == 0:
            subprocess.run(["mount", "--bind", str(folder), str(folder)], check=True)
            mounted["bind"] = True
            subprocess.run(["mount", "-o", "remount,ro,bind", str(folder)], check=True)
        else:
            for path in folder.iterdir():
                path.chmod(0o444)
            folder.chmod(0o555)
        with pytest.raises(OSError):
            (folder / "probe").write_text("x", encoding="utf-8")

    yield folder, make_read_only
    if mounted["bind"]:
        subprocess.run(["umount", str(folder)], check=False)
    folder.chmod(0o755)


def digest(path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def chat(db: str, *lines: str, capsys) -> tuple[int, str, str]:
    import io
    import sys

    old = sys.stdin
    sys.stdin = io.StringIO("\n".join(lines) + "\n")
    try:
        code = main(["chat", "--db", db, "--script", "-"])
    finally:
        sys.stdin = old
    out = capsys.readouterr()
    return code, out.out, out.err


def test_a_memory_on_a_read_only_folder_answers_refuses_to_learn_and_loses_nothing(
        read_only_folder, capsys, tmp_path):
    folder, make_read_only = read_only_folder
    path = folder / "memory.db"
    db = f"sqlite:///{path}"
    code, out, _ = chat(db, "a glorp is a ball", capsys=capsys)
    assert code == 0 and "glorp" in out
    make_read_only()
    before = digest(path)

    code, out, _ = chat(db, "what is a glorp", capsys=capsys)
    assert code == 0 and "ball" in out.lower()

    code, out, err = chat(db, "a wug is a ball", "what is a glorp", capsys=capsys)
    assert code == 1
    assert "can only be read" in out and "ball" in out.lower().split("can only be read")[1]
    assert "read-only" in err or "may not write" in err
    assert digest(path) == before

    with KnowledgeStore(db) as store:  # the API says the same
        with pytest.raises(ReadOnlyMemoryError, match="nothing new was kept"):
            store.add_word("wug", "en", "ball")
        assert store.concept("glorp") is not None and store.concept("wug") is None

    saved = tmp_path / "saved.json"
    assert main(["chat", "--db", db, "--export", str(saved)]) == 0
    words = {w["text"] for c in json.loads(saved.read_text(encoding="utf-8"))["concepts"]
             for w in c["words"]}
    assert "glorp" in words and "wug" not in words
    capsys.readouterr()

    assert main(["chat", "--db", db, "--export", str(folder / "there.json")]) != 0
    err = capsys.readouterr().err
    assert "there.json" in err and "nothing was written" in err
    assert sorted(p.name for p in folder.iterdir()) == ["memory.db"]

    code, _, err = chat(f"sqlite:///{folder / 'new.db'}", "hello", capsys=capsys)
    assert code == 2 and "point --db at a folder" in err
    assert digest(path) == before


def test_outputs_into_a_read_only_folder_are_refused_before_the_work(read_only_folder, capsys,
                                                                      tmp_path):
    import cv2

    folder, make_read_only = read_only_folder
    image = tmp_path / "shapes.png"
    frame = np.full((120, 160, 3), 255, np.uint8)
    cv2.circle(frame, (80, 60), 30, (0, 0, 220), -1)
    cv2.imwrite(str(image), frame)
    make_read_only()

    assert main(["detect", str(image), "--out", str(folder / "out")]) != 0
    assert "read-only" in capsys.readouterr().err.lower()
    assert main(["shapes", "train", "--synthetic", "2", "--only", "neuro_contour", "--quiet",
                 "--out", str(folder / "model.npz")]) != 0
    err = capsys.readouterr().err.lower()
    assert "model.npz" in err and ("read-only" in err or "writ" in err)
    assert list(folder.iterdir()) == []
