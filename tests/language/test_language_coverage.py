"""Every seed type, colour and place combines in both languages (vocabulary coverage)."""

from __future__ import annotations

import pytest

from teachbot.knowledge.vocabulary import SEED_VOCABULARY
from teachbot.language import Lexicon, parse
from teachbot.types import Intent

LEXICON = Lexicon()
TYPES = [e for e in SEED_VOCABULARY if e.kind == "type"]
COLOURS = [e for e in SEED_VOCABULARY if e.kind == "colour"]
PLACES = [e for e in SEED_VOCABULARY if e.kind == "place"]


def _feminine(noun: str) -> bool:
    return noun.endswith("ة")


@pytest.mark.parametrize("kind", TYPES, ids=lambda e: e.concept)
def test_every_type_with_every_colour(kind):
    for colour in COLOURS:
        english = parse(f"please find the {colour.en[0]} {kind.en[0]}", LEXICON)
        noun = " ".join("ال" + w for w in kind.ar[0].split())  # الجسم الكروي
        # Arabic adjectives agree with the noun: masculine form first, feminine second.
        feminine = LEXICON.gender(kind.concept) == "f"
        adjective = colour.ar[1] if feminine and len(colour.ar) > 1 else colour.ar[0]
        arabic = parse(f"من فضلك ابحث عن {noun} ال{adjective}", LEXICON)
        for command in (english, arabic):
            assert command.intent == Intent.FIND, command.text
            assert (command.object.type, command.object.colour) == (kind.concept, colour.concept), (
                command.text
            )
            assert command.problem is None, command.text


@pytest.mark.parametrize("place", PLACES, ids=lambda e: e.concept)
def test_every_place_as_target_and_as_told_place(place):
    for kind in TYPES[:4]:
        english = parse(f"put the {kind.en[0]} on the {place.en[0]}", LEXICON)
        arabic = parse(
            f"ضع ال{kind.ar[0]} على ال{place.ar[0]}".replace("ال" + "غرفة", "غرفة"), LEXICON
        )
        for command in (english, arabic):
            assert command.intent == Intent.PUT, command.text
            assert command.object.type == kind.concept, command.text
            assert command.target_place == place.concept, command.text
        told = parse(f"the {kind.en[0]} is in the {place.en[0]}", LEXICON)
        assert told.intent == Intent.TELL_PLACE and told.object.place == place.concept
