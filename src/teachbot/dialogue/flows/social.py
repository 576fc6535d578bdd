"""Small talk a new user opens with: greetings and thanks, and "what do you know?".

None of these waits for an answer; a greeting or a thank-you in the middle of
a question leaves the question open (it is not an answer to it).
"""

from __future__ import annotations

import re
from typing import TYPE_CHECKING

from teachbot.dialogue import replies
from teachbot.dialogue.flows.common import place_words
from teachbot.language.arabic import normalise
from teachbot.types import Command

if TYPE_CHECKING:
    from teachbot.dialogue.context import Context

_GREETINGS = {
    "hello",
    "hi",
    "hey",
    "hello robot",
    "hi robot",
    "hi there",
    "good morning",
    "good afternoon",
    "good evening",
    "مرحبا",
    "مرحبا بك",
    "اهلا",
    "اهلا بك",
    "اهلا وسهلا",
    "السلام عليكم",
    "صباح الخير",
    "مساء الخير",
}
_THANKS = {
    "thanks",
    "thank you",
    "thank you very much",
    "thanks a lot",
    "thanks robot",
    "thank you robot",
    "great thanks",
    "good job",
    "well done",
    "شكرا",
    "شكرا لك",
    "شكرا جزيلا",
    "احسنت",
    "ممتاز شكرا",
}
_KNOW = (
    re.compile(r"\bwhat (?:do|did) you (?:know|learn|remember)\b|\bwhat have you learn"),
    re.compile(r"ماذا (?:تعرف|تعلمت|تتذكر)|ما الذي (?:تعرفه|تعلمته)"),
)
_PUNCT = re.compile(r"[^\w\s]", re.UNICODE)


def _clean(text: str) -> str:
    return " ".join(normalise(_PUNCT.sub(" ", text.casefold())).split())


_GREETINGS_N = {_clean(w) for w in _GREETINGS}
_THANKS_N = {_clean(w) for w in _THANKS}


def small_talk(ctx: Context, command: Command) -> str | None:
    """The reply to a greeting or a thank-you, else None."""
    text = _clean(command.text)
    if text in _GREETINGS_N:
        return ctx.say("hello_again")
    if text in _THANKS_N:
        return ctx.say("welcome")
    return None


def asks_what_known(command: Command) -> bool:
    """ "what do you know?" / ماذا تعرف؟ (about everything, not about one kind)."""
    text = command.text.casefold()
    return any(p.search(text) or p.search(normalise(text)) for p in _KNOW)


def what_known(ctx: Context, limit: int = 6) -> str:
    """The objects the robot has learned (newest first), with a told place."""
    learned = [o for o in ctx.store.objects() if getattr(o, "type", None)]
    if not learned:
        return ctx.say("know_nothing_yet")
    items = []
    for rec in list(reversed(learned))[:limit]:
        phrase = ctx.phrase(type=rec.type, colour=getattr(rec, "colour", None))
        place = getattr(rec, "place", None)
        if place:
            phrase += " " + place_words(ctx, [place])
        items.append(phrase)
    return ctx.say(
        "know_objects",
        count=ctx.phrasing.count(len(learned), accusative=True),
        items=replies.join_items(items, ctx.language),
    )
