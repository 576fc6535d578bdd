"""The evaluation sets and ``teachbot evaluate language``."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from teachbot.interfaces.cli import main
from teachbot.language.evaluate import SLOTS, SPLITS, evaluate_rows, parse_rows
from teachbot.types import Intent

SETS = Path(__file__).resolve().parents[2] / "evaluation" / "language"
VALID_INTENTS = {i.value for i in Intent}


@pytest.mark.parametrize("lang", ["en", "ar"])
def test_sets_are_well_formed_and_large_enough(lang):
    path = SETS / f"utterances_{lang}.tsv"
    rows = parse_rows(path.read_text(encoding="utf-8").splitlines(), source=str(path))
    assert len(rows) >= 200
    assert {r.intent for r in rows} <= VALID_INTENTS
    # Every command verb and the question / teaching / answer intents are covered.
    covered = {r.intent for r in rows}
    assert {
        "look",
        "find",
        "bring",
        "grip",
        "release",
        "track",
        "describe",
        "learn",
        "put",
        "stop",
        "where",
        "what",
        "what_colour",
        "teach",
        "tell_place",
        "yes",
        "no",
        "answer",
        "unknown",
    } <= covered
    assert len({r.utterance for r in rows}) == len(rows), "duplicate utterances"
    assert {r.split for r in rows} <= set(SPLITS)


def test_parse_rows_reports_bad_lines():
    header = "\t".join(["utterance", "intent", *SLOTS, "split"])
    with pytest.raises(ValueError, match=r"x.tsv:3: expected 10"):
        parse_rows(["# comment", header, "find\tfind"], source="x.tsv")
    with pytest.raises(ValueError, match="header"):
        parse_rows(["a\tb"], source="y.tsv")
    with pytest.raises(ValueError, match="no header"):
        parse_rows(["# only a comment"], source="z.tsv")


def test_scores_count_right_and_wrong():
    header = "\t".join(["utterance", "intent", *SLOTS, "split"])
    lines = [
        header,
        "find the red ball\tfind\tball\tred\t\t\t\t\t\tdev",
        "find the red ball!\tfind\tcube\tred\t\t\t\t\t\ttest",
    ]
    result = evaluate_rows(parse_rows(lines), repeats=1)
    assert result["all"]["n"] == 2
    assert result["all"]["intent_accuracy"] == 1.0
    assert result["all"]["exact_match"] == 0.5
    assert result["all"]["slot_accuracy"]["type"] == 0.5
    assert len(result["failures"]) == 1 and result["failures"][0].split == "test"


def test_cli_json_on_the_real_sets(capsys):
    assert main(["evaluate", "language", "--data", str(SETS), "--repeats", "1", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    for lang in ("en", "ar"):
        figures = result[lang]["all"]
        assert figures["n"] >= 200
        # A floor, not the measured figure: catches a broken parser.
        assert figures["intent_accuracy"] >= 0.8
        assert figures["exact_match"] >= 0.7
        assert result[lang]["latency_ms"]["median"] < 20


def test_cli_missing_data_is_a_clear_error(tmp_path, capsys):
    assert main(["evaluate", "language", "--data", str(tmp_path)]) == 2
    assert "no evaluation set" in capsys.readouterr().err
