"""``teachbot train-tracking`` with the simulated teacher and with a person on stdin."""

from __future__ import annotations

import io
import json

import numpy as np

from teachbot.control.qlearning import QLearner
from teachbot.interfaces.cli import main


def test_train_tracking_simulated_saves_an_optimal_table(tmp_path, capsys):
    out = tmp_path / "q.npz"
    code = main(["train-tracking", "--quiet", "--json", "--episodes", "30", "--out", str(out)])
    assert code == 0
    result = json.loads(capsys.readouterr().out)
    assert result["greedy_optimal"] and result["test"]["success_rate"] == 1.0
    assert result["guidance_given"] == 20
    again = QLearner.load(out)
    assert [int(again.greedy(s)) for s in range(1, 6)] == [1, 2, 3, 4, 5]


def test_train_tracking_with_a_person_who_stops(monkeypatch, capsys):
    monkeypatch.setattr("sys.stdin", io.StringIO("u\nq\n"))
    code = main(["train-tracking", "--teacher", "prompt", "--episodes", "3",
                 "--test-episodes", "2", "--json"])
    assert code == 0
    captured = capsys.readouterr()
    result = json.loads(captured.out)
    assert result["guidance_given"] == 1
    assert "action [l/r/u/d/c" in captured.err and "O" in captured.err


def test_train_tracking_rejects_a_mismatched_table(tmp_path, capsys):
    path = tmp_path / "q.json"
    QLearner(5).save(path)
    assert main(["train-tracking", "--states", "fine", "--load", str(path)]) == 2
    assert "50" in capsys.readouterr().err


def test_a_person_guides_in_the_simulator_with_words_and_the_memory_keeps_the_table(
        tmp_path, monkeypatch, capsys):
    # Arabic and English words on stdin: a direction, a judgement, a wrong word
    # (asked again), then stop.
    monkeypatch.setattr("sys.stdin", io.StringIO("يسار\nbanana\ngood\n\nتوقف\n"))
    db = f"sqlite:///{tmp_path / 'memory.db'}"
    code = main(["train-tracking", "--sim", "--teacher", "prompt", "--episodes", "2",
                 "--test-episodes", "1", "--memory", "tracking", "--db", db, "--json"])
    assert code == 0
    captured = capsys.readouterr()
    result = json.loads(captured.out)
    assert result["words_heard"] == 3 and result["training_outcomes"] == {"stopped": 1}
    assert "accepted words" in captured.err and "policy 'tracking'" in result["saved"]
    from teachbot.knowledge.store import KnowledgeStore

    with KnowledgeStore(db) as store:
        table, meta = store.load_policy("tracking")
    kept = QLearner.from_table(table, {k: meta[k] for k in ("alpha", "gamma")})
    assert np.allclose(kept.q, result["q"], atol=1e-3) and meta["trained_in"] == "sim"
    assert kept.q[2, 0] != 0.0  # the one judged move ("good" after LEFT) was learned
