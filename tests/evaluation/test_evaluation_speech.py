"""``evaluate_speech`` directly: parameters checked, a tiny round trip, JSON round trip."""

import json

import pytest

from teachbot.evaluation.speech import (
    SpeechGrammarReport,
    SpeechParams,
    SpeechReport,
    round_trip,
)


@pytest.mark.parametrize("bad", [{"set": "klingon"}, {"n": 0}, {"n": True}, {"n": 1.5}])
def test_bad_params_say_what_is_accepted(bad):
    with pytest.raises(ValueError, match=r"set must be one of|--n must be >= 1"):
        SpeechParams(**bad)


def test_tiny_round_trip_is_in_range_and_json_round_trips():
    seen = []
    figures = round_trip(("find the red ball", "yes"), ("tell me a joke",),
                         progress=lambda stage, done, total: seen.append((stage, done, total)))
    report = SpeechReport(figures)
    assert report.to_dict()["commands"] == 2 and report.to_dict()["out_of_grammar"] == 1
    for key in ("word_accuracy", "sentence_accuracy", "meaning_accuracy",
                "in_grammar_rejected", "out_of_grammar_rejected"):
        assert 0.0 <= figures[key] <= 1.0, key
    assert [r["said"] for r in figures["rows"]] == ["find the red ball", "yes", "tell me a joke"]
    assert seen[0] == ("speech", 0, 3) and seen[-1] == ("speech", 3, 3)
    assert json.loads(json.dumps(report.to_dict())) == report.to_dict()


def test_grammar_report_json_leaves_out_unavailable_voices():
    report = SpeechGrammarReport(set="dev", commands=2, voices=[{"voice": None, "rate": None}],
                                 unavailable={"zz": "no such voice"},
                                 settings={"language_weight": 10.0, "agreement_units": "phones"})
    assert report.to_dict() == {"set": "dev", "commands": 2,
                                "settings": {"language_weight": 10.0, "agreement_units": "phones"},
                                "voices": [{"voice": None, "rate": None}]}


def test_cli_options_reach_the_decoder_and_the_second_opinion():
    """--language-weight and --agreement-units make the sweeps of docs/evaluation/speech.md
    reproducible by the command itself."""
    import argparse

    from teachbot.evaluation.speech import conversation_recogniser
    from teachbot.interfaces.evaluate import speech as cli

    parser = argparse.ArgumentParser()
    cli.register(parser.add_subparsers())
    args = parser.parse_args(["speech", "--set", "grammar", "--language-weight", "13",
                              "--agreement-units", "letters"])
    params = cli.params_from(args)
    assert params.decoder().language_weight == 13.0 and params.reject().units == "letters"
    assert params.decoder().top_gaussians == 8  # left at the chat's
    topn = cli.params_from(parser.parse_args(["speech", "--top-gaussians", "4"])).decoder()
    assert topn.top_gaussians == 4 and topn.language_weight == 10.0
    with pytest.raises(ValueError, match="top_gaussians must be an int >= 1"):
        cli.params_from(parser.parse_args(["speech", "--top-gaussians", "0"]))
    assert conversation_recogniser(params.decoder())._decoder.config["lw"] == 13.0
    assert conversation_recogniser()._decoder.config["lw"] == 10.0  # the chat's default
    defaults = cli.params_from(parser.parse_args(["speech", "--set", "grammar"]))
    assert defaults.decoder() is None and defaults.reject() is None
    with pytest.raises(ValueError, match="language_weight must be > 0"):
        cli.params_from(parser.parse_args(["speech", "--language-weight", "-2"]))


def test_each_grammar_set_has_its_own_seed_and_commands():
    from teachbot.evaluation.speech import GRAMMAR_SEEDS, GRAMMAR_SETS, SETS, grammar_commands

    assert set(GRAMMAR_SETS) <= set(SETS) and set(GRAMMAR_SETS.values()) == set(GRAMMAR_SEEDS)
    assert len(set(GRAMMAR_SEEDS.values())) == len(GRAMMAR_SEEDS)
    sets = {split: grammar_commands(30, split) for split in GRAMMAR_SEEDS}
    assert all(len(commands) == 30 for commands in sets.values())
    assert len({tuple(commands) for commands in sets.values()}) == len(sets)  # all differ
    assert grammar_commands(30, "heldout2") == sets["heldout2"]  # seeded: the same again
    assert SpeechParams(set="grammar-heldout3").set == "grammar-heldout3"


def test_the_last_held_out_split_has_its_own_outside_sentences():
    from teachbot.evaluation.speech import (
        GRAMMAR_OUTSIDE,
        GRAMMAR_SEEDS,
        OUT_OF_GRAMMAR_50,
        conversation_recogniser,
    )

    assert set(GRAMMAR_OUTSIDE) == set(GRAMMAR_SEEDS)
    held_out = GRAMMAR_OUTSIDE["heldout3"]
    assert len(set(held_out)) == 50 and not set(held_out) & set(OUT_OF_GRAMMAR_50)
    grammar = conversation_recogniser()
    assert not [s for s in held_out if grammar.accepts.fullmatch(s)]  # truly outside
    assert all(grammar.in_dictionary(w) for s in held_out for w in s.split())
