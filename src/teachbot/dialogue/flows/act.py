"""Acting on objects: find, bring, grip, track, look, put, release.

Every reply about an action is built from its :class:`~teachbot.types.ActionResult`
(:meth:`Context.action_reply`): an imagined scene says it imagines, a failure
says its cause. A command without its object or place asks for it
(``syntax_missing``); only an utterance that names an object (or a place)
and nothing else answers that question.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

from teachbot.dialogue import referents
from teachbot.dialogue.flows.common import place_words
from teachbot.types import Command, Intent, ObjectDescription

if TYPE_CHECKING:
    from teachbot.dialogue.context import Context
    from teachbot.dialogue.ports import SeenObject

OBJECT_VERBS = (Intent.FIND, Intent.BRING, Intent.GRIP, Intent.TRACK, Intent.LOOK, Intent.PUT)
#: Intents an answer to "what should I grip?" / "where?" may have.
ANSWERISH = (Intent.ANSWER, Intent.UNKNOWN, Intent.TEACH)

_ACTIONS = {
    # intent: (verb, motion method, reply when done)
    Intent.BRING: ("bring", "fetch", "fetched"),
    Intent.GRIP: ("grip", "grip", "gripped"),
    Intent.TRACK: ("track", "track", "tracking"),
    Intent.LOOK: ("look", "point_at", "looking"),
}


@dataclass
class Missing:
    """``syntax_missing`` holds the command waiting for its object or place."""

    retry: Command
    missing: str  # "object" or "place"


def start(ctx: Context, command: Command) -> str:
    if command.intent == Intent.RELEASE:
        return release(ctx)
    if command.intent == Intent.PUT:
        return put(ctx, command)
    target = referents.resolve(command, ctx.referent, ctx.visible())
    if target is not None:
        return act_on(ctx, command, target, ctx.referent.description(), sure=True)  # type: ignore[union-attr]
    if not referents.has_description(command.object):
        return ask_missing(ctx, command)
    return act(ctx, command)


@dataclass
class Offer:
    """``offer_other`` holds the command nothing fitted and the object seen instead."""

    command: Command
    obj: SeenObject
    type: str | None


def answer(ctx: Context, command: Command) -> str | None:
    """The answer to "what should I grip?" / "where should I put it?" / "shall I
    take the orange cube instead?"."""
    if isinstance(ctx.pending, Offer):
        return _answer_offer(ctx, command)
    pending: Missing = ctx.pending
    command = ctx.resolve_words(command)
    retry = pending.retry
    if pending.missing == "place":
        place = command.object.place or command.target_place
        if place is None or command.intent not in (*ANSWERISH, Intent.TELL_PLACE, Intent.PUT):
            return None
        if command.intent == Intent.PUT and referents.has_description(command.object):
            return None  # a new put command, not the place for the old one
        ctx.finish()
        return start(ctx, replace(retry, target_place=place))
    if command.intent not in ANSWERISH and command.intent != retry.intent:
        return None  # "where is the red circle?" is a question of its own
    if command.intent == retry.intent and command.intent != Intent.ANSWER:
        return None  # "grab the blue one" again: a full command, run as such
    obj = command.object
    if not referents.has_description(obj):
        if command.unknown_words:
            from teachbot.dialogue.flows import word

            unknown = command.unknown_words[0]
            ctx.finish()
            return word.start(ctx, replace(retry, text="", unknown_words=[unknown]))
        return None
    ctx.finish()
    merged = replace(retry, object=replace(obj, place=obj.place or retry.object.place))
    return ctx.route(merged)  # the waiting command may be a question ("where is")


def names_an_unknown_object(ctx: Context, command: Command) -> bool:
    """True when the object is a noun the robot has no concept for ("bring me the
    phone": the parser's head noun in ``object.word``, or a type not in memory)."""
    desc = command.object
    if desc.type is not None:
        return desc.word is not None and not ctx.store.has_concept(desc.type)
    if not desc.word:
        return False
    return ctx.store.concept_for_word(desc.word, command.language) is None


