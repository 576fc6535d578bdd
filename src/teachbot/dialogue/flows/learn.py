"""The learning dialogue for an unknown object (seed 000): what is it, what kind of
thing, what colour, what shape, what is it for -- one question at a time.

Only answers fit: a new question ("what is this red circle?") or command
is not a name; "it is a can" is (the name is read from the text when the
parser drops a word it takes for a verb).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from teachbot.dialogue.flows.common import (
    concept_id,
    for_use,
    kind_name,
    learn_instance,
    name_in_text,
    property_name,
)
from teachbot.types import Command, Intent

if TYPE_CHECKING:
    from teachbot.dialogue.context import Context
    from teachbot.dialogue.ports import SeenObject

#: Intents an answer may have in this dialogue.
ANSWERISH = (Intent.ANSWER, Intent.YES, Intent.NO, Intent.TEACH, Intent.TELL_PLACE, Intent.UNKNOWN)
_NEGATIVE_WORDS = {"no", "nothing", "dont", "don't", "know", "unknown", "idk", "لا", "أعرف", "اعرف"}
_SLOTS = ("type", "category", "colour", "shape", "use")
_QUESTION = {
    "type": "ask_type",
    "category": "ask_category",
    "colour": "ask_colour",
    "shape": "ask_shape",
    "use": "ask_use",
}


@dataclass
class Learning:
    """What the learning dialogue has gathered so far (the ``learn_*`` states hold it)."""

    name: str | None = None
    surface: str | None = None  # the word the user used for the new name
    language: str = "en"
    category: str | None = None
    colour: str | None = None
    shape: str | None = None
    use: str | None = None
    obj: SeenObject | None = None
    retry: Command | None = None
    asked: set[str] = field(default_factory=set)
    is_new: bool = True
    replaces: str | None = None  # a wrong label the user rejected for ``obj``


def start(ctx: Context, command: Command, learning: Learning | None = None) -> str:
    """Learn about ``learning.name`` (or the unknown object the command is about)."""
    if learning is None:
        learning = Learning(name=command.object.type, language=ctx.language, retry=command)
    return next_question(ctx, learning)


def next_question(ctx: Context, learning: Learning) -> str:
    """Ask the next missing slot, or store what was learned when nothing is missing."""
    name_text = ctx.phrase(type=learning.name, definite=True) if learning.name else ""
    for slot in _SLOTS:
        if slot in learning.asked:
            continue
        if slot == "type" and learning.name is not None:
            continue
        if slot in ("category", "use") and not learning.is_new:
            continue
        if slot == "colour" and learning.colour is not None:
            continue
        if slot == "shape" and learning.shape is not None:
            continue
        learning.asked.add(slot)
        ctx.wait(f"learn_{slot}", learning)
        noun = ctx.noun(learning.name, learning.shape)
        return ctx.say(_QUESTION[slot], noun, name=name_text)
    return _finish(ctx, learning)


def _finish(ctx: Context, learning: Learning) -> str:

    assert learning.name is not None
    name = learning.name
    properties: dict[str, str] = {}
    if learning.is_new:
        for key in ("colour", "shape"):
            if getattr(learning, key):
                properties[key] = getattr(learning, key)
    if learning.use:
        properties["used_for"] = learning.use
    surface = learning.surface or name
    ctx.store.add_concept(
        name,
        kind="type",
        parents=[learning.category] if learning.category else [],
        properties=properties,
        words=[(surface, learning.language)] if learning.is_new else [],
        speaker=ctx.speaker,
    )
    if learning.is_new:
        ctx.teach_lexicon(surface, learning.language, name, "type")
    category = ctx.store.concept(learning.category) if learning.category else None
    if learning.category and category is not None and not category.words:
        ctx.store.add_word(
            learning.category,
            learning.language,
            learning.category,
            form="base",
            speaker=ctx.speaker,
        )
        ctx.teach_lexicon(learning.category, learning.language, learning.category, "category")
    if learning.obj is not None:
        if learning.replaces and learning.replaces != name:
            unlearn = getattr(ctx.appearance, "unlearn", None)
            if unlearn is not None:
                unlearn(learning.obj, learning.replaces)
        learn_instance(ctx, name, learning.obj)
    details = []
    if learning.category:
        details.append(
            ("a kind of " if ctx.language == "en" else "نوع من ")
            + kind_name(ctx, learning.category)
        )
    for key in ("colour", "shape"):
        if properties.get(key):
            details.append(property_name(ctx, key, properties[key], name))
    if learning.use:
        details.append(for_use(ctx, learning.use))
    sep = ", " if ctx.language == "en" else "، "
    noun = ctx.noun(name, word=learning.surface if learning.language == "ar" else None)
    if not learning.is_new and learning.obj is not None:
        # A known kind seen in a new object: "this is a ball", not "now I know the ball".
        reply = ctx.say(
            "learned_object", noun, phrase=ctx.phrase(type=name, colour=learning.obj.colour)
        )
    else:
        reply = ctx.say(
            "learned_concept",
            noun,
            name=ctx.phrase(type=name, definite=True),
            details=(": " + sep.join(details)) if details else "",
        )
    ctx.finish()
    if learning.retry is not None:
        reply += " " + ctx.route(ctx.reparse(learning.retry))
    return reply


def answer(ctx: Context, command: Command) -> str | None:
    learning: Learning = ctx.pending
    command = ctx.resolve_words(command)
    slot = ctx.state.removeprefix("learn_")
    if slot == "type":
        return _answer_type(ctx, learning, command)
    # "for holding things" may read as a grip command: a use answer all the same.
    use_verbs = (Intent.GRIP, Intent.PUT, Intent.LOOK) if slot == "use" else ()
    if command.intent not in (*ANSWERISH, *use_verbs):
        return None
    if slot == "category":
        if command.intent != Intent.NO:
            category = command.object.type
            if category is None:
                words = _answer_words(command)
                if words:
                    category = concept_id(" ".join(words), ctx.language)
            if category is not None and category != learning.name:
                learning.category = category
        return next_question(ctx, learning)
    if slot in ("colour", "shape"):
        setattr(learning, slot, getattr(command.object, slot) or getattr(learning, slot))
        return next_question(ctx, learning)
    if command.intent != Intent.NO:
        learning.use = command.object.function or _function_in(ctx, command)
    return next_question(ctx, learning)


def _answer_type(ctx: Context, learning: Learning, command: Command) -> str | None:
    if command.intent == Intent.NO and command.object.type is None:
        ctx.finish()
        return ctx.say("learning_given_up", ctx.noun(None, learning.shape))
    if command.intent not in ANSWERISH:
        return None  # "what is this red circle?" is a question, not a name
    if command.intent == Intent.TELL_PLACE:
        return None
    name = command.object.type
    if name is not None:
        learning.name, learning.is_new = name, not ctx.store.has_concept(name)
        if not learning.is_new:
            learning.asked.update({"category", "use"})
    else:
        words = _answer_words(command)
        surface = " ".join(words) if words else name_in_text(command.text)
        if not surface:
            return ctx.say("ask_type", ctx.noun(None, learning.shape))
        known = ctx.store.concept_for_word(surface, command.language)
        learning.surface = None if known else surface
        learning.name = known or concept_id(surface, ctx.language)
        learning.is_new = not ctx.store.has_concept(learning.name)
        if not learning.is_new:
            learning.asked.update({"category", "use"})
    if command.object.colour:
        learning.colour = command.object.colour
    if learning.obj is not None:
        ctx.refer(learning.obj, learning.name)
    return next_question(ctx, learning)


def _answer_words(command: Command) -> list[str]:
    if command.intent in (Intent.YES, Intent.NO):
        return []
    return list(command.unknown_words) or ([command.answer] if command.answer else [])


def _function_in(ctx: Context, command: Command) -> str | None:
    """The function concept an answer names ("for playing" -> playing), or its words."""
    functions = set(ctx.store.concepts(kind="function"))
    tokens = command.text.replace("؟", " ").replace("?", " ").replace(".", " ").split()
    for token in tokens:
        if ctx.lexicon is not None and hasattr(ctx.lexicon, "lookup"):
            try:
                for sense in ctx.lexicon.lookup(token, command.language):
                    if sense.concept in functions:
                        return sense.concept
            except ValueError:
                pass
        concept = ctx.store.concept_for_word(token, command.language)
        if concept in functions:
            return concept
    words = [t for t in tokens if t.casefold() not in _NEGATIVE_WORDS]
    text = command.answer or " ".join(words[-3:])
    return text.strip() or None
