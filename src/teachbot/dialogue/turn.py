"""What one exchange leaves behind: :class:`Turn` (the chat's ``--json`` line)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from teachbot.types import ObjectDescription

__all__ = ["Turn", "object_dict"]


@dataclass
class Turn:
    """One exchange: what was heard, what was understood, what the robot said.

    ``referent`` is the object under discussion after the turn ({id,
    description, type, colour, shape} or None); ``actions`` every action the
    turn asked of the robot, in order (each {name, target, ok, cause,
    imagined}); ``action`` the last of them (or None), kept for callers that
    read one; ``truth`` what a simulator knows about the scene (filled by the
    caller; in :meth:`to_dict` only when set).
    """

    utterance: str
    language: str
    intent: str
    object: dict[str, str | None]
    unknown_words: list[str]
    state: str
    reply: str
    learned: list[str] = field(default_factory=list)
    error: str | None = None
    referent: dict[str, Any] | None = None
    action: dict[str, Any] | None = None
    truth: dict[str, Any] | None = None
    actions: list[dict[str, Any]] = field(default_factory=list)

    def __post_init__(self) -> None:
        if self.action is not None and not self.actions:
            self.actions = [self.action]  # built by a caller that knows one action only
        elif self.actions and self.action is None:
            self.action = self.actions[-1]

    def to_dict(self) -> dict[str, Any]:
        data: dict[str, Any] = {
            "utterance": self.utterance,
            "language": self.language,
            "intent": self.intent,
            "object": self.object,
            "unknown_words": self.unknown_words,
            "state": self.state,
            "reply": self.reply,
            "learned": self.learned,
            "referent": self.referent,
            "action": self.action,
            "actions": list(self.actions),
        }
        if self.error is not None:
            data["error"] = self.error
        if self.truth is not None:
            data["truth"] = self.truth
        return data


def object_dict(desc: ObjectDescription) -> dict[str, str | None]:
    """The slots of a parsed object description, as a turn reports them."""
    return {
        "type": desc.type,
        "colour": desc.colour,
        "shape": desc.shape,
        "size": desc.size,
        "place": desc.place,
        "function": desc.function,
        "category": desc.category,
    }
