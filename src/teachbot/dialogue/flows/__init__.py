"""One module per conversation; :func:`turn` decides which one gets an utterance.

Each flow module has ``start(ctx, command)`` (begin the conversation from
``idle``) and ``answer(ctx, command)`` (take the answer to its own waiting
state, or return None when the utterance does not fit the question), with
a typed dataclass for what its waiting state holds. ``ctx`` is a
:class:`~teachbot.dialogue.context.Context` (the session); a flow that hands a
command on to whichever conversation fits calls ``ctx.route``, never this
package, so no flow imports it back.

=========== ===========================================================
describe    what is in view, what is at a place, what a concept is
act         find, bring, grip, track, look, put, release; missing object
classify    "what is this?" and its confirmation / correction (seed 002)
teach       "this is a red ball", "learn" (seed 002)
learn       learning an unknown object: type, kind, colour, shape, use (seed 000)
word        a new word's meaning
places      where is X, X is in PLACE, the place hierarchy
questions   what colour / is an apple food / what fruit do you know / facts
drive       base motion ("turn left", "move forward")
spelling    "did you mean ...?" for a misspelt command
=========== ===========================================================
"""

from __future__ import annotations

from dataclasses import replace
from typing import TYPE_CHECKING

from teachbot.dialogue import referents
from teachbot.dialogue.flows import (
    act,
    classify,
    describe,
    drive,
    learn,
    places,
    positions,
    questions,
    social,
    spelling,
    teach,
    word,
)
from teachbot.dialogue.machine import FLOW_OF
from teachbot.types import Command, Intent

if TYPE_CHECKING:
    from teachbot.dialogue.context import Context

_DONT_KNOW = (
    "don't know",
    "dont know",
    "do not know",
    "no idea",
    "not sure",
    "nothing",
    "لا أعرف",
    "لا اعرف",
    "لا أدري",
    "لا ادري",
    "لست متأكد",
    "لا شيء",
)

FLOWS = {
    "act": act,
    "classify": classify,
    "describe": describe,
    "drive": drive,
    "learn": learn,
    "places": places,
    "questions": questions,
    "spelling": spelling,
    "teach": teach,
    "word": word,
}

#: Intents that are a complete request in their own right.
COMPLETE = (
    Intent.FIND,
    Intent.BRING,
    Intent.GRIP,
    Intent.TRACK,
    Intent.LOOK,
    Intent.PUT,
    Intent.RELEASE,
    Intent.DESCRIBE,
    Intent.WHERE,
    Intent.WHAT,
    Intent.WHAT_COLOUR,
    Intent.TELL_PLACE,
    Intent.LEARN,
    Intent.DRIVE,
)


def turn(ctx: Context, command: Command) -> str:
    """The reply to one utterance: cancel / stop, else the pending question's
    answer if it fits, else the utterance as a new command."""
    intent = command.intent
    chat = social.small_talk(ctx, command)
    if chat is not None:
        return chat  # "thanks" / مرحبا is no answer to a pending question: it stays open
    if intent == Intent.CANCEL:
        was_idle = ctx.state == "idle"
        ctx.finish()
        return ctx.say("nothing_to_cancel" if was_idle else "cancelled")
    if intent == Intent.STOP:
        ctx.do("stop")
        ctx.actions.pop()  # stop is not an action a reply reports on
        ctx.finish()
        return ctx.say("stopped")
    if ctx.state != "idle":
        asked = command
        if is_dont_know(command) and not referents.has_description(command.object):
            asked = replace(command, intent=Intent.NO)
        got = FLOWS[FLOW_OF[ctx.state]].answer(ctx, asked)
        if got is not None:
            return got
        # Not an answer: a complete request replaces the question (said once);
        # anything else leaves the question open.
        if intent in COMPLETE or command.then is not None or teach.names_seen_subject(ctx, command):
            ctx.finish()
            return ctx.say("question_dropped") + " " + new_command(ctx, command)
        if teach.introduced_name(command) is None:
            return ctx.say("still_waiting")
        ctx.finish()
    return new_command(ctx, command)


def new_command(ctx: Context, command: Command) -> str:
    """A command from ``idle``: first "did you mean ...?" when it looks misspelt
    ("brign the red ball"), else the conversation it asks for (:func:`route`)."""
    if teach.introduced_name(command) is None:
        asked = spelling.start(ctx, command)
        if asked is not None:
            return asked
    return route(ctx, command)


