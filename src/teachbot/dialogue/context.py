"""What a conversation flow may use of the session: :class:`Context`.

The flows (:mod:`teachbot.dialogue.flows`) are written against this
protocol, not against :class:`~teachbot.dialogue.session.Session`, so the
session imports the flows and the flows never import the session: the
dialogue package has no import circle. The session satisfies it; a test
double may too.
"""

from __future__ import annotations

from typing import Any, Protocol

from teachbot.dialogue.phrasing import Noun, Phrasing
from teachbot.dialogue.ports import AppearancePort, Memory, SeenObject
from teachbot.dialogue.referents import Referent
from teachbot.dialogue.seeing import View
from teachbot.types import ActionResult, Command, ObjectDescription

__all__ = ["Context"]


class Context(Protocol):
    """The conversation's state between turns and the session's helpers."""

    # -- state held between turns
    store: Memory
    appearance: AppearancePort | None
    lexicon: Any
    view: View
    language: str
    speaker: str | None
    state: str
    pending: Any
    referent: Referent | None
    holding: tuple[SeenObject, str | None] | None
    actions: list[ActionResult]
    seen_here: set[tuple[str | None, str | None, str | None]]

    # -- the waiting state (teachbot.dialogue.machine)
    def wait(self, state: str, pending: Any = None) -> None: ...

    def finish(self) -> bool: ...

    def route(self, command: Command) -> str:
        """Start the conversation ``command`` asks for (:func:`teachbot.dialogue.flows.route`)."""
        ...

    # -- reading
    def parse_text(self, text: str, language: str) -> Command | None: ...

    def reparse(self, command: Command) -> Command: ...

    def resolve_words(self, command: Command) -> Command: ...

    def teach_lexicon(self, word: str, language: str, concept: str, kind: str) -> None: ...

    def name_of(self, concept: str, language: str, form: str | None = None) -> str | None: ...

    # -- speaking
    @property
    def phrasing(self) -> Phrasing: ...

    def noun(
        self,
        type: str | None = None,
        shape: str | None = None,
        word: str | None = None,
        plural: bool = False,
    ) -> Noun: ...

    def say(self, key: str, noun: Noun | None = None, **fields: object) -> str: ...

    def phrase(
        self,
        *,
        type: str | None = None,
        colour: str | None = None,
        shape: str | None = None,
        word: str | None = None,
        definite: bool = False,
        article: bool = True,
    ) -> str: ...

    def desc_phrase(self, desc: ObjectDescription, *, definite: bool = True) -> str: ...

    def desc_noun(self, desc: ObjectDescription) -> Noun: ...

    def concept_name(self, concept: str) -> str: ...

    def remember_word(self, concept: str, word: str | None) -> None: ...

    def seen_type(self, obj: SeenObject) -> str | None: ...

    def seen_word(self, obj: SeenObject, type: str | None) -> str | None: ...

    def seen_phrase(self, obj: SeenObject, *, definite: bool = False) -> str: ...

    def where_in_view(self, obj: SeenObject) -> str: ...

    def action_reply(
        self,
        result: ActionResult,
        done_key: str,
        *,
        phrase: str,
        noun: Noun | None,
        verb: str,
        **fields: object,
    ) -> str: ...

    # -- seeing and acting
    def visible(self) -> list[SeenObject]: ...

    def refer(self, obj: SeenObject, type: str | None = None, word: str | None = None) -> None: ...

    def recognise(self, obj: SeenObject) -> tuple[str, float] | None: ...

    def forget_recognitions(self) -> None: ...

    def do(self, name: str, *args: Any, target: str | None = None) -> ActionResult: ...
