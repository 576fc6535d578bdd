"""Whole conversations in the real simulator, English and Arabic (issues 9, 10).

Each runs through ``Controller.open(db, scene="sim", seed=0)`` and is judged
on the memory afterwards and on the simulator's ground truth
(:mod:`teachbot.evaluation.dialogue_sim`), including the displacement
judge: no object the person did not ask to move may be pushed more than
2 cm (issue 10 §6; view-taking and carrying keep clear of the neighbours).
"""

from __future__ import annotations

import os

import pytest

from teachbot.evaluation.dialogue_sim import run_conversation

os.environ.setdefault("MUJOCO_GL", "osmesa")
os.environ.setdefault("PYOPENGL_PLATFORM", "osmesa")


@pytest.mark.parametrize("name", ["teach_and_bring", "absent_kind", "arabic_teach_where"])
def test_conversation_goes_right_by_memory_and_truth(name, tmp_path):
    outcome = run_conversation(name, seed=0, directory=tmp_path)
    assert outcome.failures == [], "\n".join(outcome.replies)
    # nothing the person did not ask to move was pushed (for the absent kind:
    # nothing at all moved, the conversation's own judge checks that)
    assert outcome.displaced == {}, outcome.displaced
    assert outcome.ok


def test_seed_ranges_and_their_errors():
    from teachbot.evaluation.dialogue_sim import parse_seeds

    assert parse_seeds("0-4") == [0, 1, 2, 3, 4]
    assert parse_seeds("7, 0-2,2") == [0, 1, 2, 7]
    for bad in ("", "x", "4-1", "-3", "1-"):
        with pytest.raises(ValueError, match="--seeds must"):
            parse_seeds(bad)
