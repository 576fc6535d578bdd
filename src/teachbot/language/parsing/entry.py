"""The entry point :func:`parse`: hesitations, clauses, sequences, second
objects and corrections around the one-clause parse."""

from __future__ import annotations

import re

from teachbot.language.detect import detect_language
from teachbot.language.lexicon import Lexicon
from teachbot.language.motion import base_motion
from teachbot.language.parsing.fill import fill_slots
from teachbot.language.parsing.grammar import (
    DET,
    NAMING_INTENTS,
    POLITE,
    VERB_INTENTS,
    default_lexicon,
)
from teachbot.language.parsing.heads import head_noun_and_asides
from teachbot.language.parsing.intent import (
    adjust_intent,
    decide,
    drop_discourse_markers,
    drop_first_person_aside,
    negated_verb,
)
from teachbot.language.parsing.problem import syntax_problem
from teachbot.language.parsing.sequence import correction_cut, sequence_cut
from teachbot.language.parsing.tokens import (
    Token,
    command_verb,
    command_verb_at,
    content_indices,
    tokenize,
)
from teachbot.types import Command, Intent

_QUESTION_MARKS = ("?", "\u061f")


def parse(text: str, lexicon: Lexicon | None = None, *, language: str | None = None) -> Command:
    """Parse one utterance in English or Arabic into a :class:`~teachbot.types.Command`.

    Parameters
    ----------
    text : str
        The utterance, any Unicode.
    lexicon : Lexicon, optional
        Vocabulary to read words with; the seed vocabulary by default. Pass
        one with learned words so that a word taught in dialogue is understood.
    language : {"en", "ar"}, optional
        Force the language recorded in the command (and used for words
        without letters); detected from the text by default. Each word is
        still read in its own script's language, so mixed input works.

    Returns
    -------
    Command
        Never raises for a str. An utterance that does not fit the grammar
        gives ``Intent.UNKNOWN`` (or the best intent) with ``problem`` set;
        words not in the lexicon are listed in ``unknown_words``.

    Raises
    ------
    ValueError
        If ``text`` is not a str or ``language`` is not "en" / "ar" / None.

    Examples
    --------
    >>> parse("please find the red ball").object.colour
    'red'
    >>> parse("هذه كرة حمراء").intent.value
    'teach'
    """
    if not isinstance(text, str):
        raise ValueError(f"parse expects the utterance as a str, got {type(text).__name__}")
    if language not in (None, "en", "ar"):
        raise ValueError(f"language must be 'en', 'ar' or None, got {language!r}")
    if lexicon is None:
        lexicon = default_lexicon()
    elif not isinstance(lexicon, Lexicon):
        raise ValueError(f"lexicon must be a Lexicon or None, got {type(lexicon).__name__}")
    lang = language or detect_language(text)
    text = _without_hesitation(text)
    tokens = tokenize(text, lexicon, default_lang=lang)
    question = any(mark in text for mark in _QUESTION_MARKS)
    motion = base_motion([t.word for t in tokens if t.role != POLITE])
    if motion is not None:
        return Command(text=text, language=lang, intent=Intent.DRIVE, drive=motion)
    correction = correction_cut(tokens)
    if correction is not None:
        # "it's not an apple, it's a tomato": a no, with what it is instead.
        command = _parse_tokens(text, tokens[correction:], lang, question, lexicon)
        if command.intent in (Intent.TEACH, Intent.ANSWER):
            command.intent, command.answer, command.problem = Intent.NO, "no", None
            return command
        tokens = tokenize(text, lexicon, default_lang=lang)
    cut = sequence_cut(tokens)
    if cut is not None:
        first = _parse_tokens(text, tokens[:cut], lang, question, lexicon)
        second = _parse_tokens(
            " ".join(t.surface for t in tokens[cut:]), tokens[cut:], lang, question, lexicon
        )
        if first.intent in _ACTS and second.intent in _ACTS:
            first.then = second
            return first
        tokens = tokenize(text, lexicon, default_lang=lang)  # the halves were edited
    command = _parse_tokens(text, tokens, lang, question, lexicon)
    if command.intent in _TWO_OBJECT_VERBS and command.then is None:
        tokens = tokenize(text, lexicon, default_lang=lang)
        found = _second_object(tokens, lang, lexicon)
        if found is not None and found[1].intent == command.intent:
            # "bring the red ball and the blue cube": both, in turn; the first
            # object is read from the words before "and" only
            first = _parse_tokens(text, tokens[: found[0]], lang, question, lexicon)
            if first.intent == command.intent:
                first.then = found[1]
                return first
    return command


