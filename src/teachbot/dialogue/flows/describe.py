"""Describe: what is in view, what the robot knows at a place, what a concept is."""

from __future__ import annotations

from typing import TYPE_CHECKING

from teachbot.dialogue import replies
from teachbot.dialogue.referents import mentions_pronoun
from teachbot.types import Command, Intent

if TYPE_CHECKING:
    from teachbot.dialogue.context import Context


def wants(command: Command) -> bool:
    """True for the utterances this flow answers."""
    obj = command.object
    if command.intent in (Intent.DESCRIBE, Intent.WHAT) and only_place(command):
        return True
    if command.intent == Intent.DESCRIBE:
        return True
    # "look" alone describes; "look at it" / أشر إليه points at the referent.
    return command.intent == Intent.LOOK and obj.is_empty() and not mentions_pronoun(command)


def only_place(command: Command) -> bool:
    obj = command.object
    return obj.place is not None and obj.type is None and obj.colour is None and obj.shape is None


def start(ctx: Context, command: Command) -> str:
    from teachbot.dialogue.flows import places, questions

    obj = command.object
    if only_place(command):
        return places.contents(ctx, obj.place)  # type: ignore[arg-type]
    if command.intent == Intent.DESCRIBE and obj.type is not None:
        return questions.about_concept(ctx, obj.type)
    return scene(ctx)


def answer(ctx: Context, command: Command) -> str | None:
    return None  # describing never waits for an answer


def scene(ctx: Context) -> str:
    objects = sorted(ctx.visible(), key=lambda o: o.position[0])
    if not objects:
        return ctx.say("see_nothing")
    items = []
    for obj in objects:
        x = obj.position[0]
        key = "left" if x < 0.4 else "right" if x > 0.6 else "centre"
        items.append(f"{ctx.seen_phrase(obj)} {replies.POSITIONS[key][ctx.language]}")
    if len(objects) == 1:
        ctx.refer(objects[0])
    return ctx.say(
        "see_objects",
        count=ctx.phrasing.count(len(objects), accusative=True),  # أرى شيئين
        items=replies.join_items(items, ctx.language),
    )
