"""Whole conversations through the session API (issue 9), each checking the memory after.

Every script is what a person types to ``teachbot chat --scene demo``: a red
circle on the left (o1), a blue square in the middle (o2), a yellow
triangle on the right (o3), with an imagined arm.
"""

from __future__ import annotations

import pytest

from teachbot.agent.controller import Controller


@pytest.fixture
def bot(tmp_path):
    controller = Controller.open(f"sqlite:///{tmp_path}/memory.db", scene="demo")
    yield controller
    controller.close()


def talk(bot, *lines):
    return [bot.respond(line) for line in lines]


def labels(bot, colour, shape):
    """Which labels the memory gives the object of this colour and shape."""
    return {o.type for o in bot.store.objects(colour=colour, shape=shape)}


def test_answer_to_a_classification_applies_to_the_object_asked_about(bot):
    turns = talk(bot, "this is a red ball", "yes", "what is this red circle?", "ball", "yes")
    assert turns[2].referent["id"] == "o1"
    assert "blue" not in turns[3].reply and "red ball" in turns[3].reply
    assert turns[3].referent["id"] == "o1"
    assert labels(bot, "blue", "square") == set()
    assert labels(bot, "red", "circle") == {"ball"}


def test_arabic_answer_applies_to_the_object_asked_about(bot):
    talk(bot, "هذه كرة حمراء", "نعم", "ما هذه الدائرة الحمراء؟", "كرة", "نعم")
    assert labels(bot, "blue", "square") == set()
    assert labels(bot, "red", "circle") == {"ball"}


@pytest.mark.parametrize(
    "correction", ["no, it is a ball", "it's not an apple, it's a ball", "لا، إنها كرة"]
)
def test_a_correction_relabels_the_object_under_discussion(bot, correction):
    turns = talk(bot, "this is a red apple", "yes", "what is this red circle?", correction)
    assert turns[2].state == "classify_confirm"
    assert turns[3].state == "teach_confirm", turns[3].reply
    turns = talk(bot, "yes" if correction.isascii() else "نعم", "what is this red circle?")
    assert "ball" in labels(bot, "red", "circle")
    assert labels(bot, "blue", "square") == set()
    assert "ball" in turns[1].reply


def test_a_new_question_is_not_swallowed_as_the_answer(bot):
    turns = talk(bot, "grab it", "where is the red circle?")
    assert turns[0].state == "syntax_missing"
    assert "holding" not in turns[1].reply.lower()
    assert turns[1].intent == "where" and turns[1].state == "idle"
    assert ("grip", "o1") not in bot.dialogue.motion.actions
    turns = talk(bot, "امسكها", "أحضر الشيء الأزرق")
    assert turns[1].action is not None and turns[1].action["name"] == "fetch"
    assert turns[1].action["target"] == "o2"


def test_a_place_told_for_another_object_goes_to_that_object(bot):
    turns = talk(bot, "where is my mug?", "the banana is in the kitchen")
    assert turns[0].state == "where_place"
    places = {o.type: o.place for o in bot.store.objects() if o.place}
    assert places.get("banana") == "kitchen"
    assert "cup" not in places


def test_a_question_while_waiting_for_a_name_is_answered(bot):
    turns = talk(bot, "what is this?", "what is this red circle?", "it is a can")
    assert turns[1].referent["id"] == "o1"
    assert "What is it?" != turns[1].reply
    assert turns[2].state != "learn_type" or "can" in turns[2].reply
    assert "can" in labels(bot, "red", "circle") | {
        t for t in (bot.store.concept_for_word("can", "en"),) if t
    }


def test_replies_never_claim_what_did_not_happen(bot):
    turns = talk(bot, "let it go")
    assert "not holding" in turns[0].reply and turns[0].action["ok"] is False
    assert turns[0].action["cause"] == "not_holding"
    turns = talk(bot, "point at the blue square", "bring the blue square")
    for turn in turns:
        assert "imagin" in turn.reply.lower(), turn.reply
        assert "Here is" not in turn.reply and "I am pointing" not in turn.reply
    turns = talk(bot, "put the red circle on the table", "where is the red circle?")
    assert "I saw it there" not in turns[1].reply


def test_arabic_pronouns_agree_with_a_feminine_noun(bot):
    turns = talk(bot, "هذه كرة حمراء", "نعم", "أشر إلى الكرة", "ضع الكرة على الطاولة")
    assert "إليها" in turns[2].reply and "إليه " not in turns[2].reply + " "
    assert "تها" in turns[3].reply or "أضعها" in turns[3].reply, turns[3].reply


def test_internal_notation_never_leaks(bot):
    for line in ("find the red ball xyzzy", "ابحث عن الكرة الحمراء زززز"):
        reply = bot.respond(line).reply
        assert "type=" not in reply and "colour=" not in reply and "intent=" not in reply


