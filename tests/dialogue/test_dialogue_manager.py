"""The dialogue FSM driven with hand-built Commands (independent of the parser)."""

from __future__ import annotations

import re
import string

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from teachbot.dialogue import replies
from teachbot.dialogue.manager import WAITING_STATES, DialogueManager
from teachbot.dialogue.phrasing import AGREEMENT_FIELDS
from teachbot.dialogue.ports import ScriptedScene
from teachbot.knowledge.store import KnowledgeStore
from teachbot.types import Command, Intent, ObjectDescription

ARABIC = re.compile(r"[\u0600-\u06ff]")


def C(intent, lang="en", *, unknown=(), answer=None, target_place=None, text="", **slots):
    return Command(
        text=text,
        language=lang,
        intent=Intent(intent),
        object=ObjectDescription(**slots),
        target_place=target_place,
        answer=answer,
        unknown_words=list(unknown),
    )


class FakeClock:
    def __init__(self) -> None:
        self.t = 1000.0

    def __call__(self) -> float:
        return self.t


@pytest.fixture
def scene():
    return ScriptedScene.of(
        ("red", "circle", 0.2, 0.5), ("blue", "square", 0.5, 0.5), ("yellow", "triangle", 0.8, 0.5)
    )


@pytest.fixture
def store():
    return KnowledgeStore("sqlite://")


@pytest.fixture
def clock():
    return FakeClock()


@pytest.fixture
def dm(store, scene, clock):
    return DialogueManager(
        store, scene, motion=scene, appearance=scene, speaker="Sara", clock=clock, timeout_s=30
    )


def test_templates_complete_in_both_languages():
    for key, texts in replies.TEMPLATES.items():
        assert set(texts) == {"en", "ar"}, key
        fields = [
            {f for _, f, _, _ in string.Formatter().parse(texts[lang]) if f}
            for lang in ("en", "ar")
        ]
        # Arabic may carry agreement fields English does not need (ه / ها ...).
        assert fields[0] - AGREEMENT_FIELDS == fields[1] - AGREEMENT_FIELDS, key
        literal = re.sub(r"\{\w+\}", "", texts["ar"])
        assert not re.search("[A-Za-z]", literal), key


def test_describe_scene_both_languages(dm):
    turn = dm.handle(C("describe"))
    assert "red circle" in turn.reply and "on the left" in turn.reply and turn.state == "idle"
    turn = dm.handle(C("describe", "ar"))
    assert "دائرة حمراء" in turn.reply and "على اليسار" in turn.reply


def test_teaching_dialogue_confirm_and_retry(dm, scene, store):
    assert dm.handle(C("learn")).state == "teach_name"
    turn = dm.handle(C("teach", type="ball", colour="red"))
    assert turn.state == "teach_confirm" and "red ball" in turn.reply
    assert dm.handle(C("no")).state == "teach_name"
    assert dm.handle(C("teach", type="ball", colour="red")).state == "teach_confirm"
    turn = dm.handle(C("yes"))
    assert turn.state == "idle" and turn.learned
    assert store.objects(type="ball")[0].colour == "red"
    assert scene.appearance.examples["ball"] == [("red", "circle")]
    # classification now knows it (seed 002 classification dialogue)
    turn = dm.handle(C("what", colour="red", shape="circle"))
    assert "ball" in turn.reply and turn.state == "classify_confirm"
    assert dm.handle(C("yes")).state == "idle"
    assert len(scene.appearance.examples["ball"]) == 2


def test_teaching_a_new_name(dm, store):
    turn = dm.handle(C("teach", unknown=["gizmo"], colour="blue"))
    assert turn.state == "teach_confirm" and "gizmo" in turn.reply
    turn = dm.handle(C("yes"))
    assert store.has_concept("gizmo")
    assert turn.state == "learn_category"  # a new kind of thing: what kind is it?
    turn = dm.handle(C("answer", type="toy"))
    assert turn.state == "learn_use"
    dm.handle(C("teach", function="playing"))
    assert store.is_a("gizmo", "toy") and dm.state == "idle"


