"""The dialogue's states and transitions as a diagram (``teachbot chat --machine``)."""

from __future__ import annotations

from teachbot.dialogue.machine import describe


def dialogue_diagram() -> str:
    """The dialogue's state machine as a Mermaid state diagram (paste into Markdown)."""
    return describe()
