"""A misspelt command: "brign the red ball" -> "Did you mean "bring the red ball"?".

Asked only when the command as typed would fail (its words are not all
known) and the same text with each unknown word replaced by its closest
known word (:mod:`teachbot.language.spelling`) reads as a whole command
with every word known. "yes" carries out the respelt command; "no" takes
the words as typed (a new word to learn, as without the question); anything
else is a new command and drops the question.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from teachbot.language.spelling import respell, respelt_text
from teachbot.types import Command, Intent

if TYPE_CHECKING:
    from teachbot.dialogue.context import Context

#: Commands whose unknown words may be slips: requests and questions about
#: things. A lesson ("this is a wug", "my name is Ahmed") names something
#: new on purpose and is never respelt.
RESPELT_INTENTS = (
    Intent.UNKNOWN, Intent.FIND, Intent.BRING, Intent.GRIP, Intent.TRACK, Intent.LOOK,
    Intent.PUT, Intent.WHERE, Intent.WHAT, Intent.WHAT_COLOUR, Intent.DESCRIBE,
)


@dataclass
class DidYouMean:
    """``did_you_mean`` holds the command as typed and as respelt."""

    typed: Command
    respelt: Command
    text: str


def suggestion(ctx: Context, command: Command) -> tuple[Command, str] | None:
    """The respelt command and its text when ``command`` looks misspelt, else None."""
    if not command.text or not command.unknown_words or command.intent not in RESPELT_INTENTS:
        return None
    lexicon = ctx.lexicon
    if lexicon is None or not hasattr(lexicon, "forms"):
        return None
    known = [form for form, _concept, _kind in lexicon.forms(command.language)]
    fixes = respell(command.unknown_words, known, language=command.language)
    if not fixes:
        return None
    text = respelt_text(command.text, fixes, language=command.language)
    respelt = ctx.parse_text(text, command.language)
    if respelt is None or respelt.unknown_words or respelt.intent == Intent.UNKNOWN:
        return None  # the respelt words do not make a command either
    return respelt, text


def start(ctx: Context, command: Command) -> str | None:
    """Ask "did you mean ...?" for a misspelt command; None when it does not look misspelt."""
    found = suggestion(ctx, command)
    if found is None:
        return None
    respelt, text = found
    ctx.wait("did_you_mean", DidYouMean(typed=command, respelt=respelt, text=text))
    return ctx.say("did_you_mean", text=text.strip().rstrip("?.!؟").rstrip())


def answer(ctx: Context, command: Command) -> str | None:
    pending: DidYouMean = ctx.pending
    if command.intent == Intent.YES:
        ctx.finish()
        return ctx.route(pending.respelt)
    if command.intent == Intent.NO:
        ctx.finish()
        return ctx.route(pending.typed)  # the words as typed: learn what is new
    return None
