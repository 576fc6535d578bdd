"""Slot filling: the words that are not the intent's own -> colour, shape, size,
type, places and unknown words of :class:`~teachbot.language.parsing.slots.Slots`."""

from __future__ import annotations

from teachbot.language.lexicon import Lexicon, Sense
from teachbot.language.parsing.grammar import (
    ADJECTIVE_KINDS,
    COP,
    DEM,
    DET,
    FOR,
    GENERIC,
    GOAL,
    KIND,
    LOC,
    NOUN_KINDS,
    PRON,
    SRC,
)
from teachbot.language.parsing.places import place_chain, place_phrase, set_place
from teachbot.language.parsing.slots import (
    Slots,
    own_word,
    unknown_form,
    unknown_subject_is_a,
    unknown_subject_used_for,
)
from teachbot.language.parsing.tokens import Token, is_noun
from teachbot.types import Intent


def _choose_object_sense(tokens: list[Token], i: int) -> Sense | None:
    """Pick the sense of a content word used inside a noun phrase.

    A word that is both a type and a shape or colour ("cube", "box",
    "orange") is the type when it heads the phrase, i.e. when no noun
    follows it in English (Arabic adjectives follow the noun, so there the
    first such word is the head).
    """
    tok = tokens[i]
    noun = tok.sense(*NOUN_KINDS)
    adjective = tok.sense(*ADJECTIVE_KINDS)
    if noun and adjective:
        if tok.lang == "en":
            nxt = next((t for t in tokens[i + 1 :] if t.role not in (DET,)), None)
            # "the orange circle", "the orange phone": a colour before a noun or shape.
            if nxt is not None and (
                nxt.noun or (nxt.senses and (is_noun(nxt) or nxt.sense("shape")))
            ):
                return adjective
        return noun
    return noun or adjective or tok.sense("function")


