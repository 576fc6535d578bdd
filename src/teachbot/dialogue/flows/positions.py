"""Objects named by where they are in view: "the one on the right", "grab the
left one", الذي على اليمين; and "how many objects do you see?" / كم شيئا ترى؟.

A position word picks one object in view by its horizontal place in the
image (the same thirds ``describe`` uses: left < 0.4 < middle < 0.6 < right);
the command then carries that object's colour and shape, so the act flows
match it like any described object.
"""

from __future__ import annotations

import re
from dataclasses import replace
from typing import TYPE_CHECKING

from teachbot.dialogue import referents
from teachbot.language.arabic import normalise
from teachbot.types import Command, Intent, ObjectDescription

if TYPE_CHECKING:
    from teachbot.dialogue.context import Context
    from teachbot.dialogue.ports import SeenObject

_SIDES = {
    "left": "left",
    "leftmost": "left",
    "right": "right",
    "rightmost": "right",
    "middle": "middle",
    "centre": "middle",
    "center": "middle",
    normalise("يسار"): "left",
    normalise("اليسار"): "left",
    normalise("يمين"): "right",
    normalise("اليمين"): "right",
    normalise("وسط"): "middle",
    normalise("الوسط"): "middle",
    normalise("المنتصف"): "middle",
}
_HOW_MANY = re.compile(r"\bhow many\b|^\s*كم\s", re.IGNORECASE)


def side_asked(command: Command) -> str | None:
    """ "left" / "right" / "middle" when the utterance names one and no looks."""
    obj = command.object
    if command.intent == Intent.PUT or referents.mentions_pronoun(command):
        return None  # "put it on the left": a place, and "it" is the referent
    if obj.colour is not None or (obj.type is not None and obj.type != "thing"):
        return None
    if obj.shape is not None:
        return None
    words = [normalise(w) for w in referents.words_of(command.text)]
    sides = {_SIDES[w] for w in words if w in _SIDES}
    return sides.pop() if len(sides) == 1 else None


def at_side(objects: list[SeenObject], side: str) -> SeenObject | None:
    """The object furthest to that side (nearest the middle for "middle"), if
    it is really on that side of the view."""
    if not objects:
        return None
    if side == "left":
        best = min(objects, key=lambda o: o.position[0])
        return best if best.position[0] < 0.5 or len(objects) > 1 else None
    if side == "right":
        best = max(objects, key=lambda o: o.position[0])
        return best if best.position[0] > 0.5 or len(objects) > 1 else None
    return min(objects, key=lambda o: abs(o.position[0] - 0.5))


def by_side(ctx: Context, command: Command) -> Command | None:
    """The command with the object at the named side described by its looks,
    or None when it names no side or nothing is in view there."""
    side = side_asked(command)
    if side is None:
        return None
    target = at_side(ctx.visible(), side)
    if target is None:
        return None
    kind = ctx.seen_type(target)  # "the black can", as "what do you see?" calls it
    ctx.refer(target, kind, ctx.seen_word(target, kind))
    looks = ObjectDescription(
        type=kind, colour=target.colour, shape=target.shape, word=ctx.seen_word(target, kind)
    )
    return replace(command, object=looks, unknown_words=[], target_place=command.target_place)


def asks_how_many(command: Command) -> bool:
    return bool(_HOW_MANY.search(command.text))


_NEXT_TO = re.compile(
    r"(?:\bnext to|\bbeside|\bnear)\s+(.+?)\s*[?.!؟]*\s*$"
    r"|(?:بجانب|بجوار|قرب|جنب)\s+(.+?)\s*[?.!؟]*\s*$",
    re.IGNORECASE,
)


def next_to_asked(command: Command) -> str | None:
    """ "what is next to the blue square?" / ما الذي بجانب المربع الأزرق؟ -> the
    words naming the object to look beside, else None."""
    if command.intent not in (Intent.WHAT, Intent.DESCRIBE, Intent.WHERE):
        return None
    if not re.match(r"\s*(?:what|which|ما|ماذا)\b", command.text, re.IGNORECASE):
        return None  # "where is the ball near the door?" is not this question
    match = _NEXT_TO.search(command.text)
    if match is None:
        return None
    return match.group(1) or match.group(2)


def next_to(ctx: Context, command: Command, anchor_words: str) -> str:
    """The object in view nearest to the one named (by image position)."""
    anchor_cmd = ctx.parse_text(anchor_words, command.language)
    desc = anchor_cmd.object if anchor_cmd is not None else ObjectDescription()
    if not referents.has_description(desc):
        return ctx.say("not_understood")
    found, sure = ctx.view.matches(desc)
    if not found or not sure:
        return ctx.say("not_sure", phrase=ctx.desc_phrase(desc, definite=False))
    anchor = found[0]
    others = [o for o in ctx.visible() if o.id != anchor.id]
    if not others:
        return ctx.say("next_to_nothing", anchor=ctx.seen_phrase(anchor, definite=True))

    def distance(o: SeenObject) -> float:
        return (o.position[0] - anchor.position[0]) ** 2 + (o.position[1] - anchor.position[1]) ** 2

    nearest = min(others, key=distance)
    ctx.refer(nearest)
    return ctx.say(
        "next_to",
        anchor=ctx.seen_phrase(anchor, definite=True),
        other=ctx.seen_phrase(nearest),
    )
