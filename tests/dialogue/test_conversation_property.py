"""Property: for any interleaving of questions, answers, interruptions and cancels,
the memory never labels or places a seen object other than the one under
discussion, and no reply reports an action whose result was not ok."""

from __future__ import annotations

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from teachbot.dialogue.manager import DialogueManager
from teachbot.dialogue.ports import ScriptedScene
from teachbot.knowledge.store import KnowledgeStore
from teachbot.language import Lexicon, parse

QUESTIONS = [
    "what is this red circle?",
    "what is this blue square?",
    "what is this?",
    "ما هذه الدائرة الحمراء؟",
    "where is the yellow triangle?",
    "learn",
]
ANSWERS = [
    "yes",
    "no",
    "ball",
    "no, it is a cube",
    "it's not an apple, it's a tomato",
    "it is a can",
    "a toy",
    "for playing",
    "in the kitchen",
    "نعم",
    "كرة",
    "لا، إنها كرة",
]
INTERRUPTIONS = [
    "grab it",
    "grab the blue square",
    "where is the red circle?",
    "the banana is in the kitchen",
    "put it on the table",
    "let it go",
    "bring the yellow triangle",
    "امسكها",
    "this is a red ball",
]
CANCELS = ["cancel", "stop", "ألغ"]
UTTERANCES = st.sampled_from(QUESTIONS + ANSWERS + INTERRUPTIONS + CANCELS)
#: Words a reply uses to claim an action happened.
CLAIMS = ("Here is", "I am holding", "I put", "I let", "I would", "I am pointing", "كنت سأ")


def _memory(store):
    return {(o.id, o.type, o.colour, o.shape, o.place) for o in store.objects()}


@settings(
    max_examples=25,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)
@given(st.lists(UTTERANCES, min_size=1, max_size=8))
def test_memory_only_changes_for_the_object_under_discussion(utterances):
    scene = ScriptedScene.of(
        ("red", "circle", 0.2, 0.5), ("blue", "square", 0.5, 0.5), ("yellow", "triangle", 0.8, 0.5)
    )
    seen = {(o.colour, o.shape): o.id for o in scene.objects}
    dm = DialogueManager(
        KnowledgeStore("sqlite://"),
        scene,
        motion=scene,
        appearance=scene,
        parse=parse,
        lexicon=Lexicon(),
    )
    for text in utterances:
        before = _memory(dm.store)
        turn = dm.respond(text)
        assert turn.error is None, (text, turn.error)
        for _id, _type, colour, shape, _place in _memory(dm.store) - before:
            obj_id = seen.get((colour, shape))
            if obj_id is None:
                continue  # a kind or an object out of view ("the banana is in the kitchen")
            assert turn.referent is not None and turn.referent["id"] == obj_id, (
                utterances,
                text,
                turn.reply,
            )
        action = turn.action
        if action is not None and not action["ok"]:
            assert not any(claim in turn.reply for claim in CLAIMS), (text, turn.reply)
        if action is not None and action["ok"] and action["imagined"]:
            assert "imagined" in turn.reply or "متخيل" in turn.reply, (text, turn.reply)
