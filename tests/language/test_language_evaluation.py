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
    args = ["evaluate", "language", "--data", str(SETS), "--repeats", "1", "--json"]
    assert main([*args, "--set", "utterances"]) == 0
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


# -- the household command corpus --------------------------------------------------
@pytest.mark.parametrize("lang", ["en", "ar"])
def test_command_corpus_is_large_labelled_and_split(lang):
    from teachbot.language.evaluate import COMMAND_SPLITS, parse_command_rows

    path = SETS / f"commands_{lang}.tsv"
    rows = parse_command_rows(path.read_text(encoding="utf-8").splitlines(), source=str(path))
    assert len(rows) >= 300
    assert {r.split for r in rows} == set(COMMAND_SPLITS)
    assert sum(r.split != "tune" for r in rows) >= 150  # held-out parts
    for row in rows:
        for step in row.intent.split(">"):
            assert step in VALID_INTENTS, row
        assert bool(row.place) == bool(row.place_word), row
    # The held-out parts use other objects than the tuned part.
    tune = {r.object for r in rows if r.split == "tune" and r.object}
    held = {r.object for r in rows if r.split == "heldout" and r.object}
    assert len(held - tune) >= 0.8 * len(held)


def test_command_rows_bad_lines_and_scoring():
    from teachbot.language.evaluate import evaluate_commands, parse_command_rows

    with pytest.raises(ValueError, match="header lacks"):
        parse_command_rows(["utterance\tintent"])
    with pytest.raises(ValueError, match=r"<lines>:2: expected 6"):
        parse_command_rows(["utterance\tintent\tobject\tplace\tplace_word\tsplit", "a\tb"])
    lines = [
        "utterance\tintent\tobject\tplace\tplace_word\tsplit",
        "take the towel to the bathroom\tbring\ttowel\tbathroom\tbathroom\ttune",
        "go to the garage and grab the phone\tdrive>grip\tphone\tgarage\tgarage\theldout",
        "bring me the phone\tbring\tlaptop\t\t\theldout",  # wrong object label on purpose
    ]
    result = evaluate_commands(parse_command_rows(lines), "en")
    assert result["tune"]["n"] == 1 and result["tune"]["all_three"] == 1.0
    assert result["heldout"]["intent_accuracy"] == 1.0
    assert result["heldout"]["object_accuracy"] == 0.5
    assert result["heldout"]["place_accuracy"] == 1.0  # an open-vocabulary place word
    assert [f["utterance"] for f in result["failures"]] == ["bring me the phone"]


def test_cli_scores_the_command_corpus(capsys):
    assert main(["evaluate", "language", "--data", str(SETS), "--set", "commands", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    for lang in ("en", "ar"):
        figures = result[lang]["commands"]
        assert figures["all"]["n"] >= 300 and figures["heldout"]["n"] > 0
        # Floors, not the measured figures: they catch a broken parser.
        assert figures["tune"]["intent_accuracy"] >= 0.9
        assert figures["tune"]["object_accuracy"] >= 0.9
        assert "utterances" not in result[lang] and "dev" not in result[lang]


def test_cli_missing_command_corpus_is_a_clear_error(tmp_path, capsys):
    assert main(["evaluate", "language", "--data", str(tmp_path), "--set", "commands"]) == 2
    assert "no command corpus" in capsys.readouterr().err


# -- the report of teachbot.evaluation.language --------------------------------------
def test_evaluate_language_reports_a_tiny_set_and_round_trips_to_json(tmp_path):
    from teachbot.evaluation.language import LanguageParams, evaluate_language

    header = "\t".join(["utterance", "intent", *SLOTS, "split"])
    (tmp_path / "utterances_en.tsv").write_text("\n".join([
        header,
        "find the red ball\tfind\tball\tred\t\t\t\t\t\tdev",
        "find the red ball!\tfind\tcube\tred\t\t\t\t\t\ttest",
    ]) + "\n", encoding="utf-8")
    (tmp_path / "commands_en.tsv").write_text(
        "utterance\tintent\tobject\tplace\tplace_word\tsplit\n"
        "take the towel to the bathroom\tbring\ttowel\tbathroom\tbathroom\ttune\n",
        encoding="utf-8")
    seen = []
    report = evaluate_language(LanguageParams(data=tmp_path, languages=("en",), repeats=1),
                               progress=lambda *a: seen.append(a))
    score = report.languages["en"]
    assert score.utterances["all"]["n"] == 2 and score.utterances["all"]["exact_match"] == 0.5
    assert score.commands["all"]["n"] == 1 and score.commands["tune"]["all_three"] == 1.0
    assert 0 <= score.utterances["latency_ms"]["median"] < 100
    assert seen[0] == ("language en", 0, 2) and seen[-1] == ("language en", 2, 2)
    as_dict = report.to_dict()
    assert next(iter(as_dict["en"])) == "commands"  # as the --json object had it
    assert json.loads(json.dumps(as_dict)) == as_dict
    with pytest.raises(ValueError, match="repeats must be >= 1"):
        LanguageParams(repeats=0)
    with pytest.raises(ValueError, match="languages must be some of en, ar"):
        LanguageParams(languages=("fr",))
