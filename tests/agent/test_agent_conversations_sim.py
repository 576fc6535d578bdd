"""Whole conversations in the real simulator, English and Arabic (issues 9, 10).

Each runs through ``Controller.open(db, scene="sim", seed=0)`` and is judged
on the memory afterwards and on the simulator's ground truth
(:mod:`teachbot.interfaces.evaluations.dialogue_sim`). Objects the agent's
own approach or views push are reported in ``displaced`` (an agent-layer
figure, see docs/evaluation/dialogue.md), not hidden.
"""

from __future__ import annotations

import os

import pytest

from teachbot.interfaces.evaluations.dialogue_sim import DISPLACED_M, run_conversation

os.environ.setdefault("MUJOCO_GL", "osmesa")
os.environ.setdefault("PYOPENGL_PLATFORM", "osmesa")


@pytest.mark.parametrize("name", ["teach_and_bring", "absent_kind", "arabic_teach_where"])
def test_conversation_goes_right_by_memory_and_truth(name, tmp_path):
    outcome = run_conversation(name, seed=0, directory=tmp_path)
    assert outcome.failures == [], "\n".join(outcome.replies)
    if name == "absent_kind":
        # asked for what is not there: nothing at all may move
        assert outcome.displaced == {}
    assert all(d > DISPLACED_M for d in outcome.displaced.values())
