"""Sessions a new user had with ``teachbot chat --scene demo`` (brief S2-I), each
written out whole as it went wrong before its fix.

The demo scene: a red circle on the left (o1), a blue square in the middle
(o2), a yellow triangle on the right (o3), with an imagined arm. Every test
checks the replies against the actions taken and, where something is
learned, the memory afterwards.
"""

from __future__ import annotations

import pytest

from teachbot.agent.controller import Controller
from teachbot.language import parse


@pytest.fixture
def bot(tmp_path):
    controller = Controller.open(f"sqlite:///{tmp_path}/memory.db", scene="demo")
    yield controller
    controller.close()


def talk(bot, *lines):
    return [bot.respond(line) for line in lines]


def remembered(bot):
    return sorted((o.type, o.colour, o.shape) for o in bot.store.objects())


def test_greeting_and_thanks_get_a_reply_and_leave_a_question_open(bot):
    turns = talk(bot, "hello", "what is this?", "thanks", "ball")
    assert turns[0].reply.startswith("Hello")
    assert "did not understand" not in turns[0].reply
    assert turns[1].state == "learn_type"
    assert turns[2].reply == "You are welcome." and turns[2].state == "learn_type"
    # "thanks" was not taken as the object's name; the answer after it was
    assert remembered(bot) == [("ball", "blue", "square")]
    turns = talk(bot, "مرحبا", "شكرا")
    assert "لم أسأل" not in turns[0].reply and turns[0].reply.startswith("أهلا")
    assert turns[1].reply == "عفوا."


@pytest.mark.parametrize(
    ("script", "expected"),
    [
        (("this is a red ball", "yes", "what is it for?"), "for playing"),
        (("هذه كرة حمراء", "نعم", "ما فائدتها؟"), "للعب"),
    ],
)
def test_what_is_it_for_asks_the_use_of_the_referent(bot, script, expected):
    turns = talk(bot, *script)
    assert turns[-1].state == "idle", turns[-1].reply  # not "what is this?" again
    assert expected in turns[-1].reply
    assert turns[-1].referent["id"] == "o1"


def test_what_do_you_know_lists_what_was_learned_in_both_languages(bot):
    turns = talk(bot, "what do you know?")
    assert "not learned any object" in turns[0].reply and turns[0].state == "idle"
    turns = talk(
        bot, "this is a red ball", "yes", "this is my blue box", "yes", "what do you know?"
    )
    assert turns[-1].state == "idle"
    assert "red ball" in turns[-1].reply and "blue box" in turns[-1].reply
    assert "two objects" in turns[-1].reply
    assert talk(bot, "ماذا تعرف؟")[0].reply.startswith("تعلمت شيئين")


@pytest.mark.parametrize(
    ("script", "yes"),
    [
        (("this is a red ball", "yes", "no, it is a cup"), "yes"),
        (("هذه كرة حمراء", "نعم", "لا، إنها كوب"), "نعم"),
    ],
)
def test_a_correction_with_no_question_pending_relabels_the_one_object(bot, script, yes):
    turns = talk(bot, *script)
    assert turns[-1].state == "teach_confirm", turns[-1].reply  # not "I did not ask anything"
    assert turns[-1].referent["id"] == "o1"
    talk(bot, yes)
    # one object, now a cup: not a ball and a cup side by side
    assert remembered(bot) == [("cup", "red", "circle")]
    turns = talk(bot, "what is this?" if yes == "yes" else "ما هذا؟")
    assert turns[0].referent["id"] == "o1"
    assert ("cup" if yes == "yes" else "كوب") in turns[0].reply


def test_is_it_red_answers_about_the_referent_and_keeps_it(bot):
    turns = talk(bot, "find the yellow triangle", "is it red?", "is it yellow?")
    assert turns[0].referent["id"] == "o3"
    assert turns[1].reply.startswith("No") and "yellow" in turns[1].reply
    assert turns[1].referent["id"] == "o3"  # not a switch to the red circle
    assert turns[2].reply.startswith("Yes")


def test_what_shape_of_an_untaught_object_is_not_a_tautology(bot):
    turns = talk(bot, "find the yellow triangle", "what shape is it?", "ما شكله؟")
    assert turns[1].reply == "It is a triangle."
    assert "مثلث" in turns[2].reply and "المثلث مثلث" not in turns[2].reply


