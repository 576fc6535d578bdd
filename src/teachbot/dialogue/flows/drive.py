"""Base motion by command ("turn left", "move forward 20 cm"), told from its result."""

from __future__ import annotations

from typing import TYPE_CHECKING

from teachbot.types import Command

if TYPE_CHECKING:
    from teachbot.dialogue.context import Context

_VERB = {
    # direction: (English, Arabic), each a verb phrase after "I would" / كنت س
    "forward": ("move forward", "أتقدم إلى الأمام"),
    "back": ("move back", "أرجع إلى الخلف"),
    "left": ("turn left", "أستدير إلى اليسار"),
    "right": ("turn right", "أستدير إلى اليمين"),
}


def motion_words(direction: str, amount: float | None, language: str) -> str:
    """ "turn left by 30 degrees" / أستدير إلى اليسار 30 درجة."""
    en, ar = _VERB.get(direction, (f"move {direction}", f"أتحرك {direction}"))
    turn = direction in ("left", "right")
    if language == "en":
        if amount is None:
            return en
        return f"{en} by {amount:g} degrees" if turn else f"{en} by {amount:g} m"
    if amount is None:
        return ar
    return f"{ar} {amount:g} درجة" if turn else f"{ar} {amount:g} متر"


def start(ctx: Context, command: Command) -> str:
    motion = command.drive
    if motion is None:
        return ctx.say("not_understood")
    where = motion_words(motion.direction, motion.amount, ctx.language)
    result = ctx.do("drive", motion, target=motion.direction)
    return ctx.action_reply(result, "drove", phrase="", noun=None, verb="drive", where=where)


def answer(ctx: Context, command: Command) -> str | None:
    return None  # driving never waits for an answer