def test_classification_correction_goes_to_learning(dm, store):
    store.record_object("ball", colour="red", shape="circle")
    turn = dm.handle(C("what", colour="red", shape="circle"))
    assert "ball" in turn.reply
    assert dm.handle(C("no")).state == "learn_type"
    dm.handle(C("answer", type="apple"))
    assert dm.state == "idle"
    assert {o.type for o in store.objects(colour="red", shape="circle")} == {"ball", "apple"}


def test_a_new_name_as_the_answer_to_a_classification(dm, store):
    store.record_object("ball", colour="red", shape="circle")
    dm.handle(C("what", colour="red", shape="circle"))
    turn = dm.handle(C("answer", unknown=["gizmo"]))
    assert turn.state == "teach_confirm" and "gizmo" in turn.reply


def test_learning_dialogue_for_unknown_object_then_find(dm, store, scene):
    turn = dm.handle(C("what", colour="yellow", shape="triangle"))
    assert turn.state == "learn_type" and "yellow triangle" in turn.reply
    assert dm.handle(C("answer", unknown=["gizmo"])).state == "learn_category"
    assert dm.handle(C("answer", type="toy")).state == "learn_use"
    turn = dm.handle(C("unknown", function="playing"))
    assert turn.state == "idle" and "gizmo" in turn.reply
    assert store.is_a("gizmo", "toy")
    assert store.properties("gizmo")["colour"] == ["yellow"]
    assert "playing" in store.properties("gizmo")["used_for"]
    turn = dm.handle(C("find", type="gizmo"))
    assert "on the right" in turn.reply
    assert scene.actions[-1] == ("point_at", "o3")


def test_learning_dialogue_can_be_refused(dm, store):
    dm.handle(C("what", colour="yellow", shape="triangle"))
    turn = dm.handle(C("no"))
    assert turn.state == "idle" and turn.learned == []


def test_new_word_acquisition_and_same_command_again(dm, store, scene):
    turn = dm.handle(C("bring", unknown=["zorb"], text="bring the zorb"))
    assert turn.state == "word_meaning" and "zorb" in turn.reply
    turn = dm.handle(C("answer", type="ball"))
    assert turn.state == "idle"
    assert store.concept_for_word("zorb", "en") == "ball"
    assert ("fetch", "o1") in scene.actions  # the postponed command ran
    assert any("zorb" in item for item in turn.learned)
    scene.actions.clear()
    turn = dm.handle(C("bring", unknown=["zorb"]))  # the same command, parsed before learning
    assert turn.state == "idle" and scene.actions == [("fetch", "o1")]


def test_new_word_for_a_new_thing_runs_learning_dialogue(dm, store):
    dm.handle(C("find", unknown=["wug"], text="find the wug"))
    turn = dm.handle(C("unknown", unknown=["know"], text="I don't know"))
    assert turn.state == "learn_category"
    dm.handle(C("answer", unknown=["animal"]))
    assert dm.state == "learn_colour"
    dm.handle(C("answer", colour="blue"))
    dm.handle(C("answer", shape="square"))
    turn = dm.handle(C("no"))
    assert store.is_a("wug", "animal")
    assert "in the middle" in turn.reply  # found by its taught colour and shape


def test_syntax_error_asks_for_missing_part(dm, scene):
    turn = dm.handle(C("grip"))
    assert turn.state == "syntax_missing" and "grip" in turn.reply
    turn = dm.handle(C("answer", colour="blue"))
    assert turn.state == "idle" and scene.holding == "o2"
    turn = dm.handle(C("put", type="ball"))
    assert turn.state == "syntax_missing"
    dm.handle(C("answer", place="table"))
    assert scene.actions[-1] == ("put", "table")


def test_where_from_memory_or_ask_and_store(dm, store):
    turn = dm.handle(C("where", type="ball"))
    assert turn.state == "where_place"
    turn = dm.handle(C("tell_place", place="kitchen"))
    assert turn.state == "idle" and "kitchen" in turn.reply
    turn = dm.handle(C("where", type="ball"))
    assert "in the kitchen" in turn.reply and "told" in turn.reply
    turn = dm.handle(C("where", "ar", type="ball"))
    assert "المطبخ" in turn.reply