def test_it_is_my_toy_names_the_object_under_discussion(bot):
    turns = talk(bot, "find the yellow triangle", "it is my toy", "yes")
    assert turns[1].state == "teach_confirm"
    assert turns[1].referent["id"] == "o3", turns[1].reply  # not the blue square in focus
    assert "yellow" in turns[1].reply
    assert remembered(bot) == [("toy", "yellow", "triangle")]


@pytest.mark.parametrize(
    "line", ["pick up the blue square and put it in the tray", "أحضر المربع الأزرق وضعه في الصينية"]
)
def test_take_it_and_put_it_somewhere_does_both_steps(bot, line):
    turns = talk(bot, line)
    actions = bot.dialogue.motion.actions
    assert actions[-1][0] == "put" and "tray" in actions[-1]
    assert turns[0].action["name"] == "put" and turns[0].action["ok"]
    assert turns[0].action["imagined"]
    assert ("tray" in turns[0].reply) or ("الصينية" in turns[0].reply)


def test_arabic_short_imperative_with_pronoun_puts_the_referent(bot):
    turns = talk(bot, "ابحث عن المثلث الأصفر", "ضعه في الصينية")
    assert turns[1].action["name"] == "put" and turns[1].action["ok"], turns[1].reply
    assert turns[1].referent["id"] == "o3"
    assert "لا أمسك" not in turns[1].reply


def test_parser_splits_and_then_a_pronoun_verb():
    steps = parse("take the cup and put it in the sink").steps()
    assert [s.intent.value for s in steps] == ["grip", "put"]
    assert steps[1].target_place == "sink"
    # a pronoun after the verb is the object of the first step
    assert parse("find the ball and bring it").steps()[1].intent.value == "bring"


def test_a_plural_request_is_phrased_as_the_one_object_there(bot):
    turns = talk(bot, "bring me 3 red balls", "what colour is it?")
    assert turns[0].action["name"] == "fetch" and turns[0].action["target"] == "o1"
    assert "balls" not in turns[0].reply  # only one is there: it never claims more
    assert turns[0].referent["description"] == "a red ball"
    assert "balls" not in turns[1].reply


@pytest.mark.parametrize(
    ("script", "expected"),
    [
        (("the blue square is a book", "yes"), [("book", "blue", "square")]),
        (("the red circle is my ball", "yes"), [("ball", "red", "circle")]),
        (("المثلث الأصفر موزة", "نعم"), [("banana", "yellow", "triangle")]),
    ],
)
def test_a_name_for_an_object_described_by_its_looks(bot, script, expected):
    turns = talk(bot, *script)
    assert turns[0].state == "teach_confirm", turns[0].reply
    assert "the square is blue" not in turns[0].reply  # not a colour fact
    assert (
        turns[0].referent["id"]
        == {"square": "o2", "circle": "o1", "triangle": "o3"}[expected[0][2]]
    )
    assert remembered(bot) == expected


def test_a_colour_fact_and_a_kind_fact_are_not_taken_for_names(bot):
    turns = talk(bot, "the ball is red", "the ball is a toy", "the green circle is a frog")
    assert "remember that the ball is red" in turns[0].reply
    assert "kind of toy" in turns[1].reply
    assert "cannot see a green circle" in turns[2].reply  # nothing is named at random
    assert all(t.state == "idle" for t in turns)


@pytest.mark.parametrize(
    ("script", "word"),
    [
        (("where is my phone?", "the blue square is a book", "yes"), "phone"),
        (("أين هاتفي؟", "المربع الأزرق كتاب", "نعم"), "هاتف"),
        (("شو هذا", "هذه تفاحة", "نعم"), "شو"),
    ],
)
def test_a_new_lesson_is_not_swallowed_as_a_word_meaning(bot, script, word):
    turns = talk(bot, *script)
    assert turns[0].state == "word_meaning"
    assert "means" not in turns[1].reply and "تعني" not in turns[1].reply, turns[1].reply
    assert turns[1].state == "teach_confirm"
    assert bot.store.concept_for_word(word, turns[0].language) is None
    assert len(remembered(bot)) == 1


