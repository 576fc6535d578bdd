"""The dialogue session: one utterance in, one :class:`Turn` out, one store transaction.

The session holds what a conversation needs between turns -- the waiting
state (:mod:`teachbot.dialogue.machine`) with its typed pending data, the
object under discussion (:class:`~teachbot.dialogue.referents.Referent`),
what the robot holds. Its helpers come by concept: reading text into
commands (:mod:`~teachbot.dialogue.reading`), phrasing replies
(:mod:`~teachbot.dialogue.speaking`), seeing and acting
(:mod:`~teachbot.dialogue.acting`); the flows see it as a
:class:`~teachbot.dialogue.context.Context`. It decides nothing about a
particular conversation itself: it parses, lets the pending question take
the answer when the utterance fits it, else drops the question (saying so
once) and routes the utterance as a new command (:func:`flows.turn`).
"""

from __future__ import annotations

import time
import traceback
from collections.abc import Callable
from typing import Any

from teachbot.dialogue import flows, replies
from teachbot.dialogue.acting import Acting
from teachbot.dialogue.machine import WAITING_STATES, build_machine
from teachbot.dialogue.ports import (
    AppearancePort,
    Memory,
    MotionPort,
    NoMotion,
    PerceptionPort,
    SeenObject,
)
from teachbot.dialogue.reading import MAX_UTTERANCE_CHARS, default_parse
from teachbot.dialogue.referents import Referent
from teachbot.dialogue.seeing import View
from teachbot.dialogue.speaking import Speaking
from teachbot.dialogue.turn import Turn, object_dict
from teachbot.knowledge.store.errors import ReadOnlyMemoryError
from teachbot.types import ActionResult, Command, Intent

__all__ = ["MAX_UTTERANCE_CHARS", "WAITING_STATES", "Session", "Turn"]


