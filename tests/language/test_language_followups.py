"""Follow-up parser fixes the dialogue needs, in English and Arabic.

Place statements whose subject is a place, containing places, "X is a (kind
of) Y" with a new X, shape questions and names -- checked on the parsed
Command and, for the facts, through the real dialogue manager and store.
"""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from teachbot.dialogue.manager import DialogueManager
from teachbot.dialogue.ports import ScriptedScene
from teachbot.knowledge.store import KnowledgeStore
from teachbot.knowledge.vocabulary import SEED_VOCABULARY
from teachbot.language import Lexicon, parse
from teachbot.types import Intent

# 1. A place word as the subject of a place statement is the thing located.


@pytest.mark.parametrize(
    ("text", "type_", "place"),
    [
        ("the table is in the kitchen", "table", "kitchen"),
        ("the shelf is in the living room", "shelf", "living_room"),
        ("the red table is in the bedroom", "table", "bedroom"),
        ("الطاولة في المطبخ", "table", "kitchen"),
        ("الرف في غرفة النوم", "shelf", "bedroom"),
        ("الطاولة موجودة في المطبخ", "table", "kitchen"),
    ],
)
def test_place_as_subject_is_the_located_thing(text, type_, place):
    command = parse(text)
    assert command.intent == Intent.TELL_PLACE
    assert command.object.type == type_
    assert command.object.place == place
    assert command.target_place is None
    assert command.problem is None


def test_english_place_noun_phrase_is_a_place_with_its_container():
    # Without a copula "the table in the kitchen" is a noun phrase (an answer to
    # "where is the ball?"): the table, held by the kitchen.
    command = parse("the table in the kitchen")
    assert command.object.type is None
    assert (command.object.place, command.target_place) == ("table", "kitchen")
    command = parse("you will find the table in the kitchen")
    assert (command.object.type, command.object.place) == ("table", "kitchen")


def test_object_subject_still_gives_object_and_place():
    for text in ("the ball is in the kitchen", "الكرة في المطبخ"):
        command = parse(text)
        assert (command.object.type, command.object.place) == ("ball", "kitchen"), text


def test_place_subject_with_unknown_place_keeps_the_unknown_word():
    # No known place after the preposition: nothing is moved into type, and the
    # unknown word stays for the dialogue to ask about.
    command = parse("the table is in the zorb")
    assert command.object.type is None and command.object.place == "table"
    assert command.unknown_words == ["zorb"]


# 2. A second place holds the first: target_place is the containing place.


@pytest.mark.parametrize(
    ("text", "type_", "place", "container"),
    [
        ("the ball is on the table in the kitchen", "ball", "table", "kitchen"),
        ("the red cup is on the shelf in the bedroom", "cup", "shelf", "bedroom"),
        ("the cup is in the box on the shelf", "cup", "box", "shelf"),
        # a room named first is still the container
        ("the ball is in the kitchen on the table", "ball", "table", "kitchen"),
        ("the apple is on the kitchen table", "apple", "table", "kitchen"),
        ("الكرة على الطاولة في المطبخ", "ball", "table", "kitchen"),
        ("الكرة في المطبخ على الطاولة", "ball", "table", "kitchen"),
        ("التفاحة على طاولة المطبخ", "apple", "table", "kitchen"),
        ("الكوب الأحمر على الرف في غرفة النوم", "cup", "shelf", "bedroom"),
    ],
)
def test_second_place_is_the_container(text, type_, place, container):
    command = parse(text)
    assert command.intent == Intent.TELL_PLACE
    assert command.object.type == type_
    assert command.object.place == place
    assert command.target_place == container


def test_place_answer_with_container():
    for text in ("on the table in the kitchen", "على الطاولة في المطبخ"):
        command = parse(text)
        assert command.intent == Intent.ANSWER, text
        assert (command.object.place, command.target_place) == ("table", "kitchen"), text


def test_put_keeps_its_target():
    command = parse("put the ball on the table")
    assert command.intent == Intent.PUT and command.target_place == "table"
    assert command.object.place is None


