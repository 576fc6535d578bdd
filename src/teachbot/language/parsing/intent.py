"""Deciding the intent of one clause (the first-match rules of
:mod:`teachbot.language.parsing`), negation, discourse markers and the verb
read by what follows it ("take X to PLACE", "leave it")."""

from __future__ import annotations

from teachbot.language import arabic
from teachbot.language.lexicon import Sense
from teachbot.language.parsing.fill import fill_slots
from teachbot.language.parsing.grammar import (
    AUX,
    COP,
    DEM,
    DET,
    FOR,
    GOAL,
    KIND,
    LOC,
    NAME_INTRO,
    NEG,
    POLITE,
    PRON,
    SEE,
    SRC,
    SUBJECTS,
    USED,
    VERB_INTENTS,
    WANT,
)
from teachbot.language.parsing.sequence import motion_clause
from teachbot.language.parsing.tokens import (
    Token,
    command_verb_at,
    content_indices,
    first_index,
    is_noun,
)
from teachbot.types import Intent


def drop_discourse_markers(tokens: list[Token]) -> None:
    """ "look, this is a green apple" / انظر، هذه تفاحة: the verb before the comma
    only draws attention; the statement after it is what is said."""
    content = content_indices(tokens)
    if len(content) < 2:
        return
    first, second = tokens[content[0]], tokens[content[1]]
    verb = first.sense("verb")
    if first.comma and verb is not None and verb.concept in _DISCOURSE_VERBS:
        if second.role in (DEM, PRON):
            tokens[content[0]] = Token(first.surface, first.word, first.lang, role=AUX)


def drop_first_person_aside(tokens: list[Token]) -> None:
    """ "I'm freezing, could you bring me my sweater": a clause about oneself
    before a comma, with a command after it. Its verbs ("freezing" is a form of
    freeze = stop) are not the command; its nouns stay ("I need my glasses,
    find them")."""
    comma = next((i for i, t in enumerate(tokens) if t.comma), None)
    if comma is None or command_verb_at(tokens, comma + 1) is None:
        return
    first = tokens[0]
    if not (first.word in SUBJECTS or first.role == NAME_INTRO):
        return
    for i in range(comma + 1):
        tok = tokens[i]
        if tok.sense("verb") and not tok.has_slot:
            tokens[i] = Token(tok.surface, tok.word, tok.lang, role=AUX, comma=tok.comma)


def negated_verb(tokens: list[Token], content: list[int]) -> tuple[int, int] | None:
    """``(negation index, verb index)`` of a negated command, else None.

    "don't grab the ball", "never drop it", "لا تمسك الكرة" (لا + a present-tense
    verb is the Arabic negative imperative). The robot must not act on these.
    """
    if len(content) < 2:
        return None
    neg, nxt = tokens[content[0]], tokens[content[1]]
    verb = nxt.sense("verb")
    if verb is None or verb.concept not in VERB_INTENTS:
        return None
    if neg.lang == "en" and any(t.word in SUBJECTS for t in tokens[: content[0]]):
        return None  # "I can't find my keys": a statement, not "do not find"
    if neg.lang == "en" and (neg.role == NEG or neg.word == "never"):
        return content[0], content[1]
    if neg.lang == "ar" and neg.word in _AR_NEG_IMPERATIVE and nxt.word[:1] in ("ت", "ي"):
        return content[0], content[1]
    return None


_AR_NEG_IMPERATIVE = frozenset({arabic.normalise("لا")})


_REMEMBER = frozenset({"remember", "recall", arabic.normalise("تتذكر"), arabic.normalise("تذكر")})

_DISCOURSE_VERBS = frozenset({"look", "learn"})


def _arabic_nounish(tok: Token) -> bool:
    """An unknown Arabic word with a noun's marks: the article or a possessive
    ending (السوار, سواري); verbs take neither."""
    return (
        tok.lang == "ar"
        and tok.unknown
        and (tok.word.startswith("ال") or (len(tok.word) >= 4 and tok.word.endswith("ي")))
    )


def _question_concept(tok: Token) -> str | None:
    sense = tok.sense("question")
    return sense.concept if sense else None


