"""Base motion by command ("turn left", "move forward 20 cm"), told from its result."""

from __future__ import annotations

from typing import TYPE_CHECKING

from teachbot.types import Command

if TYPE_CHECKING:
    from teachbot.dialogue.session import Session

_WHERE = {
    "forward": {"en": "forward", "ar": "إلى الأمام"},
    "back": {"en": "back", "ar": "إلى الخلف"},
    "left": {"en": "to the left", "ar": "إلى اليسار"},
    "right": {"en": "to the right", "ar": "إلى اليمين"},
}


def start(ctx: Session, command: Command) -> str:
    motion = command.drive
    if motion is None:
        return ctx.say("not_understood")
    where = _WHERE.get(motion.direction, {}).get(ctx.language, motion.direction)
    result = ctx.do("drive", motion, target=motion.direction)
    return ctx.action_reply(result, "drove", phrase="", noun=None, verb="drive", where=where)


def answer(ctx: Session, command: Command) -> str | None:
    return None  # driving never waits for an answer
