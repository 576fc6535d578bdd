"""The dialogue's states and transitions, as data.

One waiting state per open question; ``idle`` waits for a command. Every
transition is a row of :data:`TRANSITIONS` in the ``transitions`` table form
(trigger, source, dest), so an illegal move (say, from ``idle`` straight to
confirming a classification nobody asked for being answered) raises
:class:`transitions.MachineError` instead of happening, and the whole
machine can be drawn (:func:`describe`).

Which flow owns which state is in :data:`FLOW_OF`; the flows live in
:mod:`teachbot.dialogue.flows`.
"""

from __future__ import annotations

from typing import Any

from transitions import Machine, MachineError

__all__ = [
    "FLOW_OF",
    "STATES",
    "TRANSITIONS",
    "WAITING_STATES",
    "MachineError",
    "build_machine",
    "describe",
]

#: Waiting state -> the flow module that asked (and takes the answer).
FLOW_OF: dict[str, str] = {
    "teach_name": "teach",
    "teach_confirm": "teach",
    "classify_confirm": "classify",
    "learn_type": "learn",
    "learn_category": "learn",
    "learn_colour": "learn",
    "learn_shape": "learn",
    "learn_use": "learn",
    "word_meaning": "word",
    "syntax_missing": "act",
    "offer_other": "act",
    "where_place": "places",
    "did_you_mean": "spelling",
}

WAITING_STATES: tuple[str, ...] = tuple(FLOW_OF)
STATES: list[str] = ["idle", *WAITING_STATES]

_LEARN = ["learn_type", "learn_category", "learn_colour", "learn_shape", "learn_use"]

#: Where each question may be asked from (besides ``idle``): the states whose
#: answer leads on to it.
_ASKED_FROM: dict[str, list[str]] = {
    "teach_name": ["teach_name", "teach_confirm"],
    "teach_confirm": ["teach_name", "teach_confirm", "classify_confirm"],
    "classify_confirm": [],
    "learn_type": ["classify_confirm", *_LEARN],
    "learn_category": ["teach_confirm", "word_meaning", *_LEARN],
    "learn_colour": ["teach_confirm", "word_meaning", *_LEARN],
    "learn_shape": ["teach_confirm", "word_meaning", *_LEARN],
    "learn_use": ["teach_confirm", "word_meaning", *_LEARN],
    "word_meaning": ["syntax_missing"],
    "syntax_missing": ["syntax_missing"],
    "offer_other": ["syntax_missing"],
    "where_place": ["where_place"],
    "did_you_mean": [],
}

#: The table: ask_<state> into each waiting state, ``finish`` back to idle.
TRANSITIONS: list[dict[str, Any]] = [
    {"trigger": f"ask_{state}", "source": ["idle", *_ASKED_FROM[state]], "dest": state}
    for state in WAITING_STATES
] + [{"trigger": "finish", "source": "*", "dest": "idle"}]


def build_machine(model: Any, *, after_state_change: str | None = None) -> Machine:
    """Attach the dialogue machine to ``model`` (its ``state`` attribute, its
    ``ask_<state>`` and ``finish`` triggers). Unlisted moves raise MachineError."""
    return Machine(
        model=model,
        states=STATES,
        transitions=TRANSITIONS,
        initial="idle",
        auto_transitions=False,
        after_state_change=after_state_change,
    )


def describe() -> str:
    """The machine as a Mermaid state diagram (paste into any Markdown viewer)."""
    lines = ["stateDiagram-v2", "    [*] --> idle"]
    for row in TRANSITIONS:
        sources = STATES if row["source"] == "*" else row["source"]
        for source in sources:
            if source == row["dest"]:
                continue
            lines.append(f"    {source} --> {row['dest']}: {row['trigger']}")
    return "\n".join(lines)
