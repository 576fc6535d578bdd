"""Base motion by command (seed 001 §IV.B): "turn left", "move forward 20 cm", "لف يسارا".

:func:`base_motion` reads an utterance's normalised words and returns a
:class:`~teachbot.types.BaseMotion` when the whole utterance is a base motion:
a motion verb and / or a direction, an optional amount with its unit, and
nothing else but politeness and small words. Amounts are metres for forward /
back and degrees for turns; a bare number takes the unit of the motion
(centimetres for a move, degrees for a turn). An utterance with any other
content word ("go back to the kitchen", "ارجع الكرة") is not a base motion.
"""

from __future__ import annotations

from teachbot.language import arabic
from teachbot.types import BaseMotion


def _ar(*words: str) -> frozenset[str]:
    return frozenset(arabic.normalise(w) for w in words)


# direction -> words. Arabic forms with their usual clitics (لليسار, للأمام) are listed.
DIRECTIONS: dict[str, frozenset[str]] = {
    "left": frozenset({"left", "leftwards"})
    | _ar("يسار", "يسارا", "اليسار", "لليسار", "شمال", "شمالا", "الشمال", "للشمال"),
    "right": frozenset({"right", "rightwards"}) | _ar("يمين", "يمينا", "اليمين", "لليمين"),
    "forward": frozenset({"forward", "forwards", "ahead", "straight", "front"})
    | _ar("أمام", "اماما", "الأمام", "للأمام", "قدام", "لقدام", "للامام"),
    "back": frozenset({"back", "backward", "backwards", "backs", "reverse"})
    | _ar("خلف", "الخلف", "للخلف", "وراء", "الوراء", "للوراء", "ورا"),
}
# Verbs that say a direction by themselves (تقدم = move forward, ارجع = go back).
DIRECTION_VERBS: dict[str, str] = {
    **dict.fromkeys(_ar("تقدم", "تقدمي", "تقدموا", "امش", "امشي"), "forward"),
    **dict.fromkeys(_ar("ارجع", "ارجعي", "تراجع", "تراجعي", "ارجعوا", "عد", "عودي"), "back"),
    "reverse": "back",
    "advance": "forward",
}
TURN_VERBS = frozenset({"turn", "rotate", "spin", "pivot", "face"}) | _ar(
    "لف", "لفي", "استدر", "استديري", "دور", "در", "دوري", "التف", "التفت", "انعطف"
)
MOVE_VERBS = frozenset({"move", "go", "drive", "step", "roll", "come", "walk", "head"}) | _ar(
    "تحرك", "تحركي", "اذهب", "اذهبي", "روح", "امش", "سر", "سيري", "اتجه", "توجه"
)
UNITS: dict[str, tuple[str, float]] = {
    **dict.fromkeys(("cm", "cms", "centimetre", "centimetres", "centimeter", "centimeters"),
                    ("length", 0.01)),
    **dict.fromkeys(("mm", "millimetre", "millimetres", "millimeter", "millimeters"),
                    ("length", 0.001)),
    **dict.fromkeys(("m", "metre", "metres", "meter", "meters"), ("length", 1.0)),
    **dict.fromkeys(("degree", "degrees", "deg", "degs"), ("angle", 1.0)),
    **dict.fromkeys(_ar("سم", "سنتيمتر", "سنتيمترا", "سنتيمترات", "سنتي", "سنتيمتراً"),
                    ("length", 0.01)),
    **dict.fromkeys(_ar("ملم", "مليمتر", "مليمترا"), ("length", 0.001)),
    **dict.fromkeys(_ar("متر", "مترا", "أمتار", "امتار"), ("length", 1.0)),
    **dict.fromkeys(_ar("درجة", "درجات", "درجه"), ("angle", 1.0)),
}  # fmt: skip
# Arabic dual units carry their number: مترين = two metres.
DUAL_UNITS: dict[str, tuple[str, float]] = {
    **dict.fromkeys(_ar("مترين", "متران"), ("length", 2.0)),
    **dict.fromkeys(_ar("درجتين"), ("angle", 2.0)),
    **dict.fromkeys(_ar("سنتيمترين"), ("length", 0.02)),
}
NUMBER_WORDS = {
    "one": 1, "two": 2, "three": 3, "four": 4, "five": 5, "ten": 10, "fifteen": 15,
    "twenty": 20, "thirty": 30, "forty": 40, "fifty": 50, "ninety": 90, "hundred": 100,
    "half": 0.5, "quarter": 0.25,
    **{arabic.normalise(k): v for k, v in {
        "واحد": 1, "اثنين": 2, "ثلاثة": 3, "خمسة": 5, "عشرة": 10, "عشرين": 20,
        "ثلاثين": 30, "خمسين": 50, "تسعين": 90, "مئة": 100, "نصف": 0.5,
    }.items()},
}  # fmt: skip
# Small words a base motion may carry ("turn to the left", "move a bit forward").
FILLER = frozenset("to the a bit little please by around up of and now then slowly".split()) | _ar(
    "إلى", "الى", "قليلا", "شوي", "شوية", "من", "فضلك", "لو", "سمحت", "الان", "ثم", "ب", "و"
)


