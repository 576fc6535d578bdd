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
