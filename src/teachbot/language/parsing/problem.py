"""The problem report of a command not understood: what was understood, what
is missing, which words are unknown (:class:`~teachbot.types.SyntaxProblem`)."""

from __future__ import annotations

from teachbot.language.parsing.grammar import (
    AUX,
    NAMING_INTENTS,
    NEEDS_OBJECT,
    NEEDS_TARGET,
    POLITE,
)
from teachbot.language.parsing.slots import Slots
from teachbot.language.parsing.tokens import Token
from teachbot.types import Intent, SyntaxProblem


def _understood(intent: Intent, slots: Slots) -> list[str]:
    parts = [] if intent == Intent.UNKNOWN else [f"intent={intent.value}"]
    for name in ("type", "colour", "shape", "size", "place", "function", "category"):
        value = getattr(slots.obj, name)
        if value is not None:
            parts.append(f"{name}={value}")
    if slots.target_place:
        parts.append(f"target_place={slots.target_place}")
    if slots.deictic:
        parts.append("object=this")
    return parts


def syntax_problem(
    intent: Intent, slots: Slots, tokens: list[Token], lang: str
) -> SyntaxProblem | None:
    understood = _understood(intent, slots)
    missing: list[str] = []
    unknown = list(slots.unknown)
    if intent == Intent.UNKNOWN:
        if not tokens or all(t.role in (POLITE, AUX) for t in tokens):
            message = "The utterance has no words I can use."
            missing = ["intent"]
        else:
            message = "I could not tell what you want me to do."
            missing = ["intent"]
        if unknown:
            message += " Unknown words: " + ", ".join(unknown) + "."
        return SyntaxProblem(understood, missing, unknown, message)
    no_object = slots.obj.is_empty() and slots.obj.word is None  # "the phone" is an object
    if intent in NEEDS_OBJECT and no_object and not slots.deictic and not unknown:
        missing.append("object")
    if intent == Intent.WHERE and no_object and not slots.deictic and not unknown:
        missing.append("object")
    if (
        intent in NEEDS_TARGET
        and slots.target_place is None
        and not (unknown and not slots.obj.is_empty())
    ):
        missing.append("target_place")
    if intent in NAMING_INTENTS:
        unknown_problem: list[str] = []
    else:
        unknown_problem = unknown
    if not missing and not unknown_problem:
        return None
    parts = []
    if missing:
        parts.append(
            f"'{intent.value}' needs " + " and ".join(m.replace("_", " ") for m in missing)
        )
    if unknown_problem:
        parts.append("unknown words: " + ", ".join(unknown_problem))
    return SyntaxProblem(understood, missing, unknown_problem, "; ".join(parts) + ".")
