"""Places (seed 000 Fig. 16.e-f): "where is the ball?", "the ball is in the kitchen",
"the table is in the kitchen", "what is in the kitchen?".

"Where is X?" answers from an X in plain view first, then from memory; an
answer the robot has to ask for ("Where is it?") applies to X only: "the
banana is in the kitchen" while it asks about the mug is a statement about
the banana, stored for the banana, and the question is dropped.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

from teachbot.dialogue import referents, replies
from teachbot.dialogue.flows.common import concept_id, place_words
from teachbot.types import Command, Intent, ObjectDescription

if TYPE_CHECKING:
    from teachbot.dialogue.context import Context

ANSWERISH = (Intent.ANSWER, Intent.YES, Intent.NO, Intent.TEACH, Intent.TELL_PLACE, Intent.UNKNOWN)


@dataclass
class WherePlace:
    """``where_place`` holds the object asked about."""

    desc: ObjectDescription
    asked_again: bool = False


def start(ctx: Context, command: Command) -> str:
    from teachbot.dialogue.flows import act

    if command.intent == Intent.TELL_PLACE:
        return tell_place(ctx, command)
    desc = command.object
    target = referents.resolve(command, ctx.referent, ctx.visible())
    if target is not None and ctx.referent is not None:
        desc = ctx.referent.description()
    if not referents.has_description(desc):
        return act.ask_missing(ctx, command)
    return where(ctx, desc)


def where(ctx: Context, desc: ObjectDescription) -> str:
    phrase = ctx.desc_phrase(desc)
    noun = ctx.desc_noun(desc)
    found, level = ctx.view.graded_matches(desc)
    # In plain view: recognised as that type, or fitting a description without a type.
    if found and (level >= 3 or (level >= 2 and desc.type is None)):
        ctx.refer(found[0], desc.type, desc.word)
        return ctx.say("in_view", noun, phrase=phrase, where=ctx.where_in_view(found[0]))
    answer = ctx.store.where_is(type=desc.type, colour=desc.colour, shape=desc.shape)
    if answer is None:
        ctx.wait("where_place", WherePlace(desc=desc))
        return ctx.say("ask_where", noun, phrase=phrase)
    source = answer.source or ""
    if source == "seen":
        key = (answer.object.type, answer.object.colour, answer.object.shape)
        if key not in ctx.seen_here and (desc.type, desc.colour, desc.shape) not in ctx.seen_here:
            source = "seen_before"
    how = replies.HOW_KNOWN.get(source, {}).get(ctx.language, "")
    how = how.format(**ctx.phrasing.agreement(noun)) if how else ""
    return ctx.say("is_at", noun, phrase=phrase, where=place_words(ctx, answer.chain), how=how)


def answer(ctx: Context, command: Command) -> str | None:
    pending: WherePlace = ctx.pending
    command = ctx.resolve_words(command)
    desc = pending.desc
    said = command.object
    if command.intent not in ANSWERISH:
        return None
    if said.type is not None and said.type != desc.type:
        return None  # "the banana is in the kitchen": about another object
    if (said.colour and desc.colour and said.colour != desc.colour) or (
        said.shape and desc.shape and said.shape != desc.shape
    ):
        return None
    place = said.place or command.target_place
    container = _safe_container(
        ctx, place, command.target_place if said.place and command.target_place else None
    )
    if place is None:
        if command.intent == Intent.NO:
            ctx.finish()
            return ctx.say("nothing_to_cancel")
        if command.intent == Intent.TELL_PLACE:
            return None
        words = command.unknown_words
        if words:
            # A place the robot has no word for: learn it as a new place.
            surface = " ".join(words)
            place = concept_id(surface, command.language)
            ctx.store.add_concept(
                place,
                kind="place",
                parents=["place"],
                words=[(surface, command.language)],
                speaker=ctx.speaker,
            )
            ctx.store.add_place(place, speaker=ctx.speaker)
            ctx.teach_lexicon(surface, command.language, place, "place")
        elif not pending.asked_again:
            pending.asked_again = True
            return ctx.say("ask_place_again")
        else:
            ctx.finish()
            return ctx.say("learning_given_up", ctx.desc_noun(desc))
    ctx.finish()
    return _remember_told_place(ctx, desc, place, container)


def _safe_container(ctx: Context, place: str | None, container: str | None) -> str | None:
    """The containing place, unless it would make the hierarchy circular (dropped)."""
    if place is None or container is None or container == place:
        return None
    if place in ctx.store.place_chain(container):
        return None
    return container


def contents(ctx: Context, place: str) -> str:
    """What the robot remembers at a place and the places inside it."""
    where_text = place_words(ctx, [place])
    objects = ctx.store.objects_at(place)
    if not objects:
        return ctx.say("contents_none", where=where_text)
    items = []
    for info in objects[:8]:
        phrase = ctx.phrase(
            type=None if info.type == "thing" else info.type, colour=info.colour, shape=info.shape
        )
        if info.place and info.place != place:
            phrase += " " + place_words(ctx, [info.place])
        items.append(phrase)
    return ctx.say("contents", where=where_text, items=replies.join_items(items, ctx.language))


def tell_place(ctx: Context, command: Command) -> str:
    desc = command.object
    place = desc.place or command.target_place
    target = referents.resolve(
        replace(command, object=replace(desc, place=None)), ctx.referent, ctx.visible()
    )
    if target is not None and ctx.referent is not None:
        desc = replace(ctx.referent.description(), place=place)
    if place is None or not referents.has_description(desc):
        return ctx.say("not_understood")
    if desc.type is not None and ctx.store.kind_of(desc.type) == "place":
        return _place_in_place(ctx, desc.type, place)
    container = _safe_container(
        ctx, place, command.target_place if desc.place and command.target_place else None
    )
    return _remember_told_place(ctx, desc, place, container)


def _remember_told_place(
    ctx: Context, desc: ObjectDescription, place: str, container: str | None
) -> str:
    """Store what the person told ("told", never "seen") and say it back from the memory."""
    ctx.store.set_place(
        place,
        type=desc.type,
        colour=desc.colour,
        shape=desc.shape,
        container=container,
        source="told",
        speaker=ctx.speaker,
    )
    return ctx.say(
        "place_learned",
        ctx.desc_noun(desc),
        phrase=ctx.desc_phrase(replace(desc, place=None)),
        where=place_words(ctx, ctx.store.place_chain(place)),
    )


def _place_in_place(ctx: Context, inner_place: str, place: str) -> str:
    """ "the table is in the kitchen": the place hierarchy, not an object."""
    inner = (
        place_words(ctx, [inner_place]).split(" ", 1)[-1]
        if ctx.language == "en"
        else ctx.concept_name(inner_place)
    )
    if inner_place == place or inner_place in ctx.store.place_chain(place):
        chain = ctx.store.place_chain(place)
        outer = ctx.phrase(type=place, definite=True)
        if len(chain) > 1:
            fact = f"{outer} {'is ' if ctx.language == 'en' else ''}"
            fact += place_words(ctx, chain[1:])
        else:
            fact = replies.TEMPLATES["place_in_itself"][ctx.language]
        return ctx.say("place_conflict", fact=fact)
    ctx.store.add_place(inner_place, parent=place, speaker=ctx.speaker)
    return ctx.say(
        "place_learned", phrase=inner, where=place_words(ctx, ctx.store.place_chain(place))
    )
