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


def test_evaluate_pid_and_qlearning_reports_round_trip_to_json():
    import pytest

    from teachbot.evaluation.control import (
        PidParams,
        QlearningParams,
        evaluate_pid,
        evaluate_qlearning,
    )

    seen = []
    pid = evaluate_pid(PidParams(tune_iterations=1, duration=1.0, plot=None),
                       progress=lambda *a: seen.append(a))
    assert pid.plot is None and pid.sim_rows == [] and len(pid.rows) == 11
    assert seen[0] == ("pid", 0, 11) and seen[-1] == ("pid", 11, 11)
    ideal = pid.rows[0]
    assert ideal["dt"] == 0.0 and 0 < ideal["overshoot"] < 100 and ideal["rise_time"] > 0
    as_dict = pid.to_dict()
    assert json.loads(json.dumps(as_dict, allow_nan=False)) == as_dict
    assert set(as_dict) == {"plant", "seed_fig7", "rows", "sim_rows", "plot"}

    q = evaluate_qlearning(QlearningParams(seeds=2, horizon=10, train_episodes=(2,),
                                           test_episodes=3))
    assert not q.sim and q.figures["seeds"] == 2
    for r in q.figures["variants"].values():
        assert 1 <= r["episodes"]["mean"] <= 10 and 0 <= r["optimal_at_horizon"] <= 2
    for r in q.figures["state_models"]:
        assert 0.0 <= r["success_rate"]["mean"] <= 1.0
    as_dict = q.to_dict()
    assert json.loads(json.dumps(as_dict, allow_nan=False)) == as_dict
    for bad in ({"seeds": 0}, {"horizon": -1}, {"train_episodes": (0,)}, {"rolls": ()}):
        with pytest.raises(ValueError):
            QlearningParams(**bad)
    with pytest.raises(ValueError, match="tune_iterations"):
        PidParams(tune_iterations=0)
