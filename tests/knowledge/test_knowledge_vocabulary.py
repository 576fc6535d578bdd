"""The seed vocabulary is consistent data."""

from __future__ import annotations

from teachbot.knowledge.vocabulary import KINDS, SEED_VOCABULARY

BY_ID = {e.concept: e for e in SEED_VOCABULARY}


def test_concept_ids_are_unique():
    ids = [e.concept for e in SEED_VOCABULARY]
    assert len(ids) == len(set(ids))


def test_kinds_parents_and_property_values_exist():
    for entry in SEED_VOCABULARY:
        assert entry.kind in KINDS, entry
        assert entry.en and entry.ar, entry
        for parent in entry.parents:
            assert parent in BY_ID, (entry.concept, parent)
        for name, value in entry.properties:
            assert name in {"colour", "shape", "used_for", "size"}, (entry.concept, name)
            assert value in BY_ID, (entry.concept, value)


def test_is_a_hierarchy_has_no_cycles():
    def ancestors(concept, path):
        for parent in BY_ID[concept].parents:
            assert parent not in path, f"cycle through {[*path, parent]}"
            ancestors(parent, [*path, parent])

    for entry in SEED_VOCABULARY:
        ancestors(entry.concept, [entry.concept])


def test_required_content():
    colours = {e.concept for e in SEED_VOCABULARY if e.kind == "colour"}
    # Seed 000 Table 1 plus orange.
    assert {
        "black",
        "white",
        "yellow",
        "green",
        "cyan",
        "blue",
        "magenta",
        "red",
        "orange",
    } <= colours
    shapes = {e.concept for e in SEED_VOCABULARY if e.kind == "shape"}
    assert shapes == {"circle", "square", "rectangle", "triangle"}
    verbs = {e.concept for e in SEED_VOCABULARY if e.kind == "verb"}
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
    } <= verbs
    assert "apple" in BY_ID and "fruit" in BY_ID["apple"].parents
    assert "room" in BY_ID["kitchen"].parents
    assert "حمراء" in BY_ID["red"].ar and "أحمر" in BY_ID["red"].ar
