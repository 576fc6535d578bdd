"""The dialogue manager: kept as the name callers know for :class:`Session`.

``from teachbot.dialogue.manager import DialogueManager, Turn`` keeps working
with the same constructor keywords and members (``respond``, ``handle``,
``greeting``, ``tick``, ``state``, ``lexicon``, ``holding``). The states and
transitions are in :mod:`teachbot.dialogue.machine`, the conversations in
:mod:`teachbot.dialogue.flows`, the phrasing in :mod:`teachbot.dialogue.phrasing`.
"""

from __future__ import annotations

from teachbot.dialogue.machine import STATES, WAITING_STATES
from teachbot.dialogue.session import MAX_UTTERANCE_CHARS, Session, Turn

#: The same class: a dialogue manager is a session.
DialogueManager = Session

__all__ = ["MAX_UTTERANCE_CHARS", "STATES", "WAITING_STATES", "DialogueManager", "Session", "Turn"]
