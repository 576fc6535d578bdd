"""The head noun of the object phrase (``object.word``) and the asides
around it ("I'm cold, bring me my jumper")."""

from __future__ import annotations

from teachbot.language.parsing.grammar import (
    ADJECTIVE_KINDS,
    AUX,
    DET,
    FOR,
    GENERIC,
    GOAL,
    LOC,
    NAMING_INTENTS,
    POLITE,
    SRC,
    SUBJECTS,
    WANT,
)
from teachbot.language.parsing.slots import Slots, own_word, unknown_form
from teachbot.language.parsing.tokens import Token
from teachbot.types import Intent


def _np_head(tokens: list[Token], lo: int, hi: int) -> int | None:
    """The head noun of the first noun phrase outside a prepositional phrase in
    ``tokens[lo:hi]``: in English the last noun of the phrase ("the tv remote" ->
    remote), in Arabic the first (الجهاز اللوحي -> جهاز)."""
    run: list[int] = []
    in_pp = False
    for i in range(lo, hi):
        tok = tokens[i]
        if tok.role in (LOC, GOAL, SRC, FOR):
            if run:
                break
            in_pp = True
            continue
        if tok.role is not None:
            if run and tok.role == DET and not any(_nounish(tokens[j]) for j in run):
                run = []  # "I lost my keys": the phrase after "my" is the object
            elif run:
                break
            if tok.role not in (DET, AUX, POLITE):
                in_pp = False
            continue
        if tok.unknown and i > 0 and tokens[i - 1].word in SUBJECTS and tok.lang == "en":
            continue  # "what do you call this?": after "you" comes a verb
        if tok.lang == "ar" and tok.preposition and not run:
            if not (tok.preposition == "ب" and i == lo and lo > 0 and not tok.sense("place")):
                in_pp = True  # بالمطبخ: the noun of a prepositional phrase
                continue
            # أمسك بالصندوق: ب after the verb marks its object
        if in_pp:
            continue
        if tok.word in WANT:
            continue  # أحتاج (I need) is not the object
        noun = tok.sense("type", "category")
        if tok.unknown or (noun is not None and noun.concept not in GENERIC):
            run.append(i)
            if tok.lang == "ar":
                break  # Arabic adjectives and idafa nouns follow the head
            continue
        if tok.sense(*ADJECTIVE_KINDS) and not tok.sense("verb", "question", "answer"):
            run.append(i)  # an adjective before the English head
            if tok.lang == "ar" and tok.sense("shape") and len(run) == 1:
                break  # الدائرة الحمراء: a shape word heading the phrase
            continue
        if run:
            break
    heads = [i for i in run if tokens[i].unknown or tokens[i].sense("type", "category")]
    if tokens[lo if lo < len(tokens) else 0].lang == "en" and run:
        # "the orange circle": a shape word after a colour is the head the user said.
        last = tokens[run[-1]]
        if last.sense("shape") and not last.sense("type") and not last.unknown:
            heads = [run[-1]]
    elif not heads:
        heads = [i for i in run[:1] if tokens[i].sense("shape")]  # الدائرة الحمراء
    if not heads:
        return None
    nouns = [i for i in heads if not tokens[i].unknown or tokens[i].noun]
    return (nouns or heads)[-1]


def _nounish(tok: Token) -> bool:
    noun = tok.sense("type", "category")
    return tok.noun or (noun is not None and noun.concept not in GENERIC)


def _remove_unknown(slots: Slots, tok: Token) -> None:
    form = unknown_form(tok)
    if form in slots.unknown:
        slots.unknown.remove(form)
    if tok.surface in slots.unknown_surface:
        slots.unknown_surface.remove(tok.surface)


def head_noun_and_asides(tokens: list[Token], intent: Intent, skip: set[int], slots: Slots) -> None:
    """Set ``object.word`` to the user's own head noun and drop the words that
    need no meaning from ``unknown_words`` (see :func:`parse`)."""
    if intent in (Intent.YES, Intent.NO, Intent.CANCEL, Intent.STOP):
        return
    verbs = sorted(skip)
    after = verbs[-1] + 1 if verbs else 0
    head = _np_head(tokens, after, len(tokens))
    if head is None and verbs and verbs[0] > 0:
        head = _np_head(tokens, 0, verbs[0])  # "I need my glasses, find them"
    if head is not None and slots.obj.word is None:
        slots.obj.word = own_word(tokens[head])
    if intent in NAMING_INTENTS and intent != Intent.TELL_PLACE:
        return  # a new name to learn stays in unknown_words
    # Known nouns with no concept yet ("phone") need no meaning.
    for tok in tokens:
        if tok.unknown and tok.noun:
            _remove_unknown(slots, tok)
    # "I'm cold, bring me my jumper", أشعر بالبرد، أحضر لي ...: an aside before the command.
    if verbs:
        comma = max((i for i in range(verbs[0]) if tokens[i].comma), default=None)
        if comma is not None:
            for i in range(comma + 1):
                if tokens[i].unknown and i != head:
                    _remove_unknown(slots, tokens[i])
