"""The demo's evaluation over many seeds: the seed ranges it takes and its table."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from teachbot.evaluation.demo import evaluation_table, format_table, parse_seeds

STEPS = ["describe", "teach", "recognise", "track", "carry", "speech"]


def test_parse_seeds_forms():
    assert parse_seeds("0-3") == [0, 1, 2, 3]
    assert parse_seeds("1,4, 9") == [1, 4, 9]
    assert parse_seeds("0-1,7") == [0, 1, 7]
    for bad in ("", "a", "3-", "-1", "2-1", "1,,2"):
        with pytest.raises(ValueError, match="--seeds"):
            parse_seeds(bad)


@given(st.text(max_size=20))
def test_parse_seeds_never_crashes_otherwise(text):
    try:
        seeds = parse_seeds(text)
    except ValueError as exc:
        assert "--seeds" in str(exc)
    else:
        assert seeds and all(isinstance(s, int) and s >= 0 for s in seeds)


def test_evaluation_table_counts_successes_and_causes():
    def run(seed, ok_steps, total):
        return {"seed": seed, "success": len(ok_steps) == len(STEPS),
                "steps": {s: {"ok": s in ok_steps, "cause": None if s in ok_steps else "x"}
                          for s in STEPS},
                "seconds": {**{s: 1.0 for s in STEPS}, "total": total}}

    table = evaluation_table([run(0, STEPS, 10.0), run(1, STEPS[:-1], 20.0)])
    assert table["success_rate"] == 0.5
    assert table["step_success"]["speech"] == 0.5 and table["step_success"]["describe"] == 1.0
    assert table["seconds"]["total"] == {"mean": 15.0, "max": 20.0}
    assert table["failure_causes"] == {"speech": {"x": 1}}
    assert "50%" in format_table(table)