def _number(word: str) -> float | None:
    if word.isdigit():
        return float(int(word))  # int() reads Arabic-Indic digits too (٩٠)
    try:
        return float(word.replace(",", "."))
    except ValueError:
        return NUMBER_WORDS.get(word)


def base_motion(words: list[str]) -> BaseMotion | None:
    """The base motion an utterance asks for, or None.

    Parameters
    ----------
    words : list of str
        The utterance's words, normalised (English lower case, Arabic by
        :func:`teachbot.language.arabic.normalise`), politeness removed.

    Returns
    -------
    BaseMotion or None

    Examples
    --------
    >>> base_motion(["turn", "right", "90", "degrees"])
    BaseMotion(direction='right', amount=90.0)
    >>> base_motion(["move", "forward", "20", "centimetres"])
    BaseMotion(direction='forward', amount=0.2)
    """
    direction: str | None = None
    verb = turn = False
    number: float | None = None
    unit: tuple[str, float] | None = None
    for word in words:
        if word in TURN_VERBS:
            verb = turn = True
        elif word in DIRECTION_VERBS:
            verb = True
            direction = direction or DIRECTION_VERBS[word]
        elif word in MOVE_VERBS:
            verb = True
        elif any(word in forms for forms in DIRECTIONS.values()):
            found = next(d for d, forms in DIRECTIONS.items() if word in forms)
            if direction is not None and direction != found:
                return None
            direction = found
        elif word in UNITS:
            unit = UNITS[word]
        elif word in DUAL_UNITS:
            if number is not None:
                return None
            unit, number = (DUAL_UNITS[word][0], 1.0), DUAL_UNITS[word][1]
        elif _number(word) is not None:
            if number is not None:
                return None
            number = _number(word)
        elif word in FILLER:
            continue
        else:
            return None
    if turn and direction is None and "around" in words:
        return BaseMotion("left", 180.0)  # "turn around": a half turn
    if words[:2] == ["back", "up"]:
        verb = True  # "back up (a little)"
    if direction is None or not verb:
        return None  # a bare "right" is a yes, a bare "left" a tracking hint
    if turn and direction in ("forward", "back"):
        # "turn back" / "turn around" is a half turn.
        return BaseMotion("left", 180.0) if direction == "back" else None
    if number is None:
        return BaseMotion(direction, None)
    turning = direction in ("left", "right")
    if unit is None:
        unit = ("angle", 1.0) if turning else ("length", 0.01)
    if (unit[0] == "angle") != turning:
        return None  # "turn left 20 cm", "move forward 30 degrees"
    return BaseMotion(direction, round(number * unit[1], 6))