_OBJECTS = [e for e in SEED_VOCABULARY if e.kind == "type" and "toy" in e.parents]
_ROOMS = [e for e in SEED_VOCABULARY if e.kind == "place" and "room" in e.parents]
_FURNITURE = [
    e
    for e in SEED_VOCABULARY
    if e.kind == "place" and "furniture" in e.parents and e.en[0] != "box"
]


@settings(max_examples=50, deadline=None)
@given(
    st.sampled_from(_OBJECTS),
    st.sampled_from(_FURNITURE),
    st.sampled_from(_ROOMS),
    st.booleans(),
)
def test_object_furniture_room_in_either_order(obj, furniture, room, room_first):
    spots = [f"on the {furniture.en[0]}", f"in the {room.en[0]}"]
    if room_first:
        spots.reverse()
    command = parse(f"the {obj.en[0]} is {' '.join(spots)}")
    assert command.intent == Intent.TELL_PLACE
    assert command.object.type == obj.concept
    assert command.object.place == furniture.concept
    assert command.target_place == room.concept


# 3. "a gizmo is a toy": the new word is stated to be a known kind.


@pytest.mark.parametrize(
    ("text", "word", "category"),
    [
        ("a gizmo is a toy", "gizmo", "toy"),
        ("a gizmo is a kind of toy", "gizmo", "toy"),
        ("the wug is a type of fruit", "wug", "fruit"),
        ("الزورب لعبة", "زورب", "toy"),
        ("الزورب نوع من الألعاب", "زورب", "toy"),
        ("الزورب من أنواع الفاكهة", "زورب", "fruit"),
    ],
)
def test_new_word_is_a_kind(text, word, category):
    command = parse(text)
    assert command.intent == Intent.TEACH
    assert command.object.category == category
    assert command.unknown_words == [word]
    # the type is the id the dialogue gives the new word, so the fact is stored at once
    assert command.object.type == word
    assert command.problem is None


@pytest.mark.parametrize(
    ("text", "word"),
    [
        ("a gizmo is used for playing", "gizmo"),
        ("a red gizmo is used for playing", "gizmo"),
        ("الزورب يستخدم للعب", "زورب"),
    ],
)
def test_new_word_used_for(text, word):
    command = parse(text)
    assert command.intent == Intent.TEACH
    assert (command.object.type, command.object.function) == (word, "playing")
    assert command.unknown_words == [word]


def test_deictic_use_has_no_type():
    for text in ("this is used for playing", "هذا يستخدم للعب"):
        command = parse(text)
        assert command.object.type is None and command.object.function == "playing", text


def test_known_word_is_a_kind_of():
    for text in ("an apple is a kind of fruit", "التفاحة نوع من الفاكهة", "التفاحة فاكهة"):
        command = parse(text)
        assert command.intent == Intent.TEACH, text
        assert (command.object.type, command.object.category) == ("apple", "fruit"), text
        assert command.unknown_words == [], text
        assert command.object.place is None, text  # من is not "from" a place here


def test_is_a_question_about_a_new_word_sets_only_the_category():
    for text, word in (("is a gizmo a toy?", "gizmo"), ("هل الزورب لعبة؟", "زورب")):
        command = parse(text)
        assert command.intent == Intent.WHAT, text
        assert command.object.category == "toy" and command.object.type is None, text
        assert command.unknown_words == [word], text


def test_deictic_naming_unchanged():
    # "this is a gizmo" names the object in view; no category is invented.
    for text in ("this is a gizmo", "this gizmo is a toy"):
        command = parse(text)
        assert command.intent == Intent.TEACH
        assert command.object.category is None, text
        assert command.unknown_words == ["gizmo"], text


def test_learned_word_then_is_a():
    lexicon = Lexicon(learned=[("gizmo", "en", "ball")])
    command = parse("a gizmo is a kind of toy", lexicon)
    assert (command.object.type, command.object.category) == ("ball", "toy")
    assert command.unknown_words == []


