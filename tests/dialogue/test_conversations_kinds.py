"""Conversations over a scene whose perception gives 3-D kinds (issues 9 and 10).

The scripted scene is what the RGB-D perception reports for the simulated
table: a magenta mug on the left (o1), an orange cube in the middle (o2), a
black can on the right (o3). Its appearance decides "unknown" itself, as the
robot's camera ensemble does: None means "not one of the taught objects".
"""

from __future__ import annotations

import pytest

from teachbot.dialogue.ports import ScriptedScene
from teachbot.dialogue.session import Session
from teachbot.knowledge.store import KnowledgeStore


@pytest.fixture
def scene():
    return ScriptedScene.of(
        ("magenta", "circle", 0.2, 0.5, "mug"),
        ("orange", "square", 0.5, 0.5, "cube"),
        ("black", "rectangle", 0.8, 0.5, "can"),
        decides_unknown=True,
    )


@pytest.fixture
def session(scene):
    store = KnowledgeStore("sqlite://")
    yield Session(store, scene, motion=scene, appearance=scene)
    store.close()


def talk(session, *lines):
    return [session.respond(line) for line in lines]


def test_describe_names_kinds_and_shape_stays_a_property(session):
    reply = talk(session, "describe the scene")[0].reply
    assert "magenta mug" in reply and "orange cube" in reply and "black can" in reply
    assert "square" not in reply and "circle" not in reply
    turns = talk(session, "what is this orange cube?", "cancel", "what shape is the cube?")
    assert "square" in turns[2].reply


def test_the_users_word_is_kept_after_teaching(session, scene):
    turns = talk(session, "this is my mug", "yes", "what is this?")
    assert "mug" in turns[0].reply
    assert "magenta mug" in turns[1].reply and "cup" not in turns[1].reply
    assert "mug" in turns[2].reply and "cup" not in turns[2].reply
    store = session.store
    assert [(o.type, o.colour) for o in store.objects(type="cup")] == [("cup", "magenta")]
    assert scene.appearance.examples == {"cup": [("magenta", "circle")]}


def test_a_seen_kind_matches_what_the_user_asks_for(session, scene):
    turn = talk(session, "bring the black can")[0]
    assert turn.action is not None and turn.action["ok"], turn.reply
    assert scene.actions == [("fetch", "o3")]
    assert "black can" in turn.reply


def test_an_absent_kind_is_offered_not_brought(session, scene):
    turns = talk(session, "bring the orange ball")
    assert "no orange ball" in turns[0].reply and "orange cube" in turns[0].reply
    assert "?" in turns[0].reply
    assert scene.actions == [] and turns[0].action is None
    assert turns[0].state == "offer_other"
    turns = talk(session, "no")
    assert scene.actions == [] and turns[0].state == "idle"
    turns = talk(session, "bring the orange ball", "yes")
    assert scene.actions == [("fetch", "o2")]
    assert "orange cube" in turns[1].reply and "ball" not in turns[1].reply
    # nothing was taught that the cube is a ball
    assert session.store.objects(type="ball") == []


def test_a_new_command_drops_the_offer(session, scene):
    turns = talk(session, "bring the orange ball", "where is the black can?")
    assert "black can" in turns[1].reply
    assert ("fetch", "o2") not in scene.actions


def test_the_calibrated_unknown_reaches_the_reply(session):
    # Taught once; the same colour and shape memory must not answer for another object.
    talk(session, "this is my mug", "yes")
    turns = talk(session, "what is this magenta thing?", "yes")
    assert "magenta mug" in turns[0].reply and turns[0].state == "classify_confirm"
    turn = talk(session, "what is this black thing?")[0]
    assert "don't know this one" in turn.reply and "black can" in turn.reply
    assert turn.state == "learn_type"