class Session(Speaking, Acting):
    """Bilingual teaching dialogue over a memory and perception / motion ports.

    Parameters
    ----------
    store : Memory
        The memory (a :class:`teachbot.knowledge.store.KnowledgeStore`).
    perception : PerceptionPort
        What is in view.
    motion : MotionPort, optional
        Pointing, fetching, gripping; default :class:`~teachbot.dialogue.ports.NoMotion`.
    appearance : AppearancePort, optional
        Learns / recognises the look of objects in view.
    parse : callable, optional
        ``parse(text, lexicon, language=...) -> Command``; default
        :func:`teachbot.language.parse`. Needed only for :meth:`respond`.
    lexicon : optional
        A :class:`teachbot.language.Lexicon`; built from the store's learned
        words when omitted and a parser is available.
    language : {"en", "ar"}
        Reply language when an utterance has no letters to tell.
    speaker : str, optional
        Who is talking (stored with every learned word and fact).
    clock : callable
        Seconds, monotonic (default :func:`time.monotonic`); injectable for tests.
    timeout_s : float
        How long a question waits for its answer.
    """

    def __init__(
        self,
        store: Memory,
        perception: PerceptionPort,
        *,
        motion: MotionPort | None = None,
        appearance: AppearancePort | None = None,
        parse: Callable[..., Command] | None = None,
        lexicon: Any = None,
        language: str = "en",
        speaker: str | None = None,
        clock: Callable[[], float] = time.monotonic,
        timeout_s: float = 60.0,
    ) -> None:
        if language not in replies.LANGUAGES:
            raise ValueError(f"language must be one of {replies.LANGUAGES}, got {language!r}")
        if timeout_s <= 0:
            raise ValueError(f"timeout_s must be positive, got {timeout_s!r}")
        self.store = store
        self.perception = perception
        self.motion = motion if motion is not None else NoMotion()
        self.appearance = appearance
        self.parse = parse if parse is not None else default_parse()
        self.lexicon = lexicon
        self.default_language = language
        self.language = language
        self.speaker = speaker
        self.clock = clock
        self.timeout_s = float(timeout_s)
        self.waiting_since: float | None = None
        self.last_error = None
        #: What the robot holds after grip: (object, its label or None).
        self.holding: tuple[SeenObject, str | None] | None = None
        #: The typed data of the open question (a dataclass of its flow), or None.
        self.pending: Any = None
        self.referent: Referent | None = None
        self.actions: list[ActionResult] = []
        #: (type, colour, shape) whose place the robot itself saw / made this session.
        self.seen_here: set[tuple[str | None, str | None, str | None]] = set()
        self._names = {}
        self.user_words = {}
        #: What is in view, as the conversation sees it (matching, recognition).
        self.view = View(store, perception, appearance)
        self.state = "idle"
        self.machine = build_machine(self, after_state_change="on_state_change")
        if self.lexicon is None and self.parse is not None:
            self.lexicon = self.build_lexicon()

    # ------------------------------------------------------------------ state

    def on_state_change(self) -> None:
        """After every move of the machine: start (or stop) the question's clock."""
        self.waiting_since = None if self.state == "idle" else self.clock()
        if self.state == "idle":
            self.pending = None

    def wait(self, state: str, pending: Any = None) -> None:
        """Enter the waiting ``state`` (its ``ask_`` trigger; an illegal move
        raises :class:`transitions.MachineError`) holding ``pending``."""
        getattr(self, f"ask_{state}")()
        self.pending = pending

    def timed_out(self) -> bool:
        """True if a question has waited longer than ``timeout_s``."""
        return (
            self.state != "idle"
            and self.waiting_since is not None
            and self.clock() - self.waiting_since > self.timeout_s
        )

    def tick(self) -> str | None:
        """Drop a question that timed out; returns the polite reply, or None."""
        if self.timed_out():
            self.finish()
            return replies.render("timeout", self.language)
        return None

    def greeting(self) -> str:
        return replies.render("greeting", self.language)

    # ------------------------------------------------------------------ turns

    def respond(self, text: str) -> Turn:
        """Parse one utterance and answer it (never raises for any ``str``)."""
        if not isinstance(text, str):
            raise ValueError(f"respond expects the utterance as str, got {type(text).__name__}")
        return self.handle(self.read(text), utterance=text)

    def handle(self, command: Command, *, utterance: str | None = None) -> Turn:
        """Answer one parsed command (for callers with their own parser, and tests)."""
        if not isinstance(command, Command):
            raise ValueError(f"handle expects a Command, got {type(command).__name__}")
        self.language = (
            command.language if command.language in replies.LANGUAGES else self.default_language
        )
        parts: list[str] = []
        if self.timed_out():
            parts.append(self.say("timeout"))
            self.finish()
        self.last_error = None
        self.view.forget()
        self.actions = []
        learned: list[str] = []
        try:
            with self.store.transaction():
                before = self.store.last_event_id()
                parts.append(flows.turn(self, self.with_word(command)))
                learned = [summary for _id, _kind, summary in self.store.events_since(before)]
        except Exception as exc:  # the dialogue must always reply; the transaction rolled back
            self.last_error = traceback.format_exc()
            self.machine.set_state("idle", model=self)
            self.on_state_change()
            read_only = isinstance(exc, ReadOnlyMemoryError)
            parts.append(self.say("memory_read_only" if read_only else "internal_error"))
            learned = []
        actions = [result.to_dict() for result in self.actions]
        return Turn(
            utterance=utterance if utterance is not None else command.text,
            language=self.language,
            intent=str(
                command.intent.value if isinstance(command.intent, Intent) else command.intent
            ),
            object=object_dict(command.object),
            unknown_words=list(command.unknown_words),
            state=self.state,
            reply=" ".join(p for p in parts if p),
            learned=learned,
            error=self.last_error.strip().splitlines()[-1] if self.last_error else None,
            referent=self.referent_dict(),
            action=actions[-1] if actions else None,
            actions=actions,
        )

    def route(self, command: Command) -> str:
        """Start the conversation ``command`` asks for, as a new command (a flow
        hands on a command it waited for this way)."""
        return flows.route(self, command)

    def referent_dict(self) -> dict[str, Any] | None:
        """The object under discussion as a turn reports it, or None."""
        ref = self.referent
        if ref is None:
            return None
        return {
            "id": ref.obj.id,
            "description": self.phrase(
                type=ref.type, colour=ref.obj.colour, shape=ref.obj.shape, word=ref.word
            ),
            "type": ref.type,
            "colour": ref.obj.colour,
            "shape": ref.obj.shape,
        }