def test_where_learns_a_new_place_word(dm, store):
    dm.handle(C("where", type="cup"))
    turn = dm.handle(C("answer", unknown=["garage"]))
    assert turn.state == "idle"
    assert store.where_is(type="cup").chain == ("garage",)
    assert store.concept_for_word("garage", "en") == "garage"


def test_tell_place_and_place_hierarchy(dm, store):
    dm.handle(C("tell_place", type="table", place="kitchen"))
    dm.handle(C("tell_place", type="ball", place="table"))
    turn = dm.handle(C("where", type="ball"))
    assert "on the table in the kitchen" in turn.reply


def test_not_sure_when_nothing_fits(dm, scene):
    turn = dm.handle(C("find", type="cup"))  # nothing known of how a cup looks
    assert "not sure" in turn.reply and scene.actions == []
    turn = dm.handle(C("find", type="banana"))  # yellow fits, the shape is not known
    assert turn.reply.startswith("I think") and "not sure" in turn.reply
    assert scene.actions == [("point_at", "o3")]
    turn = dm.handle(C("find", type="apple"))  # a red circle: colour and shape fit
    assert turn.reply.startswith("The apple") and scene.actions[-1] == ("point_at", "o1")


def test_motion_failure_is_reported(store):
    scene = ScriptedScene.of(("red", "circle", 0.5, 0.5), can_move=False)
    dm = DialogueManager(store, scene, motion=scene, appearance=scene)
    turn = dm.handle(C("bring", type="ball"))
    # The cause reaches the reply (issue 9): not a bare "could not".
    assert "cannot reach" in turn.reply
    assert turn.action == {
        "name": "fetch",
        "target": "o1",
        "ok": False,
        "cause": "unreachable",
        "imagined": True,
    }


def reach(dm, state):
    """Drive the dialogue into a waiting state with ordinary commands."""
    paths = {
        "teach_name": [C("learn")],
        "teach_confirm": [C("teach", type="ball")],
        "classify_confirm": [
            C("teach", type="ball", colour="red"),
            C("yes"),
            C("what", colour="red"),
        ],
        "learn_type": [C("what", colour="yellow", shape="triangle")],
        "learn_category": [C("what", colour="yellow"), C("answer", unknown=["gizmo"])],
        "learn_colour": [C("find", unknown=["wug"]), C("answer", unknown=["animal"])],
        "learn_shape": [
            C("find", unknown=["wug"]),
            C("answer", unknown=["animal"]),
            C("answer", colour="red"),
        ],
        "learn_use": [
            C("what", colour="yellow"),
            C("answer", unknown=["gizmo"]),
            C("answer", type="toy"),
        ],
        "word_meaning": [C("bring", unknown=["zorb"])],
        "syntax_missing": [C("grip")],
        "offer_other": [C("bring", type="ball", colour="yellow")],
        "where_place": [C("where", type="cup")],
        "did_you_mean": [C("unknown", text="brign the red ball", unknown=["brign"])],
    }
    for command in paths[state]:
        dm.handle(command)
    assert dm.state == state


@pytest.mark.parametrize("state", WAITING_STATES)
@pytest.mark.parametrize("lang", ["en", "ar"])
def test_cancel_and_stop_in_every_state(dm, scene, state, lang):
    reach(dm, state)
    turn = dm.handle(C("cancel", lang))
    assert turn.state == "idle" and turn.reply == replies.render("cancelled", lang)
    reach(dm, state)
    turn = dm.handle(C("stop", lang))
    assert turn.state == "idle" and scene.actions[-1] == ("stop", "")


@pytest.mark.parametrize("state", WAITING_STATES)
def test_waiting_states_time_out_politely(dm, clock, state):
    reach(dm, state)
    clock.t += 31
    assert dm.timed_out()
    turn = dm.handle(C("describe"))
    assert turn.reply.startswith(replies.render("timeout", "en"))
    assert "I see" in turn.reply and turn.state == "idle"


