"""Places in a command: a place phrase after a preposition, a place that holds
another ("on the table in the kitchen"), and which slot a place fills."""

from __future__ import annotations

from teachbot.language.lexicon import Lexicon
from teachbot.language.parsing.grammar import GENERIC, GOAL, SRC, default_lexicon
from teachbot.language.parsing.slots import Slots, own_word
from teachbot.language.parsing.tokens import Token
from teachbot.types import Intent


def set_place(
    slots: Slots, intent: Intent, pp: str | None, place: str, chained: bool, pp_places: list[str]
) -> None:
    """Put a place into the slot its preposition and the intent give it."""
    as_target = (intent in (Intent.PUT, Intent.RELEASE) and pp != SRC) or (
        intent in (Intent.BRING, Intent.TRACK, Intent.DRIVE) and pp == GOAL
    )
    if as_target:
        slots.target_place = slots.target_place or place
    elif chained:
        pp_places.append(place)
    else:
        slots.obj.place = slots.obj.place or place


def place_phrase(tokens: list[Token], i: int) -> tuple[str | None, int]:
    """The open-vocabulary place starting at the unknown word ``i`` and the index
    after it: English compounds ("laundry room", "guest room") run over the
    following unknown words and a generic room word; an Arabic place is one word
    (its adjectives and idafa nouns follow it and are not part of its name here).
    None when a known place ends the compound ("the coffee table": the table)."""
    end = i + 1
    first = tokens[i]
    if first.lang == "ar" and not first.word.startswith(("ال", "بال", "لل")) and end < len(tokens):
        nxt = tokens[end]
        if nxt.unknown and nxt.lang == "ar" and nxt.word.startswith("ال"):
            # An indefinite noun then a definite one: an idafa, غسالة الصحون.
            return f"{own_word(first)} {nxt.surface}", end + 1
    if tokens[i].lang == "en":
        while end < len(tokens) and tokens[end].role is None and tokens[end].lang == "en":
            nxt = tokens[end]
            generic = nxt.sense("category", "place")
            if nxt.unknown or (generic is not None and generic.concept in GENERIC):
                end += 1
                continue
            if generic is not None:
                return None, i + 1  # "the coffee table": the known place is the head
            break
    return " ".join(own_word(t) for t in tokens[i:end]), end


def place_chain(
    slots: Slots,
    intent: Intent,
    subject_places: list[str],
    pp_places: list[str],
    modifier_place: str | None,
    lexicon: Lexicon | None,
    *,
    stated: bool,
    lang: str,
) -> None:
    """Set ``object.place`` and the containing ``target_place`` from the places said.

    "the table is in the kitchen" / الطاولة في المطبخ: a place word as the
    subject of a place statement is the thing located (``object.type``), the
    place after the preposition is where it is. "the ball is on the table in
    the kitchen" / الكرة على الطاولة في المطبخ: the first place is where the
    object is, the next one holds that place (``target_place``, which the
    dialogue stores as the container). A room named before furniture ("in the
    kitchen on the table") is still the container. In English the subject
    needs a copula ("the table is in ..."): "the table in the kitchen" is a
    noun phrase, a place answer.
    """
    obj = slots.obj
    if modifier_place is not None:
        pp_places.append(modifier_place)  # "on the kitchen" with no noun after it
    if (
        intent == Intent.TELL_PLACE
        and subject_places
        and pp_places
        and obj.type is None
        and subject_places[0] not in pp_places
        and (stated or lang == "ar")
    ):
        obj.type = subject_places.pop(0)
    chain: list[str] = []
    for place in ([obj.place] if obj.place else []) + subject_places + pp_places:
        if place not in chain:
            chain.append(place)
    if not chain:
        return
    if len(chain) >= 2 and _is_room(chain[0], lexicon) and not _is_room(chain[1], lexicon):
        chain[0], chain[1] = chain[1], chain[0]
    obj.place = chain[0]
    if len(chain) >= 2 and slots.target_place is None:
        slots.target_place = chain[1]


def _is_room(place: str, lexicon: Lexicon | None) -> bool:
    entry = (lexicon or default_lexicon()).entry(place)
    return entry is not None and "room" in entry.parents