def decide(tokens: list[Token], question: bool) -> tuple[Intent, set[int], str | None]:
    """The intent, the indices of the tokens that expressed it, and a name answer."""
    content = content_indices(tokens)
    if not content:
        return Intent.UNKNOWN, set(), None
    head = content[0]
    head_tok = tokens[head]

    def verb_at(i: int) -> Sense | None:
        return tokens[i].sense("verb")

    # 1. cancel near the start.
    for i in content[:3]:
        v = verb_at(i)
        if v and v.concept == "cancel":
            return Intent.CANCEL, {i}, None
    # 2. yes / no -- unless a command follows: "no, find the ball", "لا، ابحث عن الكرة".
    answer = head_tok.sense("answer")
    then_verb = tokens[content[1]].sense("verb") if len(content) > 1 else None
    if answer is not None and then_verb is not None and then_verb.concept in VERB_INTENTS:
        if tokens[content[1]].senses[0].kind == "verb":
            return VERB_INTENTS[then_verb.concept], {head, content[1]}, None
    if answer is not None and (len(content) == 1 or not head_tok.has_slot):
        return (Intent.YES if answer.concept == "yes" else Intent.NO), {head}, answer.concept
    # "that's correct", "هذا صحيح", "that is wrong": a verdict, not a teaching.
    words = [i for i in content if tokens[i].role not in (DEM, PRON, COP, DET)]
    if len(words) == 1 and head_tok.role in (DEM, PRON):
        verdict = tokens[words[0]].sense("answer")
        if verdict is not None and not tokens[words[0]].has_slot:
            return (
                (Intent.YES if verdict.concept == "yes" else Intent.NO),
                set(content),
                (verdict.concept),
            )
    # 3. names: "my name is Ali" / اسمي علي. The name is not read for slots.
    if head_tok.role == NAME_INTRO and command_verb_at(tokens, head + 1) is None:
        rest = [i for i in content[1:] if tokens[i].role not in (DET, POLITE)]
        if rest:
            name = " ".join(tokens[i].surface for i in rest)
            return Intent.ANSWER, set(content), name
    # 4. an imperative verb heading the utterance beats later question words
    #    ("describe what you see", صف ما تراه).
    head_verb = verb_at(head)
    # "you will find the ball in the kitchen": a statement of where it is.
    if (
        not question
        and len(tokens) > 2
        and tokens[0].word == "you"
        and tokens[1].word in ("will", "can", "could", "may", "might", "should")
        and head_verb is not None
        and head_verb.concept == "find"
        and any(t.role == LOC for t in tokens)
    ):
        return Intent.TELL_PLACE, {head}, None
    embedded_question = (
        head_tok.word in _REMEMBER
        and len(content) > 1
        and _question_concept(tokens[content[1]]) in ("where", "what")
    )  # "do you remember where the book is?" asks where it is
    if head_verb is not None and head_verb.concept in VERB_INTENTS and not embedded_question:
        return VERB_INTENTS[head_verb.concept], {head}, None
    # 5. questions.
    q_idx = first_index(tokens, lambda t: _question_concept(t) in ("where", "what"))
    if q_idx is not None and q_idx in content[:4]:
        if _question_concept(tokens[q_idx]) == "where":
            return Intent.WHERE, {q_idx}, None
        colour_q = first_index(tokens, lambda t: _question_concept(t) == "colour", q_idx + 1)
        if colour_q is not None and colour_q <= q_idx + 4:
            return Intent.WHAT_COLOUR, {q_idx, colour_q}, None
        see = first_index(tokens, lambda t: t.role == SEE, q_idx + 1)
        if see is not None:
            slots = fill_slots(tokens, Intent.DESCRIBE, {q_idx, see})
            if slots.obj.is_empty():
                return Intent.DESCRIBE, {q_idx, see}, None
        extra = {
            i
            for i in range(q_idx + 1, min(q_idx + 3, len(tokens)))
            if _question_concept(tokens[i]) in ("shape", "name")
        }
        return Intent.WHAT, {q_idx} | extra, None
    # "tell me the colour of the apple", "لون الكرة؟" (a question without ما).
    colour_q = first_index(tokens, lambda t: _question_concept(t) == "colour")
    first_noun = next((i for i in content if tokens[i].role != DET), head)
    if colour_q is not None and (colour_q == first_noun or question) and head_tok.role != DEM:
        return Intent.WHAT_COLOUR, {colour_q}, None
    # "tell me the shape of the ball", "شكل الكرة؟": there is no shape intent the
    # dialogue answers, so it is a what-question about the object (whose answer
    # names its shape), like "what shape is the ball?" / ما شكل الكرة؟.
    shape_q = first_index(tokens, lambda t: _question_concept(t) == "shape")
    if (
        shape_q is not None
        and (shape_q == first_noun or question)
        and head_tok.role != DEM
        and (question or not any(t.role == COP for t in tokens[shape_q:]))
    ):
        return Intent.WHAT, {shape_q}, None
    # "do you see the ball?" / "هل ترى الكرة" -> find.
    see = first_index(tokens, lambda t: t.role == SEE)
    if see is not None and (question or see in content[:2] or tokens[0].role == AUX):
        return Intent.FIND, {see}, None
    # 6. imperatives in free word order: the first word that is mainly a verb.
    for i in content:
        v = verb_at(i)
        if v is not None and tokens[i].senses[0].kind == "verb" and v.concept in VERB_INTENTS:
            return VERB_INTENTS[v.concept], {i}, None
    # "I want the blue bottle", أريد الزجاجة الزرقاء: a wish for an object is a fetch.
    if any(tokens[i].word in WANT for i in range(min(3, len(tokens)))) and any(
        tokens[i].sense("type") or tokens[i].noun or _arabic_nounish(tokens[i]) for i in content
    ):
        want = next(i for i in range(min(3, len(tokens))) if tokens[i].word in WANT)
        return Intent.BRING, {want}, None
    # 7. yes / no questions: "is an apple a fruit?", هل التفاحة فاكهة؟ (what, with
    #    the category); "is the ball in the kitchen?", هل الكرة في المطبخ؟ (where).
    first_word = tokens[0].word
    if question and (
        (tokens[0].role == COP and tokens[0].lang == "en")
        or (tokens[0].lang == "ar" and first_word in arabic.QUESTION_PARTICLES)
    ):
        if any(t.role in (LOC, GOAL) or (t.preposition == "ب" and is_noun(t)) for t in tokens):
            return Intent.WHERE, {0}, None
        if any(t.sense("colour") and not is_noun(t) for t in tokens):
            return Intent.WHAT_COLOUR, {0}, None  # "is the ball red?" / هل الكرة حمراء؟
        return Intent.WHAT, {0}, None
    # 8. statements and bare phrases.
    outside_pp = _outside_pp(tokens, content)
    subject = [
        i
        for i in outside_pp
        if tokens[i].has_slot or tokens[i].unknown or tokens[i].role in (DEM, PRON)
    ]
    roles = {tokens[i].role for i in content}
    has_loc = any(tokens[i].role in (LOC, GOAL) for i in content) or any(
        tokens[i].preposition == "ب" and is_noun(tokens[i]) for i in content
    )
    has_use = USED in roles or any(
        (tokens[i].role == FOR or tokens[i].preposition == "ل")
        and tokens[i + 1 if tokens[i].role == FOR else i].sense("function")
        for i in content
        if i + 1 < len(tokens) or tokens[i].role != FOR
    )
    name_q = {i for i in content if _question_concept(tokens[i]) in ("name", "shape")}
    has_words = any(tokens[i].has_slot or tokens[i].unknown for i in content)
    if not subject and not name_q:
        # "in the kitchen", "for playing", "Ali", "red": an answer -- unless it
        # starts with an unknown word before a phrase, which looks like a
        # command with an unknown verb ("fnd the ball").
        if not has_words:
            return Intent.UNKNOWN, set(), None
        if USED in roles:
            return Intent.TEACH, set(), None
        if head_tok.unknown and len(content) > 1 and _looks_like_phrase(tokens, content[1:]):
            return Intent.UNKNOWN, set(), None
        if all(tokens[i].role in (None, DET, LOC, GOAL, SRC, FOR) for i in content):
            return Intent.ANSWER, set(), None
        return Intent.UNKNOWN, set(), None
    if has_use:
        return Intent.TEACH, name_q, None
    if has_loc and not name_q:
        return Intent.TELL_PLACE, set(), None
    if head_tok.role in (DEM, PRON) or name_q:
        return Intent.TEACH, name_q, None
    if COP in roles or KIND in roles:
        return Intent.TEACH, set(), None
    if _arabic_predicate(tokens, content):
        return Intent.TEACH, set(), None
    if head_tok.unknown and len(content) > 1 and _looks_like_phrase(tokens, content[1:]):
        return Intent.UNKNOWN, set(), None
    if all(tokens[i].role in (None, DET, PRON) for i in content):
        return Intent.ANSWER, set(), None  # "a red ball", "the blue one"
    return Intent.UNKNOWN, set(), None


