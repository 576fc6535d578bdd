"""Sequences and corrections: where "... and grab the fork" / "then ..." starts a
second command, a motion clause, and "it's not an apple, it's a tomato"."""

from __future__ import annotations

from teachbot.language import arabic
from teachbot.language.motion import MOVE_VERBS
from teachbot.language.parsing.grammar import AUX, COP, DEM, GOAL, LOC, NEG, POLITE, PRON
from teachbot.language.parsing.tokens import Token, command_verb, is_noun

# -- commands as people give them (issue 9 section 7) ----------------------------------
_THEN = frozenset({"then", arabic.normalise("ثم"), arabic.normalise("وبعدين"), "after"})

_AND = frozenset({"and", *_THEN})


def _is_move_verb(tok: Token) -> bool:
    return tok.word in MOVE_VERBS or (
        tok.lang == "ar" and bool(tok.base) and tok.base in MOVE_VERBS
    )


def motion_clause(tokens: list[Token]) -> int | None:
    """The verb index of "go / move / head to PLACE" (اذهب / توجه إلى المكان) with
    no object before the place, else None."""
    words = [i for i, t in enumerate(tokens) if t.role != POLITE]
    for pos, i in enumerate(words[:3]):
        if not _is_move_verb(tokens[i]):
            continue
        rest = [j for j in words[pos + 1 :] if tokens[j].role != AUX or tokens[j].role is None]
        if not rest:
            return None
        nxt = tokens[rest[0]]
        if nxt.role in (GOAL, LOC) and len(rest) > 1:
            return i
        if nxt.lang == "ar" and nxt.preposition in ("ل", "ب") and (nxt.article or is_noun(nxt)):
            return i  # اذهب للمطبخ
        return None
    return None


def sequence_cut(tokens: list[Token]) -> int | None:
    """Where the second command of a sequence starts: "move to the kitchen and grab
    the fork", "اذهب إلى المطبخ وامسك الشوكة", "find the ball, then bring it".

    A second command verb after "and" / "then" / ثم (or with و attached) starts
    a new step when the first part is a motion to a place, or when the joint is
    "then" / ثم and the first part has a command verb of its own.
    """
    for k in range(1, len(tokens)):
        tok = tokens[k]
        if command_verb(tok) is None:
            continue
        prev = tokens[k - 1]
        joined = prev.word in _AND or (
            tok.lang == "ar"
            and any(
                sp.conjunction and sp.base == tok.base for sp in arabic.candidate_splits(tok.word)
            )
        )
        if not joined:
            continue
        first = tokens[:k]
        if motion_clause(first) is not None:
            return k
        if prev.word in _THEN and any(command_verb(t) for t in first):
            return k
        if any(command_verb(t) for t in first) and _refers_back(tokens, k):
            return k  # "pick up the box and put it in the tray": the second verb acts on "it"
    return None


def _refers_back(tokens: list[Token], k: int) -> bool:
    """Whether the command verb at ``k`` takes a pronoun object ("put it", وضعه)."""
    if tokens[k].pronoun:
        return True
    return k + 1 < len(tokens) and tokens[k + 1].role == PRON


_BUT = frozenset({"but", "rather", *(arabic.normalise(w) for w in ("بل", "لكن", "لكنه", "لكنها"))})


def correction_cut(tokens: list[Token]) -> int | None:
    """Where the right name starts in a correction: "it's not an apple, it's a
    tomato", "that is not a cup but a bottle", هذه ليست تفاحة، إنها طماطم, ليست
    تفاحة بل طماطم. None when the utterance is not one."""
    neg = next((i for i, t in enumerate(tokens[:4]) if t.role == NEG), None)
    if neg is None or not all(t.role in (DEM, PRON, COP, AUX) for t in tokens[:neg]):
        return None
    if tokens[0].lang == "en" and not any(t.role == COP for t in tokens[:neg]):
        return None  # "not the ball, the cup" has no statement to correct
    for k in range(neg + 1, len(tokens) - 1):
        if tokens[k].comma or tokens[k + 1].word in _BUT:
            start = k + 2 if tokens[k + 1].word in _BUT else k + 1
            return start if start < len(tokens) else None
    return None
