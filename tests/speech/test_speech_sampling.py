"""Sampling sentences from grammar templates (for the large round trip)."""

from __future__ import annotations

import re

from teachbot.speech.sampling import sample_commands

WORDS = {"verb": ["find", "pick up"], "colour": ["red", "blue"], "thing": ["ball", "cup"],
         "place": ["kitchen"]}
TEMPLATES = ("<verb> [the | a] [<colour>] <thing> [(on | in) the <place>]",
             "where is the <thing>", "(stop | cancel)")


def _pattern(template: str) -> re.Pattern:
    out = template
    for slot, forms in WORDS.items():
        out = out.replace(f"<{slot}>", "(" + "|".join(forms) + ")")
    out = out.replace("[", "(").replace("]", ")?")
    return re.compile(out.replace(" ", " ?"))


def test_every_sentence_belongs_to_its_grammar_and_seeds_differ():
    one = sample_commands(WORDS, TEMPLATES, 20, seed=1)
    two = sample_commands(WORDS, TEMPLATES, 20, seed=2)
    assert len(one) == len(set(one)) >= 10
    patterns = [_pattern(t) for t in TEMPLATES]
    for sentence in one + two:
        assert any(p.fullmatch(sentence) for p in patterns), sentence
    assert one == sample_commands(WORDS, TEMPLATES, 20, seed=1)
    assert one != two


def test_templates_with_a_slot_without_words_are_left_out():
    got = sample_commands({"thing": ["ball"]}, ("<verb> the <thing>", "where is the <thing>"),
                          3, seed=0)
    assert got == ["where is the ball"]