#: Verbs that take a second object after "and": "bring the ball and the cup".
_TWO_OBJECT_VERBS = frozenset({Intent.BRING, Intent.GRIP, Intent.FIND, Intent.LOOK})


def _second_object(tokens: list[Token], lang: str, lexicon: Lexicon) -> tuple[int, Command] | None:
    """ "bring the ball and the cup" -> where the second noun phrase starts and the
    command "bring the cup" (the same verb with the noun phrase after "and" / و),
    or None when there is none."""
    verb = next((i for i, t in enumerate(tokens) if command_verb(t)), None)
    if verb is None:
        return None
    for k in range(verb + 2, len(tokens)):
        tok = tokens[k]
        if command_verb_at(tokens, k) is not None:
            return None  # a second verb: a sequence, not a second object
        if lang == "en" and tok.word == "and" and k + 1 < len(tokens):
            nxt = tokens[k + 1]
            if nxt.role != DET and not nxt.sense("type", "shape"):
                continue  # "the red and blue ball": one ball of two colours
            rest = " ".join(t.surface for t in tokens[k + 1 :])
        elif lang == "ar" and tok.surface.startswith("و") and tok.surface[1:].startswith("ال"):
            if not tok.has_slot:
                continue
            rest = " ".join([tok.surface[1:]] + [t.surface for t in tokens[k + 1 :]])
        else:
            continue
        second = parse(tokens[verb].surface + " " + rest, lexicon, language=lang)
        obj = second.object
        if obj.type or obj.colour or obj.shape:
            return k, second
        return None
    return None


#: "no wait, it is an apple" / لا انتظر، إنها تفاحة: a change of mind, not "stop".
_HESITATION = re.compile(
    r"^\s*(?:(no|oh|um|لا)[\s,،]+)?(?:wait|hang on|hold on|انتظر|لحظة)\s*[,،.!]+\s*(?=\S)",
    re.IGNORECASE,
)


def _without_hesitation(text: str) -> str:
    """Drop a leading "wait," that only introduces what follows (a "no" stays);
    "wait" alone, or "wait!" at the end, is still a stop."""
    match = _HESITATION.match(text)
    if match is None:
        return text
    rest = text[match.end() :]
    no = match.group(1)
    if no:
        return ("لا، " if no == "لا" else "no, ") + rest
    return rest


# Intents that can be a step of a sequence.
_ACTS = frozenset({*VERB_INTENTS.values(), Intent.DRIVE}) - {Intent.CANCEL}


def _parse_tokens(
    text: str, tokens: list[Token], lang: str, question: bool, lexicon: Lexicon
) -> Command:
    """One clause's tokens -> Command (see :func:`parse`)."""
    drop_discourse_markers(tokens)
    drop_first_person_aside(tokens)
    content = content_indices(tokens)
    negated = negated_verb(tokens, content)
    if negated is not None:
        intent, skip, answer = Intent.UNKNOWN, set(negated), None
    else:
        intent, skip, answer = decide(tokens, question)
        intent, skip = adjust_intent(tokens, intent, skip)
    slots = fill_slots(tokens, intent, skip, lexicon=lexicon)
    if intent != Intent.UNKNOWN or negated is not None:
        head_noun_and_asides(tokens, intent, skip, slots)
    command = Command(
        text=text,
        language=lang,
        intent=intent,
        object=slots.obj,
        target_place=slots.target_place,
        unknown_words=list(slots.unknown),
    )
    if intent in (Intent.YES, Intent.NO):
        command.answer = answer
    elif intent == Intent.ANSWER:
        command.answer = answer or " ".join(slots.content_surface + slots.unknown_surface) or None
        if answer is None and slots.unknown_surface and not slots.content_surface:
            command.answer = " ".join(slots.unknown_surface)
    elif intent in NAMING_INTENTS and slots.unknown_surface:
        command.answer = " ".join(slots.unknown_surface)
    command.problem = syntax_problem(intent, slots, tokens, lang)
    if negated is not None:
        verb = tokens[negated[1]].sense("verb")
        assert verb is not None and command.problem is not None
        command.problem.understood = [
            f"intent={verb.concept}",
            "negated",
            *command.problem.understood,
        ]
        command.problem.missing = []
        command.problem.message = (
            f"A negated command ('do not {verb.concept}'): I do not act on it; "
            "say stop or cancel to make me stop."
        )
    return command
