"""``teachbot chat --script`` end to end through the CLI entry point."""

from __future__ import annotations

import json

from teachbot.interfaces.cli import main

REQUIRED = {
    "utterance",
    "language",
    "intent",
    "object",
    "unknown_words",
    "state",
    "reply",
    "learned",
}


def test_chat_script_json_lines(tmp_path, capsys):
    script = tmp_path / "talk.txt"
    script.write_text(
        "# a comment\n\nwhere is the ball?\nin the kitchen\nأين الكرة؟\nbring the zorb\na ball\n",
        encoding="utf-8",
    )
    db = f"sqlite:///{tmp_path}/chat.db"
    assert main(["chat", "--script", str(script), "--json", "--db", db, "--scene", "demo"]) == 0
    lines = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    assert len(lines) == 5
    assert all(REQUIRED <= set(line) for line in lines)
    assert set(lines[0]["object"]) >= {"type", "colour", "shape", "place"}
    assert lines[0]["state"] == "where_place" and lines[1]["learned"]
    assert lines[2]["language"] == "ar" and "المطبخ" in lines[2]["reply"]
    assert lines[3]["unknown_words"] == ["zorb"]
    # restart: the memory is in the file
    script.write_text("where is the ball?\n", encoding="utf-8")
    assert main(["chat", "--script", str(script), "--db", db]) == 0
    assert "kitchen" in capsys.readouterr().out


def test_chat_machine_prints_the_state_diagram(capsys):
    assert main(["chat", "--machine"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("stateDiagram-v2") and "classify_confirm --> teach_confirm" in out


def test_chat_errors_exit_2(tmp_path, capsys):
    assert main(["chat", "--script", str(tmp_path / "nope.txt"), "--db", "sqlite://"]) == 2
    assert "no such file" in capsys.readouterr().err
    assert main(["chat", "--json", "--db", "sqlite://"]) == 2
    script = tmp_path / "one.txt"
    script.write_text("hello\n", encoding="utf-8")
    assert (
        main(["chat", "--scene", "nowhere.png", "--db", "sqlite://", "--script", str(script)]) == 2
    )
    assert "scene" in capsys.readouterr().err


def test_chat_interactive(monkeypatch, capsys):
    answers = iter(["describe the scene", "", "quit"])
    monkeypatch.setattr("builtins.input", lambda prompt="": next(answers))
    assert main(["chat", "--scene", "demo", "--db", "sqlite://"]) == 0
    out = capsys.readouterr().out
    assert "robot> I see three objects" in out


def test_evaluate_dialogue_learning_test_and_latency(capsys):
    assert main(["evaluate", "dialogue", "--repeats", "1", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    learning = report["learning_test"]
    assert learning["worked_before"] == 0
    assert learning["same_session"] == learning["cases"] == learning["after_restart"]
    assert report["latency"]["all"]["internal_errors"] == 0
    assert report["latency"]["all"]["turns"] > 40


def test_chat_export_and_import_memory(tmp_path, capsys):
    db = f"sqlite:///{tmp_path}/a.db"
    script = tmp_path / "t.txt"
    script.write_text("where is the ball?\nin the kitchen\n", encoding="utf-8")
    assert main(["chat", "--script", str(script), "--db", db]) == 0
    out = tmp_path / "memory.json"
    assert main(["chat", "--db", db, "--export", str(out)]) == 0
    assert json.loads(out.read_text(encoding="utf-8"))["format"] == "teachbot-memory"
    other = f"sqlite:///{tmp_path}/b.db"
    assert main(["chat", "--db", other, "--import", str(out), "--replace"]) == 0
    capsys.readouterr()
    script.write_text("where is the ball?\n", encoding="utf-8")
    assert main(["chat", "--script", str(script), "--db", other]) == 0
    assert "kitchen" in capsys.readouterr().out
    bad = tmp_path / "bad.json"
    bad.write_text("{}", encoding="utf-8")
    assert main(["chat", "--db", other, "--import", str(bad)]) == 2


def _chat_subprocess(tmp_path, name, lines):
    """``teachbot chat --scene demo --script FILE --json`` as a separate process."""
    import os
    import subprocess
    import sys

    script = tmp_path / f"{name}.txt"
    script.write_text("\n".join(lines) + "\n", encoding="utf-8")
    db = tmp_path / f"{name}.db"
    command = [sys.executable, "-m", "teachbot.interfaces.cli", "chat", "--scene", "demo"]
    command += ["--db", f"sqlite:///{db}", "--script", str(script), "--json"]
    done = subprocess.run(
        command, capture_output=True, text=True, timeout=120, env={**os.environ}, check=False
    )
    assert done.returncode == 0, done.stderr
    return [json.loads(line) for line in done.stdout.splitlines()], f"sqlite:///{db}"


def _chat_in_process(tmp_path, capsys, lines):
    script = tmp_path / "ar.txt"
    script.write_text("\n".join(lines) + "\n", encoding="utf-8")
    db = f"sqlite:///{tmp_path}/ar.db"
    assert main(["chat", "--scene", "demo", "--db", db, "--script", str(script), "--json"]) == 0
    return [json.loads(line) for line in capsys.readouterr().out.splitlines()], db


def test_chat_subprocess_english_conversation_leaves_the_right_memory(tmp_path):
    from teachbot.knowledge.store import KnowledgeStore

    turns, db = _chat_subprocess(
        tmp_path,
        "en",
        [
            "this is a red ball",
            "yes",
            "what is this red circle?",
            "ball",
            "yes",
            "grab it",
            "where is my mug?",
            "the banana is in the kitchen",
            "let it go",
        ],
    )
    assert all({"referent", "action"} <= set(t) for t in turns)
    assert turns[3]["referent"]["id"] == "o1" and "blue" not in turns[3]["reply"]
    assert turns[5]["action"]["name"] == "grip" and turns[5]["action"]["target"] == "o1"
    assert "imagined" in turns[5]["reply"]
    assert turns[8]["action"]["ok"] and "imagined" in turns[8]["reply"]
    with KnowledgeStore(db) as store:
        labelled = {(o.colour, o.shape): o.type for o in store.objects()}
        places = {o.type: o.place for o in store.objects() if o.place}
    assert labelled[("red", "circle")] == "ball" and ("blue", "square") not in labelled
    assert places == {"banana": "kitchen"}


def test_chat_script_arabic_conversation_leaves_the_right_memory(tmp_path, capsys):
    """The same through the CLI entry point in this process (a subprocess costs ~10 s)."""
    from teachbot.knowledge.store import KnowledgeStore

    turns, db = _chat_in_process(
        tmp_path,
        capsys,
        [
            "هذه كرة حمراء",
            "نعم",
            "ما هذه الدائرة الحمراء؟",
            "كرة",
            "نعم",
            "أشر إلى الكرة",
            "امسكها",
            "أين المربع الأزرق؟",
        ],
    )
    assert all(t["language"] == "ar" for t in turns)
    assert turns[3]["referent"]["id"] == "o1" and "زرقاء" not in turns[3]["reply"]
    assert "إليها" in turns[5]["reply"]
    assert turns[6]["action"]["target"] == "o1" and "متخيل" in turns[6]["reply"]
    assert turns[7]["referent"]["id"] == "o2" and turns[7]["state"] == "idle"
    with KnowledgeStore(db) as store:
        labelled = {(o.colour, o.shape): o.type for o in store.objects()}
    assert labelled == {("red", "circle"): "ball"}