def test_tick_reports_timeout(dm, clock):
    reach(dm, "where_place")
    assert dm.tick() is None
    clock.t += 100
    assert dm.tick() == replies.render("timeout", "en") and dm.state == "idle"


def test_a_new_command_replaces_the_question(dm, scene):
    reach(dm, "where_place")
    turn = dm.handle(C("find", colour="blue"))
    assert turn.state == "idle" and scene.actions[-1] == ("point_at", "o2")


def test_answers_without_question_and_gibberish(dm):
    assert "did not ask" in dm.handle(C("yes")).reply
    assert "not understand" in dm.handle(C("unknown")).reply
    assert ARABIC.search(dm.handle(C("unknown", "ar")).reply)


def test_inheritance_questions(dm, store):
    assert dm.handle(C("what", type="apple", category="food")).reply.startswith("Yes")
    assert dm.handle(C("what", type="ball", category="food")).reply.startswith("No")
    turn = dm.handle(C("what", type="fruit"))
    assert "apple" in turn.reply and "banana" in turn.reply
    assert "fruit" in dm.handle(C("describe", type="apple")).reply


def test_arabic_replies_agree_in_gender(dm, store):
    store.record_object("ball", colour="red", shape="circle")
    turn = dm.handle(C("what", "ar", colour="red", shape="circle"))
    assert "كرة حمراء" in turn.reply and turn.reply.startswith("هذه")
    turn = dm.handle(C("find", "ar", type="cube", colour="blue"))
    assert "المكعب الأزرق" in turn.reply


def test_internal_error_rolls_back_and_still_replies(store):
    class Broken(ScriptedScene):
        def visible_objects(self):
            raise RuntimeError("camera unplugged")

    dm = DialogueManager(store, Broken())
    before = store.counts()
    turns = [dm.handle(C("teach", unknown=["gizmo"])), dm.handle(C("yes"))]
    broken = [t for t in turns if t.error]
    assert broken and "camera unplugged" in broken[0].error
    assert turns[-1].state == "idle" and store.counts() == before
    assert replies.render("internal_error", "en") in broken[0].reply


def test_restart_with_same_file_keeps_what_was_learned(tmp_path, scene):
    url = f"sqlite:///{tmp_path}/mem.db"
    first = DialogueManager(KnowledgeStore(url), scene, motion=scene, appearance=scene)
    first.handle(C("what", colour="yellow", shape="triangle"))
    first.handle(C("answer", unknown=["gizmo"]))
    first.handle(C("answer", type="toy"))
    first.handle(C("no"))
    first.handle(C("bring", unknown=["zorb"]))
    first.handle(C("answer", type="ball"))
    first.handle(C("tell_place", type="ball", place="kitchen"))
    first.store.close()
    fresh_scene = ScriptedScene.of(("yellow", "triangle", 0.3, 0.5), ("red", "circle", 0.7, 0.5))
    second = DialogueManager(KnowledgeStore(url), fresh_scene, motion=fresh_scene)
    turn = second.handle(C("find", type="gizmo"))
    assert "on the left" in turn.reply and fresh_scene.actions == [("point_at", "o1")]
    turn = second.handle(C("bring", unknown=["zorb"]))
    assert turn.state == "idle" and fresh_scene.actions[-1] == ("fetch", "o2")
    # The ball is in plain view now: said from the view; the memory still has the kitchen.
    turn = second.handle(C("where", type="ball"))
    assert "here" in turn.reply and turn.referent["id"] == "o2"
    assert second.store.where_is(type="ball").chain[0] == "kitchen"
    assert second.store.check_integrity() == []


def test_facts_about_kinds(dm, store):
    turn = dm.handle(C("teach", type="kite", category="toy"))
    assert store.is_a("kite", "toy") and turn.reply.startswith("Thank you")
    assert dm.handle(C("teach", type="apple", category="fruit")).reply.startswith("Yes, I know")
    dm.handle(C("teach", "ar", type="kite", function="playing"))
    assert "playing" in store.properties("kite")["used_for"]
    assert turn.state == "idle"


