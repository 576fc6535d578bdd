"""Questions about kinds and looks: what colour, is an apple food, what fruit do
you know, what is an apple, and facts ("an apple is a fruit")."""

from __future__ import annotations

import re
from typing import TYPE_CHECKING

from teachbot.dialogue import replies
from teachbot.dialogue.flows.common import for_use, kind_name, property_name
from teachbot.dialogue.referents import mentions_pronoun, resolve, visible
from teachbot.types import Command, Intent

if TYPE_CHECKING:
    from teachbot.dialogue.context import Context

_DEMONSTRATIVES = {"this", "that", "these", "those", "هذا", "هذه", "ذلك", "تلك"}


def wants(ctx: Context, command: Command) -> bool:
    """A WHAT question about a kind (not about the object in view)."""
    from teachbot.dialogue.referents import words_of

    obj = command.object
    if obj.type is None or obj.type == "thing":
        return False
    if obj.category is not None:
        return True
    # "what is this cube?" asks about the thing in view, not for a definition.
    return not (_DEMONSTRATIVES & set(words_of(command.text)) and ctx.visible())


#: Words that ask for one property of the thing under discussion.
_PROPERTY_WORDS = {
    "used_for": (
        "used for",
        "use of",
        "for what",
        "فائدة",
        "فائدته",
        "فائدتها",
        "يستخدم",
        "تستخدم",
    ),
    "shape": ("shape", "شكل", "شكله", "شكلها"),
}


#: "what is it for?" / "what's this for": "for" ends the question.
_FOR_AT_END = re.compile(r"\bfor\s*[?.!]*\s*$")


def property_asked(command: Command) -> str | None:
    """ "what is it used for?" -> "used_for"; "what shape is it?" -> "shape"."""
    text = command.text.casefold()
    if _FOR_AT_END.search(text):
        return "used_for"
    for key, words in _PROPERTY_WORDS.items():
        if any(w in text for w in words):
            return key
    return None


def property_of_referent(ctx: Context, command: Command, key: str) -> str:
    """The use or shape of the object under discussion (or the one in focus)."""
    target = resolve(command, ctx.referent, ctx.visible()) or ctx.view.in_focus()
    if target is None:
        return ctx.say("see_nothing")
    ctx.refer(target)
    label = ctx.referent.type if ctx.referent is not None else None
    label = label or ctx.seen_type(target)  # learned label, else the kind perception sees
    phrase = ctx.phrase(
        type=label,
        shape=None if label else target.shape,
        word=ctx.seen_word(target, label),
        definite=True,
    )
    noun = ctx.noun(label, target.shape)
    if key == "shape":
        if target.shape is None:
            return ctx.say("shape_unknown", noun, name=phrase)
        if label is None:
            # named by its shape only: "it is a triangle", not "the triangle is triangle"
            shape = ctx.phrase(shape=target.shape) if ctx.language == "en" else None
            return ctx.say("shape_plain", noun, shape=shape or ctx.concept_name(target.shape))
        return ctx.say("shape_is", noun, phrase=phrase, shape=ctx.concept_name(target.shape))
    uses = ctx.store.properties(label).get("used_for", []) if label else []
    if not uses:
        return ctx.say("use_unknown", noun, name=phrase)
    return ctx.say("use_is", noun, phrase=phrase, use=for_use(ctx, uses[0]))


def start(ctx: Context, command: Command) -> str:
    from teachbot.dialogue.flows import learn

    obj = command.object
    if command.intent == Intent.WHAT_COLOUR:
        return what_colour(ctx, command)
    if command.intent == Intent.TEACH:
        return teach_fact(ctx, obj.type, category=obj.category, function=obj.function)  # type: ignore[arg-type]
    if obj.category is not None:
        return is_a(ctx, obj.type, obj.category)  # type: ignore[arg-type]
    if ctx.store.kinds_of(obj.type, kinds=("type",)):  # type: ignore[arg-type]
        return list_kinds(ctx, obj.type)  # type: ignore[arg-type]
    if not ctx.store.has_concept(obj.type):  # type: ignore[arg-type]
        return learn.start(ctx, command, learn.Learning(name=obj.type, language=ctx.language))
    return about_concept(ctx, obj.type)  # type: ignore[arg-type]


def answer(ctx: Context, command: Command) -> str | None:
    return None  # questions are answered at once


def _sep(ctx: Context) -> str:
    return ", " if ctx.language == "en" else "، "


def about_concept(ctx: Context, concept: str) -> str:
    info = ctx.store.concept(concept)
    if info is None:
        return ctx.say("kinds_none", name=concept)
    ancestors = [a for a in ctx.store.ancestors(concept) if a != "thing"][:2]
    props = ctx.store.properties(concept)
    details = []
    for key in ("colour", "shape"):
        if props.get(key):
            details.append(property_name(ctx, key, props[key][0], concept))
    for use in props.get("used_for", [])[:2]:
        details.append(for_use(ctx, use))
    parents = replies.join_items(
        [kind_name(ctx, a) for a in ancestors] or [ctx.phrase(type="thing")], ctx.language
    )
    return ctx.say(
        "know_concept",
        name=ctx.phrase(type=concept, definite=ctx.language == "ar"),
        parents=("a kind of " if ctx.language == "en" else "نوع من ") + parents
        if ancestors
        else parents,
        details=(_sep(ctx) + _sep(ctx).join(details)) if details else "",
    )


