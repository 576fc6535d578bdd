"""A new word: "I do not know the word 'zorb'. What does it mean?"."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from teachbot.dialogue.flows.common import concept_id
from teachbot.types import Command, Intent

if TYPE_CHECKING:
    from teachbot.dialogue.context import Context

ANSWERISH = (Intent.ANSWER, Intent.YES, Intent.NO, Intent.TEACH, Intent.TELL_PLACE, Intent.UNKNOWN)


@dataclass
class WordMeaning:
    """``word_meaning`` holds the word asked about and the command it came in."""

    word: str
    language: str
    retry: Command


def start(ctx: Context, command: Command) -> str:
    word = command.unknown_words[0]
    ctx.wait("word_meaning", WordMeaning(word=word, language=command.language, retry=command))
    return ctx.say("ask_word_meaning", word=word)


def answer(ctx: Context, command: Command) -> str | None:
    from teachbot.dialogue.flows import learn, teach

    pending: WordMeaning = ctx.pending
    command = ctx.resolve_words(command)
    word, language, retry = pending.word, pending.language, pending.retry
    if command.intent not in ANSWERISH or teach.names_seen_subject(ctx, command):
        return None  # "the blue square is a book": a new lesson, not what the word means
    obj = command.object
    meaning = obj.type or obj.colour or obj.shape or obj.place or obj.size
    if meaning is not None and not ctx.store.has_concept(meaning):
        meaning = None  # a slot naming nothing the robot knows: learn it as new below
    if meaning is not None and command.intent != Intent.NO:
        ctx.store.add_word(word, language, meaning, speaker=ctx.speaker)
        ctx.teach_lexicon(word, language, meaning, ctx.store.kind_of(meaning) or "type")
        ctx.finish()
        reply = ctx.say("learned_word", word=word, meaning=ctx.concept_name(meaning))
        if retry.text or retry.unknown_words:
            fixed = ctx.reparse(retry)
            if word in fixed.unknown_words:  # the parser did not pick the new word up
                fixed = ctx.resolve_words(fixed)
            if fixed.intent != Intent.UNKNOWN or fixed.object.type:
                reply += " " + ctx.route(fixed)
        return reply
    # Not a known word: it names something new; learn it (seed 000: type, colour, shape, use).
    ctx.finish()
    learning = learn.Learning(
        name=concept_id(word, language),
        surface=word,
        language=language,
        retry=retry if retry.text else None,
        is_new=True,
        colour=retry.object.colour,
        shape=retry.object.shape,
    )
    learning.asked.add("type")
    if command.intent != Intent.NO and command.unknown_words:
        # "it is an animal": the unknown word names its kind.
        learning.category = concept_id(" ".join(command.unknown_words[-1:]), language)
        learning.asked.add("category")
    elif command.intent != Intent.NO and command.object.category:
        learning.category = command.object.category
        learning.asked.add("category")
    return learn.next_question(ctx, learning)