@pytest.mark.parametrize("question", ["what is this orange circle?", "what is this cube?"])
def test_what_is_this_noun_classifies_what_is_in_view(bot, question):
    turn = bot.respond(question)
    assert "kind of" not in turn.reply
    # There is no orange object in the demo scene: it says so, not what an orange is.
    assert turn.referent is not None or "cannot see an orange circle" in turn.reply


def test_the_users_word_stays_in_replies_and_where_uses_the_view(bot):
    assert "mug" in bot.respond("where is my mug?").reply
    bot.respond("cancel")
    turn = bot.respond("where is the blue square?")
    assert turn.state == "idle" and "middle" in turn.reply
    assert turn.referent["id"] == "o2"


def test_follow_ups_about_it_apply_to_the_object_under_discussion(bot):
    turns = talk(
        bot,
        "this is a red ball",
        "yes",
        "what is this red circle?",
        "it is in the kitchen",
        "what colour is it?",
        "what is it used for?",
        "point at it",
    )
    assert turns[3].state == "idle" and "red ball" in turns[3].reply
    assert {o.type: o.place for o in bot.store.objects() if o.place} == {"ball": "kitchen"}
    assert turns[4].reply == "The ball is red."
    assert "playing" in turns[5].reply
    assert turns[6].action["target"] == "o1" and "imagined" in turns[6].reply


def test_arabic_pronoun_verbs_resolve_to_the_referent(bot):
    turns = talk(bot, "ما هذا المربع الأزرق؟", "مكعب", "أشر إليه", "امسكه", "ضعه على الطاولة")
    assert turns[1].referent["id"] == "o2" and "مكعب أزرق" in turns[1].reply
    assert turns[2].action["target"] == "o2" and "إليه" in turns[2].reply
    assert turns[3].action == {
        "name": "grip",
        "target": "o2",
        "ok": True,
        "cause": None,
        "imagined": True,
    }
    assert "كنت سأضعه" in turns[4].reply
    assert labels(bot, "blue", "square") == {"cube"}
    assert labels(bot, "red", "circle") == set()


def test_an_unknown_household_noun_is_learned_then_the_command_is_done(bot):
    from teachbot.types import Command, Intent, ObjectDescription

    # The parser's open vocabulary: "bring me the phone" -> bring, head noun "phone".
    phone = Command(
        text="bring me the phone",
        language="en",
        intent=Intent.BRING,
        object=ObjectDescription(word="phone"),
        unknown_words=["phone"],
    )
    turn = bot.dialogue.handle(phone)
    assert "do not know what the phone looks like" in turn.reply
    assert turn.state == "word_meaning" and "meaning" not in turn.reply
    turns = talk(bot, "a device", "blue", "square", "for calling")
    assert turns[-1].state == "idle", [t.reply for t in turns]
    assert bot.store.has_concept("phone") and "phone" in turns[-1].reply
    assert turns[-1].action is not None and turns[-1].action["target"] == "o2"


def test_a_sequence_runs_its_steps_in_order_and_stops_at_a_failure(bot):
    from teachbot.types import Command, Intent, ObjectDescription

    put = Command(
        text="put it on the table", language="en", intent=Intent.PUT, target_place="table"
    )
    grab = Command(
        text="grab the red circle",
        language="en",
        intent=Intent.GRIP,
        object=ObjectDescription(colour="red", shape="circle"),
        then=put,
    )
    turn = bot.dialogue.handle(grab)
    assert bot.dialogue.motion.actions[-2:] == [("grip", "o1"), ("put", "table")]
    assert turn.action["name"] == "put" and "hold" in turn.reply and "table" in turn.reply
    assert bot.dialogue.motion.actions[-2:] == [("grip", "o1"), ("put", "table")]
    # Nothing held now: the release fails, and the step after it is not done.
    again = Command(
        text="let it go",
        language="en",
        intent=Intent.RELEASE,
        then=Command(
            text="grab the blue square",
            language="en",
            intent=Intent.GRIP,
            object=ObjectDescription(colour="blue", shape="square"),
        ),
    )
    turn = bot.dialogue.handle(again)
    assert turn.action["cause"] == "not_holding" and "not holding" in turn.reply
    assert ("grip", "o2") not in bot.dialogue.motion.actions


def test_arabic_counts_agree_in_the_scene_description(bot):
    reply = bot.respond("صف المشهد").reply
    assert "ثلاثة أشياء" in reply, reply


def test_what_fits_no_question_and_is_no_command_keeps_the_question_open(bot):
    talk(bot, "this is a red ball", "yes")
    turns = talk(bot, "what is this red circle?", "hmm", "yes")
    assert turns[1].state == "classify_confirm" and "still waiting" in turns[1].reply
    assert turns[2].state == "idle" and turns[2].reply.startswith("Good")


def test_a_circular_kind_is_refused_with_a_reason(bot):
    from teachbot.types import Command, Intent, ObjectDescription

    turn = bot.dialogue.handle(
        Command(
            text="a thing is a toy",
            language="en",
            intent=Intent.TEACH,
            object=ObjectDescription(type="thing", category="toy"),
        )
    )
    assert turn.error is None and turn.reply.startswith("That cannot be")