def teach_fact(ctx: Context, name: str, *, category: str | None, function: str | None) -> str:
    """ "an apple is a fruit" / "a ball is used for playing": a fact about a kind."""
    if category is not None and (category == name or ctx.store.is_a(category, name)):
        # "a thing is a toy": the kinds would go round in a circle; refuse, say why.
        return ctx.say(
            "fact_conflict",
            name=kind_name(ctx, name),
            category=ctx.phrase(type=category, definite=True),
        )
    known = (category is None or ctx.store.is_a(name, category)) and (
        function is None or function in ctx.store.properties(name).get("used_for", [])
    )
    if not known:
        # a kind named here for the first time ("a gizmo is a toy") gets its word
        # too, so "find the gizmo" is understood afterwards
        is_new = ctx.store.concept(name) is None
        ctx.store.add_concept(
            name,
            parents=[category] if category else [],
            properties={"used_for": function} if function else None,
            words=[(name, ctx.language)] if is_new else [],
            speaker=ctx.speaker,
        )
        if is_new:
            ctx.teach_lexicon(name, ctx.language, name, "type")
    details = []
    if category:
        details.append(
            ("a kind of " if ctx.language == "en" else "نوع من ") + kind_name(ctx, category)
        )
    if function:
        details.append(for_use(ctx, function))
    return ctx.say(
        "fact_known" if known else "fact_learned",
        name=ctx.phrase(type=name, definite=True),
        details=_sep(ctx).join(details),
    )


def is_a(ctx: Context, name: str, category: str) -> str:
    fields = {
        "name": ctx.phrase(type=name, definite=ctx.language == "ar"),
        "category": ctx.phrase(type=category, article=ctx.language == "en"),
    }
    noun = ctx.noun(name)
    if ctx.store.is_a(name, category):
        return ctx.say("is_a_yes", noun, **fields)
    return ctx.say("is_a_no", noun, **fields)


def list_kinds(ctx: Context, category: str) -> str:
    kinds = list(ctx.store.kinds_of(category, kinds=("type",)))
    name = ctx.concept_name(category)
    if not kinds:
        return ctx.say("kinds_none", name=name)
    return ctx.say(
        "kinds_known",
        name=name,
        items=replies.join_items([ctx.concept_name(k) for k in kinds], ctx.language),
    )


def what_colour(ctx: Context, command: Command) -> str:
    from teachbot.dialogue.flows import learn

    desc = command.object
    if desc.is_empty():
        target = resolve(command, ctx.referent, ctx.visible()) or ctx.view.in_focus()
        if target is None:
            return ctx.say("see_nothing")
        ctx.refer(target)
        label = ctx.referent.type if ctx.referent is not None else None
        label = label or (ctx.recognise(target) or (None, 0))[0]
        # "the banana is yellow", not "the yellow banana is yellow".
        phrase = ctx.phrase(type=label, shape=None if label else target.shape, definite=True)
        if target.colour is None:
            return ctx.say("colour_unknown", name=phrase)
        return ctx.say("colour_is", phrase=phrase, colour=ctx.concept_name(target.colour))
    asked = _colour_asked_of_referent(ctx, command)
    if asked is not None:
        return asked
    found, sure = ctx.view.matches(desc)
    phrase = ctx.desc_phrase(desc)
    if found and sure and found[0].colour:
        ctx.refer(found[0], desc.type, desc.word)
        return ctx.say("colour_is", phrase=phrase, colour=ctx.concept_name(found[0].colour))
    remembered = [o for o in ctx.store.objects(type=desc.type, shape=desc.shape) if o.colour]
    if remembered:
        return ctx.say("colour_is", phrase=phrase, colour=ctx.concept_name(remembered[0].colour))
    if desc.type is not None:
        colours = ctx.store.properties(desc.type).get("colour")
        if colours:
            return ctx.say("colour_usually", name=phrase, colour=ctx.concept_name(colours[0]))
        if not ctx.store.has_concept(desc.type):
            return learn.start(
                ctx, command, learn.Learning(name=desc.type, language=ctx.language, retry=command)
            )
    return ctx.say("colour_unknown", name=phrase)


def _colour_asked_of_referent(ctx: Context, command: Command) -> str | None:
    """ "is it red?" about the object under discussion: yes or no, with its colour
    (never a switch to some other red object)."""
    desc = command.object
    if desc.colour is None or desc.type is not None or desc.shape is not None:
        return None
    if not mentions_pronoun(command):
        return None
    target = visible(ctx.referent, ctx.visible())
    if target is None or target.colour is None:
        return None
    label = ctx.referent.type if ctx.referent is not None else None
    phrase = ctx.phrase(type=label, shape=None if label else target.shape, definite=True)
    colour = property_name(ctx, "colour", target.colour, label or target.shape or "thing")
    key = "colour_yes" if target.colour == desc.colour else "colour_no"
    return ctx.say(key, phrase=phrase, colour=colour)