def fill_slots(
    tokens: list[Token], intent: Intent, skip: set[int], *, lexicon: Lexicon | None = None
) -> Slots:
    """Fill the object description and target place from the non-intent words."""
    slots = Slots()
    obj = slots.obj
    pp: str | None = None  # "loc", "goal", "src", "for" while inside a prepositional phrase
    after_pp_noun = False  # Arabic adjectives after a PP noun belong to it
    after_pp_article = True  # whether that PP noun carried ال (else an idafa may follow)
    after_copula = False
    chained = intent in _PLACE_CHAIN_INTENTS
    subject_places: list[str] = []  # place words outside any PP ("the table is ...")
    pp_places: list[str] = []  # places after a preposition, in order of mention
    modifier_place: str | None = None  # "on the kitchen table": the kitchen
    subject_unknown: list[int] = []  # unknown words before the first noun ("a gizmo is ...")
    type_at: int | None = None  # index of the word that gave obj.type
    consumed: set[int] = set()  # words read into an open-vocabulary place phrase
    for i, tok in enumerate(tokens):
        if i in consumed:
            continue
        if i in skip:
            if tok.pronoun:
                slots.deictic = True  # أحضرها: bring it
            if tok.role == COP:
                after_copula = True  # "is an apple a fruit?"
            pp = None
            continue
        if tok.role is not None:
            after_pp_noun = False
            if tok.role in (LOC, GOAL, SRC, FOR):
                pp = tok.role
            elif tok.role in (DEM, PRON):
                if pp is None:
                    slots.deictic = True
            elif tok.role in (COP, KIND):
                after_copula = True
            continue
        if tok.unknown:
            slots.unknown.append(unknown_form(tok))
            slots.unknown_surface.append(tok.surface)
            place_pp = pp if pp in (LOC, GOAL, SRC) else None
            if tok.lang == "ar" and tok.preposition == "ل":
                place_pp = GOAL
            elif tok.lang == "ar" and tok.preposition == "ب" and tok.noun:
                # ب is "in" or "with": بالكاميرا (with the camera), بالضبط (exactly)
                # are no places; only a known noun is taken as one.
                place_pp = LOC
            # A place fact names an unknown place only with a known noun ("the keys
            # are in the garage"); "in the zorb" leaves the word to be asked about.
            open_place = place_pp is not None and intent in _OPEN_PLACE_INTENTS
            word, end = (
                place_phrase(tokens, i)
                if open_place and (tok.noun or not chained)
                else (None, i + 1)
            )
            if word is not None:
                # Open vocabulary: an unknown noun after a preposition is the place.
                for j in range(i + 1, end):
                    consumed.add(j)
                    if tokens[j].unknown:
                        slots.unknown.append(unknown_form(tokens[j]))
                        slots.unknown_surface.append(tokens[j].surface)
                set_place(slots, intent, place_pp, word, chained, pp_places)
                pp = None
                after_pp_noun, after_pp_article = True, tok.article or tok.lang != "ar"
                continue
            if pp is None and obj.type is None:
                subject_unknown.append(i)
            if pp is not None and pp != FOR:
                pp = None
            continue
        if tok.sense("verb") and not tok.has_slot:
            pp = None  # "I want you to find ...": the "to" was not a goal
            continue
        if tok.pronoun and pp is None:
            slots.deictic = True
        if not tok.has_slot:
            continue
        slots.content_surface.append(tok.surface)
        local_pp = pp
        if tok.preposition:
            local_pp = {"ب": LOC, "ل": GOAL, "ك": None}.get(tok.preposition)
            if tok.preposition == "ب" and i - 1 in skip and tok.sense("place") is None:
                local_pp = None  # أمسك بالصندوق: the verb's object, not a place
            if tok.preposition == "ل" and tok.sense("function"):
                local_pp = FOR
        if after_pp_noun and tok.lang == "ar" and not is_noun(tok) and not tok.preposition:
            continue  # "على الطاولة الحمراء": the table is red, not the object
        if (
            chained
            and after_pp_noun
            and tok.lang == "ar"
            and not after_pp_article
            and tok.article
            and not tok.preposition
            and tok.sense("place")
        ):
            # "على طاولة المطبخ" (idafa, "on the table of the kitchen"): the kitchen holds it.
            pp_places.append(tok.sense("place").concept)  # type: ignore[union-attr]
            after_pp_noun = False
            continue
        after_pp_noun = False
        if local_pp == FOR and intent in (Intent.FIND, Intent.LOOK) and is_noun(tok):
            local_pp = None  # "search the living room for the ball": the ball is sought
        if local_pp == FOR or (tok.sense("function") and not is_noun(tok)):
            function = tok.sense("function")
            if function is not None:
                obj.function = obj.function or function.concept
            pp = None
            continue
        if local_pp in (LOC, GOAL, SRC) and intent not in (Intent.LOOK,):
            noun = tok.sense("place", "type", "category")
            if noun is None:
                continue  # an adjective inside the phrase ("on the red table")
            if noun.concept in GENERIC and tok.lang == "ar" and intent in _OPEN_PLACE_INTENTS:
                # غرفة الضيوف (the guests' room): a room named by an unknown noun.
                nxt = tokens[i + 1] if i + 1 < len(tokens) else None
                if nxt is not None and nxt.unknown and nxt.word.startswith("ال"):
                    consumed.add(i + 1)
                    slots.unknown.append(unknown_form(nxt))
                    slots.unknown_surface.append(nxt.surface)
                    set_place(
                        slots,
                        intent,
                        local_pp,
                        f"{own_word(tok)} {nxt.surface}",
                        chained,
                        pp_places,
                    )
                    pp = None
                    after_pp_noun = True
                    continue
            as_target = (intent in (Intent.PUT, Intent.RELEASE) and local_pp != SRC) or (
                intent in (Intent.BRING, Intent.TRACK, Intent.DRIVE) and local_pp == GOAL
            )
            if as_target:
                slots.target_place = slots.target_place or noun.concept
            elif chained:
                nxt = tokens[i + 1] if i + 1 < len(tokens) else None
                if (
                    tok.lang == "en"
                    and nxt is not None
                    and nxt.role is None
                    and nxt.sense("place") is not None
                    and noun.kind == "place"
                ):
                    modifier_place = modifier_place or noun.concept  # "kitchen" of "kitchen table"
                    continue
                pp_places.append(noun.concept)
                if modifier_place is not None:
                    pp_places.append(modifier_place)
                    modifier_place = None
            else:
                obj.place = obj.place or noun.concept
            pp = None
            after_pp_noun = True
            after_pp_article = tok.article or tok.lang != "ar"
            continue
        sense = _choose_object_sense(tokens, i)
        if sense is None:
            continue
        if sense.kind == "place":
            if intent == Intent.TELL_PLACE:
                subject_places.append(sense.concept)
            else:
                obj.place = obj.place or sense.concept
        elif sense.kind in NOUN_KINDS:
            if sense.concept in GENERIC:
                continue
            if obj.type is None:
                obj.type = sense.concept
                type_at = i
            elif obj.category is None and (
                after_copula
                # Arabic nominal sentence: التفاحة فاكهة (the apple is a fruit).
                or (tok.lang == "ar" and not tok.article and intent in (Intent.TEACH, Intent.WHAT))
            ):
                obj.category = sense.concept
        elif sense.kind == "colour":
            obj.colour = obj.colour or sense.concept
        elif sense.kind == "shape":
            obj.shape = obj.shape or sense.concept
        elif sense.kind == "size":
            obj.size = obj.size or sense.concept
        elif sense.kind == "function":
            obj.function = obj.function or sense.concept
    if chained:
        place_chain(
            slots,
            intent,
            subject_places,
            pp_places,
            modifier_place,
            lexicon,
            # a copula, or the verb of "you will find the table in the kitchen"
            stated=bool(skip) or any(t.role == COP for t in tokens),
            lang=next((t.lang for t in tokens if t.role is None), "en"),
        )
    if intent == Intent.TEACH and type_at is None and obj.function and subject_unknown:
        unknown_subject_used_for(tokens, slots, subject_unknown)
    if intent in (Intent.TEACH, Intent.WHAT) and type_at is not None:
        unknown_subject_is_a(
            tokens, slots, subject_unknown, type_at, slots_question=intent == Intent.WHAT
        )
    return slots


# Intents whose places form a chain: "the ball is on the table in the kitchen".
_PLACE_CHAIN_INTENTS = frozenset({Intent.TELL_PLACE, Intent.ANSWER})

# Intents whose unknown noun after a preposition is a place (open vocabulary).
_OPEN_PLACE_INTENTS = frozenset(
    {
        Intent.PUT, Intent.BRING, Intent.RELEASE, Intent.DRIVE, Intent.FIND, Intent.WHERE,
        Intent.GRIP, Intent.TRACK, Intent.TELL_PLACE, Intent.ANSWER,
    }
)  # fmt: skip
