"""Teaching (seed 002): "this is a red ball" -> "Did you say this is a red ball?" -> yes.

The object being named is fixed when the robot asks for confirmation (the
referent), so "yes" teaches that object and no other, even when the name
alone ("ball") would fit some other object better.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

from teachbot.dialogue import referents
from teachbot.dialogue.flows.common import concept_id, learn_instance, name_in_text
from teachbot.knowledge.store.errors import KnowledgeStoreError
from teachbot.types import Command, Intent, ObjectDescription

if TYPE_CHECKING:
    from teachbot.dialogue.context import Context
    from teachbot.dialogue.ports import SeenObject

_INTRODUCTION = re.compile(
    r"^\s*(my name is|my name's|i am|i'm|call me|اسمي|أنا|انا)\s", re.IGNORECASE
)


@dataclass
class TeachName:
    """``teach_name`` waits for the name of the thing to learn."""

    command: Command | None = None


@dataclass
class TeachConfirm:
    """``teach_confirm`` holds the name to confirm and the object it is for."""

    name: str
    surface: str | None
    colour: str | None
    obj: SeenObject | None
    replaces: str | None = None  # a wrong label this one corrects
    word: str | None = None  # the user's own noun ("my mug"), kept in replies


#: "my mug is red" / "the ball is blue": a fact about a known object, not a name.
_FACT = re.compile(
    r"^\s*(?:my|the|our|your)\s+([a-z][a-z ]{0,40}?)\s+(?:is|are)\s+"
    r"(?:an?\s+)?([a-z]+)\s*[.!]*\s*$",
    re.IGNORECASE,
)


def is_fact(command: Command) -> bool:
    """True for "my mug is red": the subject is a noun phrase (not "this" / "it")
    and what follows "is" is the colour, not the name."""
    if command.language != "en" or command.object.type is None or command.object.colour is None:
        return False
    # One word after "is" while the parser found both a type and a colour: that
    # word is the colour ("my mug is a red cup" does not match: a name follows).
    return _FACT.match(command.text) is not None


def fact(ctx: Context, command: Command) -> str:
    """Remember the colour the user gives for their object; say how it looks to
    the robot when that differs (never re-name it)."""
    desc = command.object
    value = ctx.concept_name(desc.colour)  # type: ignore[arg-type]
    bare = ObjectDescription(type=desc.type, word=desc.word)
    target = referents.visible(ctx.referent, ctx.visible())
    if target is None or ctx.seen_type(target) != desc.type:
        found, _sure = ctx.view.matches(bare)
        target = found[0] if found else None
    ctx.remember_word(desc.type, desc.word)  # type: ignore[arg-type]
    ctx.store.record_object(desc.type, colour=desc.colour, speaker=ctx.speaker, place_source="told")  # type: ignore[arg-type]
    phrase = ctx.phrase(type=desc.type, word=desc.word, definite=True)
    if target is not None:
        ctx.refer(target, desc.type, desc.word)
        if target.colour and target.colour != desc.colour:
            return ctx.say(
                "fact_noted_seen",
                ctx.noun(desc.type, word=None),
                phrase=phrase,
                value=value,
                seen=ctx.concept_name(target.colour),
            )
    return ctx.say("fact_noted", ctx.noun(desc.type), phrase=phrase, value=value)


_DEMONSTRATIVE_START = re.compile(r"^\s*(?:this|that|these|those|هذا|هذه|ذلك|تلك)\b", re.IGNORECASE)


_EN_SUBJECT_IS = re.compile(
    r"^\s*(?:the|this|that)\s+(.+?)\s+(?:is|'s)\s+(?:(?:my|our|your|his|her|a|an|the)\s+)*"
    r"(.+?)\s*[.!]*\s*$",
    re.IGNORECASE,
)


@dataclass
class Lesson:
    """ "the blue square is a book": the seen object (by its looks) and its name."""

    looks: ObjectDescription
    name: str
    surface: str | None


def subject_lesson(ctx: Context, command: Command) -> Lesson | None:
    """A name given to an object described by its looks ("the blue square is a
    book", "the red circle is my ball", المثلث الأصفر موزة), else None. The
    subject must be a colour and / or shape, the name a kind (not a colour:
    "the ball is red" is a fact)."""
    if command.intent not in (Intent.TEACH, Intent.ANSWER):
        return None
    text = command.text.strip()
    if command.language == "ar":
        words = text.strip(" .!؟?").split()
        k = 0
        while k < len(words) and words[k].startswith("ال"):
            k += 1
        if k == 0 or k == len(words) or any(w.startswith("ال") for w in words[k:]):
            return None
        subject_text, name_text = " ".join(words[:k]), " ".join(words[k:])
    else:
        match = _EN_SUBJECT_IS.match(text)
        if match is None:
            return None
        subject_text, name_text = match.group(1), match.group(2)
    subject = ctx.parse_text(subject_text, command.language)
    named = ctx.parse_text(name_text, command.language)
    if subject is None or named is None:
        return None
    looks = subject.object
    if not (looks.colour or looks.shape) or (looks.type and looks.type != looks.shape):
        return None  # "the ball is a toy": a kind, not an object described by its looks
    said = named.object
    if said.colour or said.place or (said.shape and not said.type):
        return None
    if said.type and said.type != looks.shape:
        return Lesson(ObjectDescription(colour=looks.colour, shape=looks.shape), said.type, None)
    if named.unknown_words:
        surface = " ".join(named.unknown_words)
        return Lesson(
            ObjectDescription(colour=looks.colour, shape=looks.shape),
            *_new_name_from(surface, command.language),
        )
    return None


def teach_subject(ctx: Context, command: Command, lesson: Lesson) -> str:
    """Confirm the name for the object that fits the subject's looks."""
    found, sure = ctx.view.matches(lesson.looks)
    if not found or not sure:
        return ctx.say("not_sure", phrase=ctx.desc_phrase(lesson.looks, definite=False))
    target = found[0]
    named = replace(command, object=ObjectDescription(type=lesson.name, colour=target.colour))
    known = ctx.recognise(target)  # a label it had: the new name corrects it
    wrong = known[0] if known and known[0] != lesson.name else None
    return confirm(ctx, named, lesson.name, lesson.surface, target, replaces=wrong)


def names_seen_subject(ctx: Context, command: Command) -> bool:
    """A lesson about an object it points at: "the blue square is a book" /
    المربع الأزرق كتاب, "this is an apple" / هذه تفاحة (never the answer to a
    question about a word)."""
    if subject_lesson(ctx, command) is not None:
        return True
    return (
        command.intent == Intent.TEACH
        and command.object.type is not None
        and bool(_DEMONSTRATIVE_START.match(command.text))
    )


def start(ctx: Context, command: Command) -> str:
    obj = command.object
    lesson = subject_lesson(ctx, command)
    if lesson is not None:
        return teach_subject(ctx, command, lesson)
    if is_fact(command):
        return fact(ctx, command)
    if command.intent == Intent.LEARN and obj.type is None:
        ctx.wait("teach_name", TeachName(command))
        return ctx.say("ask_what_to_learn")
    if obj.type is None and command.unknown_words:
        return confirm(ctx, command, *_new_name(command), target=None)
    if obj.type is None:
        name = name_in_text(command.text)
        if name is not None:
            return confirm(ctx, command, *_named(ctx, name, command.language), target=None)
        ctx.wait("teach_name", TeachName(command))
        return ctx.say("ask_what_to_learn")
    return confirm(ctx, command, obj.type, None, target=None)


def answer(ctx: Context, command: Command) -> str | None:
    if ctx.state == "teach_name":
        return _answer_name(ctx, command)
    return _answer_confirm(ctx, command)


def _answer_name(ctx: Context, command: Command) -> str | None:
    command = ctx.resolve_words(command)
    if command.intent not in (Intent.TEACH, Intent.ANSWER, Intent.UNKNOWN, Intent.LEARN):
        return None
    if command.object.type is not None:
        return confirm(ctx, command, command.object.type, None, target=None)
    words = answer_words(command)
    if words:
        return confirm(ctx, command, *_new_name_from(" ".join(words), command.language), None)
    name = name_in_text(command.text)
    if name is not None:
        return confirm(ctx, command, *_named(ctx, name, command.language), target=None)
    return ctx.say("ask_what_to_learn")


def _answer_confirm(ctx: Context, command: Command) -> str | None:
    pending: TeachConfirm = ctx.pending
    if command.intent == Intent.YES:
        return _learn_confirmed(ctx, pending)
    if command.intent == Intent.NO and command.object.type is None:
        ctx.wait("teach_name", TeachName(None))
        return ctx.say("ask_name_again", ctx.noun(pending.name))
    if command.intent in (Intent.TEACH, Intent.ANSWER, Intent.NO) and command.object.type:
        return confirm(
            ctx, command, command.object.type, None, target=pending.obj, replaces=pending.replaces
        )
    return None


def confirm(
    ctx: Context,
    command: Command,
    name: str,
    surface: str | None,
    target: SeenObject | None,
    *,
    replaces: str | None = None,
) -> str:
    """Ask "Did you say this is <name>?" about ``target`` (default: the referent
    if the utterance points back at it, else the object in focus that fits)."""
    desc = command.object
    if target is None and desc.colour is None and desc.shape is None:
        if referents.personal_pronoun(command):
            # "it is my toy": the object under discussion, not whatever is in focus
            target = referents.visible(ctx.referent, ctx.visible())
            if target is not None and ctx.referent is not None and ctx.referent.type != name:
                replaces = replaces or ctx.referent.type
    if target is None:
        target = referents.resolve(command, ctx.referent, ctx.visible()) or ctx.view.in_focus(
            command.object
        )
    colour = command.object.colour or (target.colour if target else None)
    if target is not None:
        ctx.refer(target)  # the name is its label only once confirmed (see _learn_confirmed)
    ctx.wait(
        "teach_confirm",
        TeachConfirm(
            name=name,
            surface=surface,
            colour=colour,
            obj=target,
            replaces=replaces,
            word=command.object.word,
        ),
    )
    return ctx.say(
        "confirm_name",
        ctx.noun(name, word=surface if command.language == "ar" else None),
        phrase=ctx.phrase(type=name, colour=colour, word=command.object.word),
    )


def _learn_confirmed(ctx: Context, pending: TeachConfirm) -> str:
    from teachbot.dialogue.flows import learn

    name, surface, target = pending.name, pending.surface, pending.obj
    colour = pending.colour
    ctx.remember_word(name, pending.word)
    is_new = not ctx.store.has_concept(name)
    if is_new:
        ctx.store.add_concept(
            name, kind="type", words=[(surface or name, ctx.language)], speaker=ctx.speaker
        )
        ctx.teach_lexicon(surface or name, ctx.language, name, "type")
    noun = ctx.noun(name)
    phrase = ctx.phrase(type=name, colour=colour)
    if target is None:
        ctx.finish()
        return ctx.say("learned_object_no_view", noun, phrase=phrase)
    if pending.replaces and pending.replaces != name:
        unlearn = getattr(ctx.appearance, "unlearn", None)
        if unlearn is not None:
            unlearn(target, pending.replaces)
        _relabel_remembered(ctx, pending.replaces, name, target)
    learn_instance(ctx, name, target)
    ctx.finish()
    reply = ctx.say("learned_object", noun, phrase=phrase)
    if is_new:
        # A new kind of thing: ask what it is (category) and what it is for (seed 000).
        learning = learn.Learning(
            name=name,
            surface=surface,
            language=ctx.language,
            colour=colour,
            shape=target.shape,
            is_new=True,
        )
        learning.asked.update({"type", "colour", "shape"})
        reply += " " + learn.next_question(ctx, learning)
    return reply


def _relabel_remembered(ctx: Context, wrong: str, name: str, target: SeenObject) -> None:
    """A corrected object is one object: its memory record under the wrong label
    takes the right one (keeping its place), instead of a second record beside it."""
    rename = getattr(ctx.store, "rename_object", None)
    if rename is None:
        return  # a memory without renames (a test fake): the new record is added
    for rec in ctx.store.objects(type=wrong, colour=target.colour, shape=target.shape):
        try:
            rename(rec.id, name, speaker=ctx.speaker)
        except KnowledgeStoreError:
            # the right one is remembered already: the wrong record is the duplicate
            ctx.store.forget_object(rec.id, speaker=ctx.speaker)  # type: ignore[attr-defined]


def _new_name(command: Command) -> tuple[str, str]:
    return _new_name_from(" ".join(command.unknown_words), command.language)


def _new_name_from(surface: str, language: str) -> tuple[str, str]:
    return concept_id(surface, language), surface


def _named(ctx: Context, surface: str, language: str) -> tuple[str, str | None]:
    concept = ctx.store.concept_for_word(surface, language)
    if concept is not None:
        return concept, None
    return _new_name_from(surface, language)


def answer_words(command: Command) -> list[str]:
    """The words of an answer that may name something new (none for yes / no)."""
    if command.intent in (Intent.YES, Intent.NO):
        return []
    return list(command.unknown_words) or ([command.answer] if command.answer else [])


def introduced_name(command: Command) -> str | None:
    """The speaker's name in "my name is Sara" / اسمي سارة (parsed as an answer)."""
    if command.intent != Intent.ANSWER or not command.answer:
        return None
    if not _INTRODUCTION.match(command.text):
        return None
    name = command.answer.strip()
    return name[:100] if name else None