def unknown_object(ctx: Context, command: Command) -> str:
    """Say the robot does not know what the thing looks like and ask what it is:
    a known name makes it a synonym, anything else starts the learning dialogue
    (seed 000); then the command is carried out."""
    from teachbot.dialogue.flows import word

    desc = command.object
    surface = desc.word or desc.type or ""
    retry = replace(command, unknown_words=[surface])
    ctx.wait("word_meaning", word.WordMeaning(word=surface, language=command.language, retry=retry))
    noun = ctx.noun(desc.type, word=surface if ctx.language == "ar" else None)
    if ctx.language == "en":
        # "my glasses": a plural-looking English noun takes "look", not "looks".
        plural = surface.endswith("s") and not surface.endswith("ss")
        noun = replace(noun, plural=plural)
    return ctx.say(
        "unknown_look", noun, phrase=ctx.phrase(type=desc.type, word=surface, definite=True)
    )


def ask_missing(ctx: Context, command: Command) -> str:
    ctx.wait("syntax_missing", Missing(retry=command, missing="object"))
    verb = str(command.intent.value)
    return ctx.say("ask_missing_object", verb=ctx.phrasing.verb(verb, None))


def act(ctx: Context, command: Command) -> str:
    from teachbot.dialogue.flows import learn

    desc = command.object
    found, level = ctx.view.graded_matches(desc)
    phrase = ctx.desc_phrase(desc)
    if found and level == 1 and command.intent == Intent.FIND:
        # Seed 002 find dialogue: point, but say that it is not sure.
        target = found[0]
        ctx.refer(target, desc.type, desc.word)
        result = ctx.do("point_at", target, target=target.id)
        where = ctx.where_in_view(target)
        if not result.ok:
            return ctx.action_reply(
                result, "found", phrase=phrase, noun=ctx.desc_noun(desc), verb="point", where=where
            )
        return ctx.say("found_unsure", ctx.desc_noun(desc), phrase=phrase, where=where)
    if found and level == 1 and len(found) == 1:
        level = 2  # the only object that fits what is known: act on it
    if not found or level < 2:
        if desc.type and not ctx.store.has_concept(desc.type):
            return learn.start(
                ctx, command, learn.Learning(name=desc.type, retry=command, language=ctx.language)
            )
        if not found and desc.type not in (None, "thing"):
            instead = ctx.view.alternatives(desc)
            if instead:
                return offer(ctx, command, instead[0])
        return ctx.say("not_sure", phrase=ctx.desc_phrase(desc, definite=False))
    return act_on(ctx, command, found[0], desc, several=len(found))


def act_on(
    ctx: Context,
    command: Command,
    target: SeenObject,
    desc: ObjectDescription,
    *,
    sure: bool = True,
    several: int = 1,
) -> str:
    """Do the command's action on ``target`` and say what came of it."""
    ctx.refer(target, desc.type, desc.word)
    phrase = ctx.desc_phrase(desc)
    noun = ctx.desc_noun(desc)
    where = ctx.where_in_view(target)
    if command.intent == Intent.FIND:
        result = ctx.do("point_at", target, target=target.id)
        if several > 1:
            found_text = ctx.say(
                "found_several",
                noun,
                count=ctx.phrasing.count(
                    several, noun, concept=desc.type or desc.shape, accusative=True
                ),
                phrase=phrase,
                where=where,
            )
            return found_text
        if result.ok and not result.imagined:
            return ctx.say("found_pointing", noun, phrase=phrase, where=where)
        if result.ok:
            return ctx.say("imagined_point_at", noun, phrase=phrase, where=where)
        # Found but could not point: say where it is, and nothing about pointing.
        return ctx.say("found", noun, phrase=phrase, where=where)
    verb, method, done = _ACTIONS[command.intent]
    result = ctx.do(method, target, target=target.id)
    if result.ok:
        remember_seen(ctx, target, desc)
        if command.intent == Intent.GRIP:
            ctx.holding = (target, label_for(ctx, target, desc))
        elif command.intent == Intent.BRING:
            ctx.holding = None  # handed over to the user
    return ctx.action_reply(result, done, phrase=phrase, noun=noun, verb=verb)


def label_for(ctx: Context, obj: SeenObject, desc: ObjectDescription) -> str | None:
    label = desc.type or (ctx.recognise(obj) or (None, 0))[0]
    return label if label and label != "thing" and ctx.store.has_concept(label) else None


