"""The object slots a command is filled into (:class:`Slots`) and the words
without a concept: their own form, and "a gizmo is a toy" / "used for" facts."""

from __future__ import annotations

from dataclasses import dataclass, field

from teachbot.language import arabic
from teachbot.language.parsing.grammar import COP, FOR, KIND, USED
from teachbot.language.parsing.tokens import Token, is_noun
from teachbot.types import ObjectDescription


@dataclass
class Slots:
    obj: ObjectDescription = field(default_factory=ObjectDescription)
    target_place: str | None = None
    deictic: bool = False
    unknown: list[str] = field(default_factory=list)
    unknown_surface: list[str] = field(default_factory=list)
    content_surface: list[str] = field(default_factory=list)


def unknown_form(tok: Token) -> str:
    """How an unknown word is reported: English lower case; Arabic as written
    (diacritics removed) without a leading article, so the dialogue can store
    the bare word ("الزورب" -> "زورب") and later read it with any clitics."""
    if tok.lang != "ar":
        return tok.word
    for prefix in ("وال", "فال", "بال", "كال", "لل", "ال"):
        rest = len(tok.word) - len(prefix)
        if tok.word.startswith(prefix) and rest >= 2:
            if len(tok.surface) == len(tok.word):
                return tok.surface[len(prefix) :]
            return tok.word[len(prefix) :]
    return tok.surface if len(tok.surface) == len(tok.word) else tok.word


def own_word(tok: Token) -> str:
    """The user's own form of a noun: English lower case; Arabic as written,
    without the article, an attached preposition or a possessive ending
    (هاتفي -> هاتف, نظارتي -> نظارة, بالمنشفة -> منشفة)."""
    if tok.lang != "ar":
        return tok.word
    if tok.span > 1:
        return tok.surface
    if tok.unknown or not tok.base:
        form = unknown_form(tok)
        if not tok.article and not tok.preposition and len(form) >= 4 and form.endswith("ي"):
            form = form[:-1]  # a possessive "my": هاتفي
            if form.endswith("ت") and not form.endswith("ات"):
                form = form[:-1] + "ة"
        return form
    for split in arabic.candidate_splits(tok.word):
        if split.base != tok.base:
            continue
        start = len(tok.word) - len(split.base) - len(split.suffix)
        if len(tok.surface) != len(tok.word):
            return split.base
        own = tok.surface[start : start + len(split.base)]
        if split.suffix and own.endswith("ت") and split.base.endswith("ه"):
            own = own[:-1] + "ة"  # كرتي -> كرة
        return own
    return tok.surface


def _new_word_id(tokens: list[Token], indices: list[int]) -> str:
    """The concept id the dialogue makes for a new name (``_concept_id`` there):
    English words in lower case joined by "_", Arabic words without the article."""
    words = [unknown_form(tokens[i]) for i in indices]
    if tokens[indices[0]].lang == "ar":
        return " ".join(words)
    return "_".join(w.casefold() for w in words)


def unknown_subject_used_for(tokens: list[Token], slots: Slots, subject_unknown: list[int]) -> None:
    """ "a gizmo is used for playing" / الزورب يستخدم للعب: a use stated for a new
    word; like :func:`unknown_subject_is_a`, the word also names ``object.type``."""
    if slots.deictic or slots.obj.type is not None:
        return
    verb = next((i for i, t in enumerate(tokens) if t.role in (COP, USED, FOR)), None)
    if verb is None or any(i > verb for i in subject_unknown):
        return
    if any(t.role is None and is_noun(t) for t in tokens[:verb]):
        return
    slots.obj.type = _new_word_id(tokens, subject_unknown)


def unknown_subject_is_a(
    tokens: list[Token],
    slots: Slots,
    subject_unknown: list[int],
    type_at: int,
    *,
    slots_question: bool,
) -> None:
    """ "a gizmo is a toy" / الزورب لعبة / الزورب نوع من الألعاب: an unknown word
    stated to be a known kind. The kind is ``object.category``; the new word
    stays in ``unknown_words`` and also names ``object.type`` (the concept id
    the dialogue makes for a new name: English words joined by "_", Arabic
    without the article), so that the fact can be stored at once. In the
    question "is a gizmo a toy?" / هل الزورب لعبة؟ only the category is set:
    the word is not known yet, so there is no concept to ask about.
    """
    obj = slots.obj
    if obj.category is not None or not subject_unknown or slots.deictic:
        return
    if any(i > type_at for i in subject_unknown):
        return
    head = tokens[type_at]
    before = tokens[:type_at]
    stated = any(t.role in (COP, KIND) for t in before)
    if head.lang == "ar" and not stated:
        # A nominal sentence: a definite unknown subject, an indefinite predicate.
        first = tokens[subject_unknown[0]]
        stated = not head.article and first.lang == "ar" and first.word.startswith("ال")
    if not stated or any(t.role is None and is_noun(t) for t in before):
        return
    obj.category = obj.type
    # "is a gizmo a toy?": the dialogue asks what the word means first.
    obj.type = None if slots_question else _new_word_id(tokens, subject_unknown)