def test_unknown_is_not_a_remembered_guess(scene):
    """A memory of a magenta circle as a cup does not name an object the
    appearance calls unknown (it would without ``decides_unknown``)."""
    store = KnowledgeStore("sqlite://")
    store.record_object("cup", colour="magenta", shape="circle")
    session = Session(store, scene, motion=scene, appearance=scene)
    turn = session.respond("what is this magenta thing?")
    assert "don't know this one" in turn.reply, turn.reply
    scene.decides_unknown = False
    session.respond("cancel")
    turn = session.respond("what is this magenta thing?")
    assert "cup" in turn.reply or "mug" in turn.reply
    store.close()


def test_my_mug_is_red_is_a_colour_fact_not_a_name(session, scene):
    talk(session, "this is my mug", "yes")
    turn = talk(session, "my mug is red")[0]
    assert turn.state == "idle", turn.reply
    assert "red" in turn.reply and "magenta" in turn.reply
    assert "Did you say" not in turn.reply
    types = {o.type for o in session.store.objects()}
    assert types == {"cup"}
    assert {o.colour for o in session.store.objects(type="cup")} == {"magenta", "red"}
    assert scene.appearance.examples == {"cup": [("magenta", "circle")]}


def test_arabic_describe_and_offer(session, scene):
    reply = talk(session, "صف المشهد")[0].reply
    assert "كوب" in reply and "مكعب" in reply
    turns = talk(session, "أحضر الكرة البرتقالية")
    assert turns[0].state == "offer_other", turns[0].reply
    assert "مكعب" in turns[0].reply
    assert scene.actions == []


def test_shape_and_use_of_a_seen_kind(session):
    turns = talk(session, "what is this orange thing?", "what shape is it?", "what is it used for?")
    assert "cube" in turns[1].reply and "square" in turns[1].reply, turns[1].reply
    assert "play" in turns[2].reply, turns[2].reply


def test_of_two_mugs_my_mug_is_the_taught_one():
    scene = ScriptedScene.of(
        ("blue", "circle", 0.2, 0.5, "mug"),
        ("magenta", "circle", 0.5, 0.5, "mug"),
        decides_unknown=True,
    )
    store = KnowledgeStore("sqlite://")
    session = Session(store, scene, motion=scene, appearance=scene)
    talk(session, "this is my mug", "yes")  # the central, magenta one
    assert [o.colour for o in store.objects(type="cup")] == ["magenta"]
    turn = talk(session, "bring my mug")[0]
    assert scene.actions == [("fetch", "o2")], turn.reply
    assert "mug" in turn.reply and "cup" not in turn.reply
    store.close()


class MovingScene(ScriptedScene):
    """A scene whose arm really moves (as SimMotion's results say): successes not imagined."""

    def _act(self, name, target):
        result = super()._act(name, target)
        return type(result)(result.name, result.ok, result.cause, result.target, imagined=False)


def test_a_real_put_in_the_tray_says_in_the_tray_in_both_languages():
    scene = MovingScene.of(("black", "rectangle", 0.8, 0.5, "can"))
    store = KnowledgeStore("sqlite://")
    try:
        session = Session(store, scene, motion=scene, appearance=scene)
        replies = [t.reply for t in talk(session, "bring the black can", "put it in the tray")]
        assert replies[1].startswith("I put") and "in the tray" in replies[1], replies
        assert [a[0] for a in scene.actions][-1] == "put"
        arabic = talk(session, "أحضر التنكة السوداء", "ضعها في الصينية")
        assert "في" in arabic[1].reply and "عند" not in arabic[1].reply, arabic[1].reply
    finally:
        store.close()


def test_where_without_an_object_then_a_bare_noun_answers_the_question(session):
    """'where is?' waits for its object; 'ball this' is that object: the where-question goes
    on (no ball is in view or in memory, so the robot asks where it is), never an error."""
    first, second = talk(session, "where is", "ball this")
    assert first.state == "syntax_missing"
    assert second.error is None, second.error
    assert second.state == "where_place" and "ball" in second.reply