def remember_seen(ctx: Context, obj: SeenObject, desc: ObjectDescription) -> None:
    label = desc.type or (ctx.recognise(obj) or (None, 0))[0]
    if label and label != "thing" and ctx.store.has_concept(label):
        ctx.store.record_object(label, colour=obj.colour, shape=obj.shape, speaker=ctx.speaker)
        ctx.forget_recognitions()


def release(ctx: Context) -> str:
    held = ctx.holding
    noun = ctx.noun(held[1], held[0].shape) if held else None
    result = ctx.do("release", target=held[0].id if held else None)
    if result.ok:
        ctx.holding = None
    return ctx.action_reply(result, "released", phrase="", noun=noun, verb="release")


def put(ctx: Context, command: Command) -> str:
    place = command.target_place or command.object.place
    if place is None:
        ctx.wait("syntax_missing", Missing(retry=command, missing="place"))
        return ctx.say("ask_missing_place", ctx.desc_noun(command.object))
    where = place_words(ctx, [place])
    desc = replace(command.object, place=None)
    # "put it ...": what the robot holds, if it holds something; else the referent.
    target = None
    if ctx.holding is None or referents.has_description(desc):
        target = referents.resolve(command, ctx.referent, ctx.visible())
    if target is not None and ctx.referent is not None:
        desc = ctx.referent.description()
    elif target is None and referents.has_description(desc):
        found, sure = ctx.view.matches(desc)
        if found and sure:
            target = found[0]
    if target is None and not referents.has_description(desc) and ctx.holding is not None:
        # "put it on the table": what the robot holds.
        held, label = ctx.holding
        desc = ObjectDescription(type=label, colour=held.colour, shape=held.shape)
        target = held
    noun = ctx.desc_noun(desc)
    held = ctx.holding is not None and target is not None and ctx.holding[0].id == target.id
    result = ctx.do("put", place, None if held else target, target=place)
    if not result.ok:
        return ctx.action_reply(
            result, "put_done", phrase=ctx.desc_phrase(desc), noun=noun, verb="put", where=where
        )
    if target is not None:
        ctx.refer(target, desc.type, desc.word)
    ctx.holding = None
    if referents.has_description(desc):
        # A real put puts it there (the robot made it so); an imagined one is
        # only what the user asked for.
        source = "told" if result.imagined else "seen"
        ctx.store.set_place(
            place,
            type=desc.type,
            colour=desc.colour,
            shape=desc.shape,
            source=source,
            speaker=ctx.speaker,
        )
        if source == "seen":
            ctx.seen_here.add((desc.type, desc.colour, desc.shape))
    return ctx.action_reply(
        result, "put_done", phrase=ctx.desc_phrase(desc), noun=noun, verb="put", where=where
    )


def offer(ctx: Context, command: Command, other: SeenObject) -> str:
    """ "I see no orange ball; there is an orange cube. Shall I take it?" -- say
    what is there instead and wait for yes / no (never act on it unasked)."""
    desc = command.object
    other_type = ctx.seen_type(other)
    noun = ctx.noun(other_type, other.shape)
    verb = (
        _ACTIONS[command.intent][0]
        if command.intent in _ACTIONS
        else ("put" if command.intent == Intent.PUT else "point")
    )
    ctx.refer(other, other_type, ctx.seen_word(other, other_type))
    ctx.wait("offer_other", Offer(command=command, obj=other, type=other_type))
    return ctx.say(
        "see_instead",
        noun,
        phrase=ctx.phrase(
            type=desc.type, colour=desc.colour, shape=desc.shape, word=desc.word, article=False
        ),
        other=ctx.seen_phrase(other),
        verb=ctx.phrasing.verb(verb, noun),
    )


def _answer_offer(ctx: Context, command: Command) -> str | None:
    pending: Offer = ctx.pending
    other = pending.obj
    if command.intent == Intent.YES:
        ctx.finish()
        now = referents.visible(ctx.referent, ctx.visible()) or other
        desc = ObjectDescription(
            type=pending.type,
            colour=now.colour,
            shape=now.shape,
            word=ctx.seen_word(now, pending.type),
            place=pending.command.object.place,
        )
        retry = replace(pending.command, object=desc)
        if retry.intent == Intent.PUT:
            return put(ctx, retry)
        return act_on(ctx, retry, now, desc)
    if command.intent == Intent.NO:
        ctx.finish()
        return ctx.say("offer_declined", ctx.noun(pending.type, other.shape))
    return None
