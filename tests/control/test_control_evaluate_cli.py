"""``teachbot evaluate pid`` and ``teachbot evaluate qlearning`` end to end (small settings)."""

from __future__ import annotations

import json

from teachbot.interfaces.cli import main


def test_evaluate_pid_json_and_plot(tmp_path, capsys):
    plot = tmp_path / "pid.png"
    code = main(["evaluate", "pid", "--json", "--quiet", "--tune-iterations", "3",
                 "--duration", "1", "--plot", str(plot)])
    assert code == 0
    text = capsys.readouterr().out
    assert "Infinity" not in text and "NaN" not in text  # strict JSON
    result = json.loads(text)
    rows = {r["loop"]: r for r in result["rows"]}
    assert plot.stat().st_size > 10_000
    ideal = rows["seed gains, continuous ideal PID"]
    assert -0.0075 < ideal["slow_pole"] < -0.0067
    per_sample = [r for name, r in rows.items() if "per sample" in name]
    assert all(r["positional_vs_incremental_max_gap"] < 1e-9 for r in per_sample)
    assert any("unstable" in r.get("note", "") for r in rows.values())
    tuned = [r for name, r in rows.items() if name.startswith("tuned")]
    assert tuned and tuned[0]["goal_met"]


def test_evaluate_qlearning_text(capsys):
    code = main(["evaluate", "qlearning", "--quiet", "--seeds", "2", "--horizon", "15",
                 "--train-episodes", "3", "--test-episodes", "5"])
    assert code == 0
    out = capsys.readouterr().out
    assert "guided / unguided" in out
    assert "seed 000 trainer 1" in out and "greedy CATCH" in out
    assert "fine 5x5" in out


def test_evaluate_qlearning_in_the_simulator_json(capsys):
    code = main(["evaluate", "qlearning", "--sim", "--quiet", "--json", "--seeds", "1",
                 "--rolls", "90", "--max-episodes", "2", "--test-scenes", "1"])
    assert code == 0
    result = json.loads(capsys.readouterr().out)
    assert result["sim"] and result["diagonal_rule"]["90.0"]["catch_rate"] == 0.0
    variants = {(r["variant"], r["seeds"]) for r in result["rows"]}
    assert len(variants) == 5 and all(r["runs"] == 1 for r in result["rows"])
    assert all(r["right_action"]["1"] == "DOWN" for r in result["rows"])