def _outside_pp(tokens: list[Token], content: list[int]) -> list[int]:
    """Content indices not inside a prepositional phrase (nor carrying ب / ل)."""
    out: list[int] = []
    in_pp = False
    for i in content:
        tok = tokens[i]
        if tok.role in (LOC, GOAL, SRC, FOR):
            in_pp = True
            continue
        if tok.preposition in ("ب", "ل"):
            in_pp = True
            continue
        if in_pp and tok.role is None and (tok.has_slot or tok.unknown):
            if is_noun(tok) or tok.sense("function") or tok.unknown:
                in_pp = tok.lang == "ar"  # Arabic adjectives follow their noun
            continue
        if tok.role is not None and tok.role != DET:
            in_pp = False
        out.append(i)
    return out


def _looks_like_phrase(tokens: list[Token], rest: list[int]) -> bool:
    """Whether the words after the head begin a noun or prepositional phrase."""
    first = tokens[rest[0]]
    return first.role in (DET, LOC, GOAL, SRC, AUX) or (first.lang == "ar" and first.article)


def _arabic_predicate(tokens: list[Token], content: list[int]) -> bool:
    """A nominal sentence: a definite noun, then an indefinite adjective or noun.

    "الكرة حمراء" (the ball is red) against "الكرة الحمراء" (the red ball).
    """
    words = [tokens[i] for i in content if tokens[i].role is None]
    if len(words) >= 2 and words[0].lang == "ar" and words[0].unknown:
        # A new word said to be a known kind: الزورب لعبة (the zorb is a toy).
        return words[0].word.startswith("ال") and any(
            is_noun(w) and not w.article and not w.preposition for w in words[1:]
        )
    if len(words) < 2 or words[0].lang != "ar" or not words[0].article:
        return False
    if not is_noun(words[0]):
        return False
    # An unknown indefinite predicate is a new word for the subject: الزجاجة فارغة.
    return any(
        not w.article and (w.has_slot or (w.unknown and not w.word.startswith("ال")))
        for w in words[1:]
    )


