"""Scripted dialogues through the real parser, in English and Arabic, plus fuzzing."""

from __future__ import annotations

import atexit
import re
import shutil
import tempfile

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from teachbot.dialogue.manager import DialogueManager
from teachbot.dialogue.ports import ScriptedScene
from teachbot.knowledge.store import KnowledgeStore

ARABIC = re.compile(r"[\u0600-\u06ff]")


def make(url="sqlite://", scene=None):
    scene = scene or ScriptedScene.of(("red", "circle", 0.2, 0.5), ("blue", "square", 0.8, 0.5))
    return DialogueManager(KnowledgeStore(url), scene, motion=scene, appearance=scene), scene


def run(dm, lines):
    return [dm.respond(line) for line in lines]


def test_english_find_where_and_new_word():
    dm, scene = make()
    turns = run(
        dm,
        [
            "please find the red ball",
            "where is the ball?",
            "in the kitchen",
            "where is the ball?",
            "bring the zorb",
            "a ball",
        ],
    )
    assert turns[0].intent == "find" and "left" in turns[0].reply
    assert turns[1].state == "where_place"
    assert "kitchen" in turns[3].reply
    assert turns[4].state == "word_meaning" and turns[4].unknown_words == ["zorb"]
    assert turns[5].state == "idle" and ("fetch", "o1") in scene.actions
    assert all(t.error is None for t in turns)


def test_arabic_dialogue_replies_in_arabic():
    dm, _scene = make()
    turns = run(dm, ["صف المشهد", "ابحث عن الكرة الحمراء", "أين الكرة؟", "في المطبخ", "أين الكرة؟"])
    assert all(t.language == "ar" for t in turns)
    assert all(ARABIC.search(t.reply) for t in turns)
    assert "دائرة حمراء" in turns[0].reply
    assert turns[2].state == "where_place"
    assert "المطبخ" in turns[4].reply and turns[4].state == "idle"


def test_teaching_then_restart_same_file(tmp_path):
    url = f"sqlite:///{tmp_path}/robot.db"
    dm, _scene = make(url)
    turns = run(dm, ["learn", "this is a red ball", "yes", "bring the zorb", "a ball"])
    assert turns[2].learned and turns[4].learned
    dm.store.close()
    dm2, scene2 = make(url)
    turns = run(dm2, ["what is this red circle?", "bring the zorb"])
    assert "ball" in turns[0].reply
    assert turns[1].state == "idle" and scene2.actions[-1] == ("fetch", "o1")


def test_arabic_teaching_learning_and_syntax_dialogues():
    dm, scene = make()
    turns = run(
        dm,
        [
            "تعلم",
            "هذه كرة حمراء",
            "لا",
            "هذه كرة حمراء",
            "نعم",  # teach, refuse, confirm
            "ما هذه الدائرة الحمراء؟",
            "نعم",  # classification confirmed
            "ما هذا المربع الأزرق؟",
            "أداة",
            "لعبة",
            "للعب",  # learning dialogue
            "ابحث عن الأداة",  # the learned thing is found
            "أحضر",
            "المربع الأزرق",  # syntax error: missing object
            "ما هذا المثلث الأصفر؟",  # not in view
        ],
    )
    assert [t.state for t in turns[:5]] == [
        "teach_name",
        "teach_confirm",
        "teach_name",
        "teach_confirm",
        "idle",
    ]
    assert "كرة حمراء" in turns[5].reply and turns[5].state == "classify_confirm"
    assert turns[8].state == "learn_category" and turns[10].state == "idle"
    assert dm.store.is_a("أداة", "toy")
    assert "على اليمين" in turns[11].reply
    assert turns[12].state == "syntax_missing"
    assert scene.actions[-2:] == [("point_at", "o2"), ("fetch", "o2")]
    assert "لست متأكدا" in turns[14].reply
    assert all(ARABIC.search(t.reply) for t in turns) and all(t.error is None for t in turns)


