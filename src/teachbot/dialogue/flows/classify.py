"""Classification (seed 002): "what is this?" -> "This is a red ball. Am I right?".

The confirmation, a correction ("no, it is a ball", a bare "ball", "it's not
an apple, it's a tomato", لا، إنها كرة) and a "no" all apply to the object
asked about -- the referent -- and to nothing else.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import TYPE_CHECKING

from teachbot.dialogue import referents
from teachbot.dialogue.flows.common import concept_id, learn_instance
from teachbot.types import Command, Intent, ObjectDescription

if TYPE_CHECKING:
    from teachbot.dialogue.context import Context
    from teachbot.dialogue.ports import SeenObject

#: What follows the last of these in a correction is the right name.
_CORRECTION_TAIL = re.compile(
    r"(?:\bit's|\bit is|\bits|\bthis is|\bthat's|\bthat is|إنها|إنه|انها|انه|هذه|هذا|بل)\s+",
    re.IGNORECASE,
)
_NEGATION = re.compile(r"\b(?:not|isn't|no)\b|ليست|ليس|^\s*لا\b|^\s*لا،", re.IGNORECASE)


@dataclass
class ClassifyConfirm:
    """``classify_confirm`` holds the object asked about and the label proposed."""

    obj: SeenObject
    label: str


def start(ctx: Context, command: Command) -> str:
    from teachbot.dialogue.flows import learn

    desc = _looks(ctx, command.object, command)
    target = referents.resolve(command, ctx.referent, ctx.visible()) or ctx.view.in_focus(desc)
    if target is None and (desc.colour or desc.shape):
        return ctx.say("not_sure", phrase=ctx.desc_phrase(desc, definite=False))
    if target is None:
        return ctx.say("see_nothing")
    label = ctx.recognise(target)
    ctx.refer(target, label[0] if label else None)
    if label is None:
        noun = ctx.noun(None, target.shape)
        learning = learn.Learning(
            obj=target, colour=target.colour, shape=target.shape, language=ctx.language
        )
        learning.asked.add("type")
        ctx.wait("learn_type", learning)
        if ctx.view.decides_unknown:
            # The camera's calibrated "unknown" reaches the reply, with what it looks like.
            kind = ctx.view.kind_concept(target)
            return ctx.say(
                "unknown_this_one",
                ctx.noun(kind, target.shape),
                phrase=ctx.phrase(
                    type=kind,
                    colour=target.colour,
                    shape=target.shape,
                    word=ctx.seen_word(target, kind),
                ),
            )
        return ctx.say(
            "unknown_object",
            noun,
            phrase=ctx.phrase(
                colour=target.colour,
                shape=target.shape,
                article=False,
                definite=ctx.language == "ar",
            ),
        )
    ctx.wait("classify_confirm", ClassifyConfirm(obj=target, label=label[0]))
    noun = ctx.noun(label[0])
    phrase = ctx.phrase(
        type=label[0],
        colour=target.colour,
        shape=target.shape,
        word=ctx.seen_word(target, label[0]),
    )
    return ctx.say("this_is" if label[1] >= 0.6 else "this_is_unsure", noun, phrase=phrase)


def _looks(ctx: Context, desc: ObjectDescription, command: Command) -> ObjectDescription:
    """The description to pick the object by: "this orange circle" names a colour,
    not the fruit; "this cube" looks like a cube is known to look."""
    if desc.type is None:
        return desc
    colour, shape = desc.colour, desc.shape
    if colour is None and ctx.lexicon is not None and hasattr(ctx.lexicon, "lookup"):
        for token in referents.words_of(command.text):
            try:
                senses = ctx.lexicon.lookup(token, command.language)
            except Exception:
                continue
            if any(s.concept == desc.type for s in senses):
                colour = next((s.concept for s in senses if s.kind == "colour"), None)
                if colour:
                    break
    props = ctx.store.properties(desc.type) if ctx.store.has_concept(desc.type) else {}
    if colour is None and shape is None:
        shape = (props.get("shape") or [None])[0]
    return ObjectDescription(colour=colour, shape=shape)


def answer(ctx: Context, command: Command) -> str | None:
    from teachbot.dialogue.flows import learn, teach

    pending: ClassifyConfirm = ctx.pending
    target, label = pending.obj, pending.label
    correction = correction_name(ctx, command, label)
    if correction is not None:
        name, surface = correction
        ctx.finish()
        return teach.confirm(ctx, command, name, surface, target, replaces=label)
    if command.intent in (Intent.TEACH, Intent.ANSWER) and command.object.type == label:
        ctx.finish()  # "ball": the same name in other words; confirm it for this object
        return teach.confirm(ctx, command, label, None, target)
    if command.intent == Intent.YES:
        learn_instance(ctx, label, target)
        ctx.finish()
        return ctx.say("glad_right", ctx.noun(label))
    if command.intent == Intent.NO:
        learning = learn.Learning(
            obj=target,
            colour=target.colour,
            shape=target.shape,
            language=ctx.language,
            replaces=label,
        )
        learning.asked.add("type")
        ctx.finish()
        ctx.wait("learn_type", learning)
        return ctx.say("ask_type", ctx.noun(None, target.shape))
    return None


def correct_referent(ctx: Context, command: Command) -> str | None:
    """ "no, it is a cup" with no question pending: a correction of the object
    under discussion (still in view), confirmed before it is learned; else None."""
    from teachbot.dialogue.flows import teach

    if ctx.referent is None:
        return None
    target = referents.visible(ctx.referent, ctx.visible())
    if target is None:
        return None
    label = ctx.referent.type
    correction = correction_name(ctx, command, label or "")
    if correction is None:
        return None
    name, surface = correction
    return teach.confirm(ctx, command, name, surface, target, replaces=label)


def correction_name(ctx: Context, command: Command, label: str) -> tuple[str, str | None] | None:
    """The right name in a correction, as (concept, new surface word or None)."""

    if command.intent not in (Intent.NO, Intent.TEACH, Intent.ANSWER, Intent.UNKNOWN):
        return None
    said = command.object.type
    negated = bool(_NEGATION.search(command.text)) or command.intent == Intent.NO
    if said is not None and said != label and not command.unknown_words:
        return said, None
    if said is not None and said == label and not negated:
        return None  # "it is an apple": a yes in other words
    # "it's not an apple, it's a tomato": the name after the last "it's".
    parts = _CORRECTION_TAIL.split(command.text)
    tail = parts[-1].strip(" .!?،؟") if len(parts) > 1 else ""
    if tail:
        fresh = ctx.parse_text(tail, command.language)
        if fresh is not None and fresh.object.type and fresh.object.type != label:
            return fresh.object.type, None
        words = fresh.unknown_words if fresh is not None else []
        if words:
            surface = " ".join(words)
            return concept_id(surface, command.language), surface
    if command.unknown_words and command.intent in (Intent.TEACH, Intent.ANSWER):
        surface = " ".join(command.unknown_words)
        return concept_id(surface, command.language), surface
    return None