def route(ctx: Context, command: Command) -> str:
    """Start the conversation an utterance asks for (from ``idle``); a sequence
    ("move to the kitchen and grab the fork") runs its steps in order."""
    steps = command.steps()
    if len(steps) > 1:
        out = []
        for step in steps:
            out.append(route(ctx, replace(step, then=None)))
            if ctx.state != "idle" or (ctx.actions and not ctx.actions[-1].ok):
                break  # a question or a failed step: the rest waits
        return " ".join(out)
    command = ctx.resolve_words(command)
    fragments = list(command.unknown_words) + ([command.object.word] if command.object.word else [])
    if referents.only_pronoun_fragments(fragments) and ctx.referent is not None:
        # أشر إليه: the pronoun, not a new word
        command = replace(command, unknown_words=[], object=replace(command.object, word=None))
    beside = positions.next_to_asked(command)
    if beside is not None:
        return positions.next_to(ctx, command, beside)  # "what is next to the blue square?"
    if positions.asks_how_many(command) and command.intent in (
        Intent.FIND,
        Intent.DESCRIBE,
        Intent.WHAT,
        Intent.LOOK,
        Intent.UNKNOWN,
    ):
        return describe.scene(ctx)  # "how many objects do you see?": count them aloud
    if command.intent in (*act.OBJECT_VERBS, Intent.WHERE, Intent.WHAT_COLOUR, Intent.WHAT):
        # "the one on the right" / الذي على اليمين: the object at that side of the view
        command = positions.by_side(ctx, command) or command
    intent = command.intent
    obj = command.object
    if intent == Intent.WHAT and not referents.has_description(obj):
        about = questions.property_asked(command)
        if about is not None:
            return questions.property_of_referent(ctx, command, about)  # ما فائدتها؟
    needs_object = intent in (*act.OBJECT_VERBS, Intent.WHERE, Intent.WHAT_COLOUR)
    if needs_object and act.names_an_unknown_object(ctx, command):
        return act.unknown_object(ctx, command)  # "bring me the phone": learn what a phone is
    if (
        command.unknown_words
        and obj.type is None
        and (needs_object or intent in (Intent.UNKNOWN, Intent.WHAT, Intent.TELL_PLACE))
    ):
        return word.start(ctx, command)
    if intent == Intent.DRIVE:
        return drive.start(ctx, command)
    if describe.wants(command):
        return describe.start(ctx, command)
    if intent in act.OBJECT_VERBS or intent == Intent.RELEASE:
        return act.start(ctx, command)
    if intent in (Intent.LEARN, Intent.TEACH):
        if intent == Intent.TEACH and (obj.category or obj.function) and obj.type:
            return questions.start(ctx, command)
        return teach.start(ctx, command)
    if intent == Intent.WHAT and social.asks_what_known(command):
        return social.what_known(ctx)
    if intent == Intent.WHAT:
        about = questions.property_asked(command)
        if about is not None and not referents.has_description(obj):
            return questions.property_of_referent(ctx, command, about)
        if questions.wants(ctx, command):
            return questions.start(ctx, command)
        return classify.start(ctx, command)
    if intent == Intent.WHAT_COLOUR:
        return questions.start(ctx, command)
    if intent in (Intent.WHERE, Intent.TELL_PLACE):
        return places.start(ctx, command)
    name = teach.introduced_name(command)
    if name is not None:
        # "my name is Sara" / اسمي سارة: who teaches from now on (stored with words).
        ctx.speaker = name
        return ctx.say("nice_to_meet", name=name)
    if intent == Intent.NO and ctx.referent is not None:
        corrected = classify.correct_referent(ctx, command)
        if corrected is not None:
            return corrected  # "no, it is a cup" after the robot named it: relabel it
    if intent == Intent.ANSWER and teach.subject_lesson(ctx, command) is not None:
        return teach.start(ctx, command)  # المربع الأزرق كتاب: read as an answer
    if intent in (Intent.YES, Intent.NO, Intent.ANSWER):
        return ctx.say("no_question")
    return ctx.say("not_understood")


def is_dont_know(command: Command) -> bool:
    """ "I don't know" / لا أعرف as an answer: the same as "no" to a question."""
    if command.intent == Intent.NO:
        return True
    text = " ".join(command.text.casefold().replace("’", "'").split())
    return any(phrase in text for phrase in _DONT_KNOW)