def test_speaker_name_is_stored_with_learned_words():
    dm, _ = make()
    assert dm.respond("my name is Sara").reply == "Nice to meet you, Sara."
    run(dm, ["bring the zorb", "a ball"])
    word = next(w for w in dm.store.concept("ball").words if w.text == "zorb")
    assert word.learned_from == "Sara"
    assert "سارة" in dm.respond("اسمي سارة").reply and dm.speaker == "سارة"


def test_cancel_mid_dialogue_both_languages():
    dm, _ = make()
    assert dm.respond("where is the cup?").state == "where_place"
    assert dm.respond("cancel").state == "idle"
    assert dm.respond("أين الكوب؟").state == "where_place"
    turn = dm.respond("ألغ")
    assert turn.state == "idle" and ARABIC.search(turn.reply)


_FUZZ_DIR = tempfile.mkdtemp(prefix="teachbot-fuzz-")
atexit.register(shutil.rmtree, _FUZZ_DIR, ignore_errors=True)
_store = KnowledgeStore(f"sqlite:///{_FUZZ_DIR}/fuzz.db")
_scene = ScriptedScene.of(("red", "circle", 0.2, 0.5), ("blue", "square", 0.8, 0.5))
_dm = DialogueManager(_store, _scene, motion=_scene, appearance=_scene)

_words = st.sampled_from(
    [
        "find",
        "the",
        "red",
        "ball",
        "where",
        "is",
        "this",
        "yes",
        "no",
        "cancel",
        "learn",
        "كرة",
        "ابحث",
        "أين",
        "هذه",
        "حمراء",
        "نعم",
        "لا",
        "zorb",
        "in",
        "kitchen",
        "المطبخ",
        "?",
    ]
)
_text = st.one_of(
    st.text(max_size=80),
    st.lists(_words, max_size=8).map(" ".join),
    st.text(alphabet=st.characters(min_codepoint=0x600, max_codepoint=0x6FF), max_size=40),
    st.text(max_size=3000).map(lambda t: t * 2),
    st.just("🙂🤖 " * 200),
)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(_text, min_size=1, max_size=4))
def test_any_text_gets_a_reply_and_db_stays_consistent(utterances):
    for text in utterances:
        turn = _dm.respond(text)
        assert isinstance(turn.reply, str) and turn.reply.strip()
        assert turn.language in ("en", "ar")
        assert turn.error is None, turn.error
    assert _store.check_integrity() == []


def test_a_kind_named_in_a_fact_is_a_known_word_afterwards(tmp_path):
    url = f"sqlite:///{tmp_path / 'm.db'}"
    dm, _scene = make(url)
    turns = run(
        dm,
        ["a gizmo is a toy", "what is a gizmo?", "find the gizmo", "الزورب لعبة", "ما هو الزورب؟"],
    )
    assert "toy" in turns[0].reply
    assert "kind of toy" in turns[1].reply and turns[1].unknown_words == []
    assert turns[2].unknown_words == [] and "gizmo" in turns[2].reply
    assert turns[4].unknown_words == [] and "الزورب" in turns[4].reply
    dm2, _ = make(url)  # after a restart the word is still known
    assert "kind of toy" in dm2.respond("what is a gizmo?").reply


def test_a_turn_lists_every_action_it_asked_for_in_order():
    """A command in two parts moves the robot twice; the turn's JSON lists both
    actions (``actions``) and keeps the last as ``action``."""
    dm, scene = make()
    before = len(scene.actions)
    turn = dm.respond("find the blue square and bring it")
    asked = scene.actions[before:]
    assert len(asked) == 2 and asked[-1] == ("fetch", "o2"), asked
    data = turn.to_dict()
    assert [a["name"] for a in data["actions"]] == [name for name, _ in asked]
    assert all(a["ok"] for a in data["actions"])
    assert data["action"] == data["actions"][-1]
    single = dm.respond("bring the red ball")
    assert [a["name"] for a in single.to_dict()["actions"]] == ["fetch"]