_FUZZ_STORE = KnowledgeStore("sqlite://")
_slot = st.one_of(st.none(), st.sampled_from(["ball", "apple", "toy", "fruit", "gizmo", "thing"]))
_commands = st.builds(
    C,
    st.sampled_from([i.value for i in Intent]),
    st.sampled_from(["en", "ar"]),
    unknown=st.lists(st.sampled_from(["zorb", "wug", "know", "كلمة"]), max_size=2),
    answer=st.one_of(st.none(), st.sampled_from(["yes", "gizmo", "Sara", ""])),
    target_place=st.one_of(st.none(), st.sampled_from(["table", "kitchen", "garage"])),
    type=_slot,
    colour=st.one_of(st.none(), st.sampled_from(["red", "blue", "yellow", "green"])),
    shape=st.one_of(st.none(), st.sampled_from(["circle", "square", "triangle"])),
    place=st.one_of(st.none(), st.sampled_from(["table", "kitchen", "shelf"])),
    function=st.one_of(st.none(), st.just("playing")),
    category=st.one_of(st.none(), st.sampled_from(["toy", "food"])),
)


@settings(max_examples=50, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(_commands, min_size=1, max_size=8))
def test_any_command_sequence_keeps_the_machine_sane(commands):
    store = _FUZZ_STORE  # shared: what earlier examples taught stays, as in a long session
    scene = ScriptedScene.of(("red", "circle", 0.2, 0.5), ("blue", "square", 0.8, 0.5))
    dm = DialogueManager(store, scene, motion=scene, appearance=scene)
    for command in commands:
        turn = dm.handle(command)
        assert turn.error is None, turn.error
        assert turn.reply.strip()
        assert turn.state == "idle" or turn.state in WAITING_STATES
    assert store.check_integrity() == []


def test_place_hierarchy_refuses_cycles(dm, store):
    dm.handle(C("tell_place", type="table", place="kitchen"))
    turn = dm.handle(C("tell_place", type="kitchen", place="table"))
    assert turn.reply.startswith("That cannot be") and "on the table" not in turn.reply
    assert store.place_chain("table") == ["table", "kitchen"]
    turn = dm.handle(C("tell_place", type="kitchen", place="kitchen"))
    assert "itself" in turn.reply and turn.error is None


def test_put_carries_the_object_in_view_and_remembers_where(dm, scene, store):
    turn = dm.handle(C("put", type="apple", target_place="table"))  # red circle fits an apple
    assert scene.actions[-2:] == [("grip", "o1"), ("put", "table")]
    assert "on the table" in turn.reply
    # An imagined put is what the user asked for, not something seen (issue 9).
    assert "imagined" in turn.reply and store.where_is(type="apple").source == "told"
    turn = dm.handle(C("put", type="cup", target_place="shelf"))  # no cup, nothing held
    assert "not holding" in turn.reply and store.where_is(type="cup") is None
    assert turn.action["cause"] == "not_holding"


def test_put_it_means_what_the_robot_holds(dm, store, scene):
    dm.handle(C("grip", type="ball", colour="red"))
    turn = dm.handle(C("put", target_place="table"))
    assert "on the table" in turn.reply and turn.learned
    assert store.where_is(type="ball").chain == ("table",)
    assert dm.holding is None


def test_what_is_in_a_place_from_memory(dm, store):
    assert "not know of anything" in dm.handle(C("what", place="kitchen")).reply
    store.add_place("table", parent="kitchen")
    store.set_place("table", type="ball", colour="red")
    store.set_place("kitchen", type="cup")
    turn = dm.handle(C("describe", place="kitchen"))
    assert "red ball on the table" in turn.reply and "cup" in turn.reply
    turn = dm.handle(C("what", "ar", place="table"))
    assert "كرة حمراء" in turn.reply and "كوب" not in turn.reply


def test_tell_place_with_an_unknown_word_asks_its_meaning(dm, store):
    turn = dm.handle(C("tell_place", unknown=["zorb"], place="kitchen", text=""))
    assert turn.state == "word_meaning"
    turn = dm.handle(C("answer", type="ball"))
    assert store.where_is(type="ball").chain == ("kitchen",)