@pytest.mark.parametrize(
    ("script", "yes"),
    [
        (("this is a red ball", "yes", "no wait, it is an apple"), "yes"),
        (("هذه كرة حمراء", "نعم", "لا انتظر، إنها تفاحة"), "نعم"),
    ],
)
def test_no_wait_is_a_change_of_mind_not_a_stop(bot, script, yes):
    turns = talk(bot, *script)
    assert turns[-1].intent == "no" and turns[-1].state == "teach_confirm", turns[-1].reply
    talk(bot, yes)
    assert remembered(bot) == [("apple", "red", "circle")]
    assert talk(bot, "wait")[0].intent == "stop"  # "wait" alone still stops


@pytest.mark.parametrize(
    ("line", "target"),
    [
        ("find the one on the right", "o3"),
        ("grab the left one", "o1"),
        ("bring the object in the middle", "o2"),
        ("ابحث عن الذي على اليمين", "o3"),
        ("امسك الشيء الذي على اليسار", "o1"),
    ],
)
def test_an_object_named_by_its_side_of_the_view(bot, line, target):
    turns = talk(bot, line)
    assert turns[0].action is not None, turns[0].reply
    assert turns[0].action["target"] == target and turns[0].action["ok"]
    assert turns[0].referent["id"] == target
    assert turns[0].state == "idle"


def test_put_it_on_the_left_keeps_the_referent(bot):
    turns = talk(bot, "find the yellow triangle", "put it on the left")
    assert turns[1].referent["id"] == "o3"


@pytest.mark.parametrize("line", ["how many objects do you see?", "كم شيئا ترى؟"])
def test_how_many_counts_what_is_in_view(bot, line):
    turns = talk(bot, line)
    assert turns[0].state == "idle" and turns[0].action is None
    assert "three objects" in turns[0].reply or "ثلاثة أشياء" in turns[0].reply


@pytest.mark.parametrize(
    "line", ["bring the red circle and the blue square", "أحضر الدائرة الحمراء والمربع الأزرق"]
)
def test_two_objects_for_one_verb_are_both_brought(bot, line):
    turns = talk(bot, line)
    fetched = [a for a in bot.dialogue.motion.actions if a[0] == "fetch"]
    assert fetched == [("fetch", "o1"), ("fetch", "o2")], turns[0].reply
    assert turns[0].reply.count("(") == 2 or turns[0].reply.count("مشهد متخيل") == 2


def test_a_missing_second_object_is_said_not_claimed(bot):
    turns = talk(bot, "find the red circle and the green cube")
    assert "cannot see a green cube" in turns[0].reply
    assert [a for a in bot.dialogue.motion.actions if a[0] == "point_at"] == [("point_at", "o1")]


def test_one_ball_of_two_colours_is_not_split():
    assert len(parse("bring the red and blue ball").steps()) == 1
    assert [s.object.type for s in parse("أحضر الكرة والكوب").steps()] == ["ball", "cup"]


def test_an_arabic_plural_request_is_phrased_as_the_one_object_there(bot):
    turns = talk(bot, "أحضر 3 كرات حمراء")
    assert turns[0].action["target"] == "o1"
    assert "الكرات" not in turns[0].reply and "الكرة الحمراء" in turns[0].reply


def test_a_name_never_confirmed_is_not_used_afterwards(bot):
    turns = talk(bot, "this is a red ball", "what is this?", "what colour is it?", "bring it")
    assert turns[0].state == "teach_confirm"
    assert "do not know this red circle" in turns[1].reply  # the question was dropped
    assert "ball" not in turns[2].reply and "ball" not in turns[3].reply
    assert turns[3].referent["description"] == "a red circle"
    assert remembered(bot) == []


def test_what_is_next_to_an_object_names_its_nearest_neighbour(bot):
    turns = talk(bot, "what is next to the yellow triangle?", "what colour is it?")
    assert turns[0].state == "idle" and turns[0].action is None
    assert turns[0].reply == "Next to the yellow triangle I see a blue square."
    assert turns[0].referent["id"] == "o2" and "blue" in turns[1].reply
    turns = talk(bot, "ما الذي بجانب المثلث الأصفر؟", "what is beside the green cube?")
    assert turns[0].reply == "بجانب المثلث الأصفر مربع أزرق."
    assert "cannot see a green cube" in turns[1].reply  # nothing invented