# "leave" (اترك): let go of it, or, with a place, put it there.
_LEAVE = frozenset(
    {"leave", *(arabic.normalise(w) for w in ("اترك", "أترك", "اتركي", "تترك", "اتركوا"))}
)


def _goal_place_after(tokens: list[Token], start: int, roles: tuple[str, ...]) -> bool:
    """Whether a preposition of ``roles`` followed by a noun comes after ``start``."""
    for i in range(start, len(tokens) - 1):
        if tokens[i].role in roles:
            nxt = next((t for t in tokens[i + 1 :] if t.role != DET), None)
            if nxt is not None and nxt.role is None and (nxt.unknown or is_noun(nxt)):
                return True
        tok = tokens[i + 1]
        if tok.lang == "ar" and tok.preposition == "ل" and GOAL in roles and tok.article:
            return True
    return False


def adjust_intent(tokens: list[Token], intent: Intent, skip: set[int]) -> tuple[Intent, set[int]]:
    """Commands whose verb alone misleads: "go to the kitchen" is a drive, "take
    the towel to the bathroom" a bring, "اترك المفاتيح في الممر" (leave the keys in
    the hall) a put."""
    move = motion_clause(tokens)
    if move is not None:
        return Intent.DRIVE, {move}
    verb_at = min(skip) if skip else 0
    if intent == Intent.GRIP and _goal_place_after(tokens, verb_at, (GOAL,)):
        return Intent.BRING, skip
    leave = tokens[verb_at].word in _LEAVE or tokens[verb_at].base in _LEAVE if tokens else False
    placed = _goal_place_after(tokens, verb_at, (LOC, GOAL))
    if intent == Intent.RELEASE and leave and placed:
        return Intent.PUT, skip
    if intent == Intent.PUT and leave and not placed:
        return Intent.RELEASE, skip  # "leave it": let go
    return intent, skip
