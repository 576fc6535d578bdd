"""Misspelt commands in whole conversations: "did you mean ...?" (both languages).

The demo scene of ``teachbot chat --scene demo``: a red circle on the left
(o1), a blue square in the middle (o2), a yellow triangle on the right (o3),
an imagined arm. Each script checks the actions asked of the robot and what
the memory holds after, not only the replies.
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


def test_yes_carries_out_the_respelt_command_and_learns_nothing(bot):
    asked, done = talk(bot, "brign the blue square", "yes")
    assert asked.reply == 'Did you mean "bring the blue square"?'
    assert asked.state == "did_you_mean" and asked.action is None  # nothing moved yet
    assert done.state == "idle" and done.action is not None
    assert done.action["name"] == "fetch" and done.action["target"] == "o2"
    assert "blue square" in done.reply and done.learned == []
    assert bot.store.concept_for_word("brign", "en") is None


def test_no_takes_the_word_as_typed_and_learns_it(bot):
    turns = talk(bot, "find the red bal", "no", "a toy", "red", "circle", "for playing")
    assert turns[0].reply == 'Did you mean "find the red ball"?'
    assert "bal" in turns[1].reply and turns[1].state != "idle"
    assert turns[-1].state == "idle", [t.reply for t in turns]
    assert bot.store.has_concept("bal") or bot.store.concept_for_word("bal", "en") is not None


def test_a_new_command_drops_the_question_and_nothing_is_done_for_it(bot):
    asked, other = talk(bot, "brign the blue square", "describe the scene")
    assert asked.state == "did_you_mean"
    assert other.state == "idle" and other.reply.startswith("(I drop my question.)")
    assert other.action is None and "I see three objects" in other.reply


def test_a_slip_in_a_question_while_another_question_waits(bot):
    turns = talk(bot, "bring the zorb", "what colour is the blu square?", "yes")
    assert turns[0].state == "word_meaning"  # "zorb" is new: no close known word
    assert turns[1].reply == '(I drop my question.) Did you mean "what colour is the blue square"?'
    assert turns[2].state == "idle" and "blue" in turns[2].reply


def test_arabic_slip_keeps_the_article_and_yes_brings_it(bot):
    asked, done = talk(bot, "أحضر المربغ الأزرق", "نعم")
    assert asked.reply == "هل تقصد «أحضر المربع الأزرق»؟"
    assert done.action is not None and done.action["name"] == "fetch"
    assert done.action["target"] == "o2" and "المربع الأزرق" in done.reply
    assert bot.store.concept_for_word("مربغ", "ar") is None


def test_a_lesson_or_a_name_is_never_respelt(bot):
    lesson, name = talk(bot, "this is a wugs", "my name is Ahmed")
    assert "Did you mean" not in lesson.reply and "Did you mean" not in name.reply
    assert "Ahmed" in name.reply