# 4. Shape questions: a what-question about the object (no new intent).


@pytest.mark.parametrize(
    ("text", "type_", "colour"),
    [
        ("what shape is the ball?", "ball", None),
        ("what is the shape of the red ball?", "ball", "red"),
        ("tell me the shape of the cup", "cup", None),
        ("ما شكل الكرة؟", "ball", None),
        ("شكل الكرة؟", "ball", None),
        ("قل لي شكل الكوب", "cup", None),
        ("ما شكل الكرة الحمراء؟", "ball", "red"),
    ],
)
def test_shape_questions(text, type_, colour):
    command = parse(text)
    assert command.intent == Intent.WHAT
    assert command.object.type == type_
    assert command.object.colour == colour
    assert command.object.shape is None  # the shape is asked, not given


def test_shape_of_this_is_a_what_question_about_the_object_in_view():
    for text in ("what shape is this?", "ما شكل هذا؟"):
        command = parse(text)
        assert command.intent == Intent.WHAT and command.object.is_empty(), text


def test_shape_statement_is_still_teaching():
    command = parse("the shape of the ball is round")
    assert command.intent == Intent.TEACH and command.object.shape == "circle"


# 5. Names.


def test_names():
    for text, name in (("my name is Sara", "Sara"), ("اسمي سارة", "سارة")):
        command = parse(text)
        assert command.intent == Intent.ANSWER and command.answer == name, text
        assert command.object.is_empty(), text


# Through the dialogue: the parsed commands are what the dialogue acts on.


def _dialogue():
    scene = ScriptedScene.of(("red", "circle", 0.2, 0.5), ("blue", "square", 0.8, 0.5))
    return DialogueManager(KnowledgeStore("sqlite://"), scene, motion=scene, appearance=scene)


def test_dialogue_learns_place_hierarchy_and_container():
    for lines, kitchen in (
        (["the table is in the kitchen", "the ball is on the table in the kitchen"], "kitchen"),
        (["الطاولة في المطبخ", "الكرة على الطاولة في المطبخ"], "المطبخ"),
    ):
        dm = _dialogue()
        turns = [dm.respond(line) for line in lines]
        assert all(t.error is None and t.state == "idle" for t in turns)
        assert dm.store.place_chain("table") == ["table", "kitchen"]
        where = dm.respond("where is the ball?" if kitchen == "kitchen" else "أين الكرة؟")
        assert kitchen in where.reply


def test_dialogue_learns_that_a_new_word_is_a_kind():
    for text, concept in (
        ("a gizmo is a toy", "gizmo"),
        ("الزورب لعبة", "زورب"),
        ("الزورب نوع من الألعاب", "زورب"),
    ):
        dm = _dialogue()
        turn = dm.respond(text)
        assert turn.error is None and turn.state == "idle", text
        assert dm.store.is_a(concept, "toy"), text


def test_dialogue_learns_a_use_of_a_new_word():
    for text, concept in (("a gizmo is used for playing", "gizmo"), ("الزورب يستخدم للعب", "زورب")):
        dm = _dialogue()
        turn = dm.respond(text)
        assert turn.error is None and turn.state == "idle", text
        assert "playing" in dm.store.properties(concept).get("used_for", []), text


def test_dialogue_where_answer_with_container():
    for lines in (
        ["where is the ball?", "on the table in the kitchen"],
        ["أين الكرة؟", "على الطاولة في المطبخ"],
    ):
        dm = _dialogue()
        turns = [dm.respond(line) for line in lines]
        assert turns[0].state == "where_place" and turns[1].state == "idle", lines
        assert dm.store.place_chain("table") == ["table", "kitchen"], lines
        assert tuple(dm.store.where_is(type="ball").chain[:2]) == ("table", "kitchen"), lines


def test_dialogue_answers_shape_questions_with_the_shape():
    for text, shape in (("what shape is the ball?", "circle"), ("ما شكل الكرة؟", "دائرة")):
        turn = _dialogue().respond(text)
        assert turn.error is None and shape in turn.reply, text
