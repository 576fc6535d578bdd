"""The dialogue session: one utterance in, one :class:`Turn` out, one store transaction.

The session holds what a conversation needs between turns -- the waiting
state (:mod:`teachbot.dialogue.machine`) with its typed pending data, the
object under discussion (:class:`~teachbot.dialogue.referents.Referent`),
what the robot holds -- and the helpers the flows use to see, act and
phrase (:mod:`teachbot.dialogue.flows`). It decides nothing about a
particular conversation itself: it parses, lets the pending question take
the answer when the utterance fits it, else drops the question (saying so
once) and routes the utterance as a new command.
"""

from __future__ import annotations

import time
import traceback
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Any

from teachbot.dialogue import replies
from teachbot.dialogue.machine import WAITING_STATES, build_machine
from teachbot.dialogue.phrasing import Noun, Phrasing
from teachbot.dialogue.ports import (
    AppearancePort,
    Memory,
    MotionPort,
    NoMotion,
    PerceptionPort,
    SeenObject,
    as_result,
)
from teachbot.dialogue.referents import Referent, words_of
from teachbot.dialogue.seeing import View
from teachbot.knowledge.store.errors import ReadOnlyMemoryError
from teachbot.language import english
from teachbot.types import ActionResult, Command, Intent, ObjectDescription

__all__ = ["MAX_UTTERANCE_CHARS", "WAITING_STATES", "Session", "Turn"]

#: Utterances longer than this are cut before parsing (a pasted book should
#: not stall the robot); the reply still comes.
MAX_UTTERANCE_CHARS = 2000

_DONT_KNOW = (
    "don't know",
    "dont know",
    "do not know",
    "no idea",
    "not sure",
    "nothing",
    "لا أعرف",
    "لا اعرف",
    "لا أدري",
    "لا ادري",
    "لست متأكد",
    "لا شيء",
)


@dataclass
class Turn:
    """One exchange: what was heard, what was understood, what the robot said.

    ``referent`` is the object under discussion after the turn ({id,
    description, type, colour, shape} or None), ``action`` the last action
    the turn asked of the robot ({name, target, ok, cause, imagined} or
    None), ``truth`` what a simulator knows about the scene (filled by the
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
        }
        if self.error is not None:
            data["error"] = self.error
        if self.truth is not None:
            data["truth"] = self.truth
        return data


def _default_parse() -> Callable[..., Command] | None:
    try:
        from teachbot.language import parse  # type: ignore[attr-defined]
    except ImportError:  # the language layer is not there (yet)
        return None
    return parse


class Session:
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
        self.motion: MotionPort = motion if motion is not None else NoMotion()
        self.appearance = appearance
        self.parse = parse if parse is not None else _default_parse()
        self.lexicon = lexicon
        self.default_language = language
        self.language = language
        self.speaker = speaker
        self.clock = clock
        self.timeout_s = float(timeout_s)
        self.waiting_since: float | None = None
        self.last_error: str | None = None
        #: What the robot holds after grip: (object, its label or None).
        self.holding: tuple[SeenObject, str | None] | None = None
        #: The typed data of the open question (a dataclass of its flow), or None.
        self.pending: Any = None
        #: The object under discussion.
        self.referent: Referent | None = None
        #: Every action asked of the robot this turn, as results.
        self.actions: list[ActionResult] = []
        #: (type, colour, shape) whose place the robot itself saw / made this session.
        self.seen_here: set[tuple[str | None, str | None, str | None]] = set()
        self._names: dict[tuple[str, str, str | None], str | None] = {}
        #: The user's own English noun per concept ("mug" for cup), kept for replies.
        self.user_words: dict[str, str] = {}
        #: What is in view, as the conversation sees it (matching, recognition).
        self.view = View(store, perception, appearance)
        self.state = "idle"
        self.machine = build_machine(self, after_state_change="_state_changed")
        if self.lexicon is None and self.parse is not None:
            self.lexicon = self._build_lexicon()

    # ------------------------------------------------------------------ state

    def _state_changed(self) -> None:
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
        return self.handle(self._parse(text), utterance=text)

    def handle(self, command: Command, *, utterance: str | None = None) -> Turn:
        """Answer one parsed command (for callers with their own parser, and tests)."""
        from teachbot.dialogue import flows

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
            self._state_changed()
            read_only = isinstance(exc, ReadOnlyMemoryError)
            parts.append(self.say("memory_read_only" if read_only else "internal_error"))
            learned = []
        obj = command.object
        return Turn(
            utterance=utterance if utterance is not None else command.text,
            language=self.language,
            intent=str(
                command.intent.value if isinstance(command.intent, Intent) else command.intent
            ),
            object={
                "type": obj.type,
                "colour": obj.colour,
                "shape": obj.shape,
                "size": obj.size,
                "place": obj.place,
                "function": obj.function,
                "category": obj.category,
            },
            unknown_words=list(command.unknown_words),
            state=self.state,
            reply=" ".join(p for p in parts if p),
            learned=learned,
            error=self.last_error.strip().splitlines()[-1] if self.last_error else None,
            referent=self._referent_dict(),
            action=self.actions[-1].to_dict() if self.actions else None,
        )

    def _referent_dict(self) -> dict[str, Any] | None:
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

    # ------------------------------------------------------------------ parsing

    def _parse(self, text: str) -> Command:
        clipped = text[:MAX_UTTERANCE_CHARS]
        from_script = _script_language(clipped, self.default_language)
        if self.parse is None:
            raise ValueError("no parser available: pass parse= or install teachbot.language")
        try:
            command = self.parse(clipped, self.lexicon, language=from_script)
        except Exception:  # a parser bug must not silence the robot
            self.last_error = traceback.format_exc()
            command = Command(text=clipped, language=from_script, intent=Intent.UNKNOWN)
        if not any(ch.isalpha() for ch in clipped):
            command = replace(command, language=self.default_language)
        return command

    def parse_text(self, text: str, language: str) -> Command | None:
        """Parse a piece of an utterance (a correction's tail), or None."""
        if self.parse is None or not text.strip():
            return None
        try:
            return self.resolve_words(self.parse(text, self.lexicon, language=language))
        except Exception:
            return None

    def reparse(self, command: Command) -> Command:
        """After learning words, read a postponed command again."""
        if self.parse is not None and command.text:
            try:
                fresh = self.parse(command.text, self.lexicon, language=command.language)
                return self.with_word(self.resolve_words(fresh))
            except Exception:
                pass
        return self.resolve_words(command)

    def resolve_words(self, command: Command) -> Command:
        """Fill empty slots from unknown words the store has learned since parsing."""
        if not command.unknown_words:
            return command
        obj = replace(command.object)
        left = []
        for word in command.unknown_words:
            concept = self.store.concept_for_word(word, command.language)
            kind = self.store.kind_of(concept) if concept else None
            if kind is None:
                left.append(word)
                continue
            slot = {"colour": "colour", "shape": "shape", "place": "place", "size": "size"}.get(
                kind, "type"
            )
            if getattr(obj, slot) is None:
                setattr(obj, slot, concept)
            else:
                left.append(word)
        return replace(command, object=obj, unknown_words=left)

    def with_word(self, command: Command) -> Command:
        """Fill ``object.word`` with the user's own English noun for the type
        ("my mug" -> mug, while the type is cup) when the parser did not."""
        desc = command.object
        if desc.word or desc.type is None or command.language != "en":
            return command
        if self.lexicon is None or not hasattr(self.lexicon, "lookup"):
            return command
        name = self.name_of(desc.type, "en")
        for token in words_of(command.text):
            try:
                senses = self.lexicon.lookup(token, "en")
            except Exception:
                continue
            if any(s.concept == desc.type for s in senses):
                if token != name and token.isalpha():
                    return replace(command, object=replace(desc, word=token))
                return command
        return command

    def _build_lexicon(self) -> Any:
        try:
            from teachbot.language import Lexicon  # type: ignore[attr-defined]
        except ImportError:
            return None
        lexicon = Lexicon()
        for word, language, concept in self.store.learned_words():
            kind = self.store.kind_of(concept) or "type"
            try:
                lexicon.add(word, language, concept, kind=kind)
            except ValueError:
                continue  # a kind the lexicon does not take (e.g. the root): skip the word
        return lexicon

    def reload_words(self) -> None:
        """Read the learned words from the store again (after one was forgotten or
        respelled outside the conversation)."""
        self._names.clear()
        self.view.forget()
        if self.parse is not None:
            self.lexicon = self._build_lexicon()

    def teach_lexicon(self, word: str, language: str, concept: str, kind: str) -> None:
        self._names.clear()
        self.view.forget()
        if self.lexicon is not None and hasattr(self.lexicon, "add"):
            try:
                self.lexicon.add(word, language, concept, kind=kind)
            except ValueError:
                pass

    # ------------------------------------------------------------------ phrasing

    def name_of(self, concept: str, language: str, form: str | None = None) -> str | None:
        """Display name of a concept (cached; cleared when words are learned)."""
        key = (concept, language, form)
        if key not in self._names:
            self._names[key] = self.store.word_for(concept, language, form=form)
        return self._names[key]

    @property
    def phrasing(self) -> Phrasing:
        return Phrasing(self.language, self.name_of, self.lexicon)

    def noun(
        self,
        type: str | None = None,
        shape: str | None = None,
        word: str | None = None,
        plural: bool = False,
    ) -> Noun:
        """The noun a reply is about (for agreement): the type, else the shape."""
        return self.phrasing.noun(type or shape, word=word, plural=plural)

    def say(self, key: str, noun: Noun | None = None, **fields: object) -> str:
        """Render ``key`` with agreement fields for ``noun`` (the noun under discussion)."""
        agreement = self.phrasing.agreement(noun)
        for name, value in agreement.items():
            fields.setdefault(name, value)
        return replies.render(key, self.language, **fields)

    def phrase(
        self,
        *,
        type: str | None = None,
        colour: str | None = None,
        shape: str | None = None,
        word: str | None = None,
        definite: bool = False,
        article: bool = True,
    ) -> str:
        if word is None and type is not None and self.language == "en":
            word = self.user_words.get(type)
        word = self._singular(word, type)
        return self.phrasing.noun_phrase(
            type=type, colour=colour, shape=shape, word=word, definite=definite, article=article
        )

    def desc_phrase(self, desc: ObjectDescription, *, definite: bool = True) -> str:
        return self.phrase(
            type=desc.type, colour=desc.colour, shape=desc.shape, word=desc.word, definite=definite
        )

    def desc_noun(self, desc: ObjectDescription) -> Noun:
        return self.noun(desc.type, desc.shape, desc.word)

    def concept_name(self, concept: str) -> str:
        return self.name_of(concept, self.language) or concept.replace("_", " ")

    def _singular(self, word: str | None, concept: str | None) -> str | None:
        """ "balls" for a ball -> "ball": one object is phrased in the singular
        ("a red ball", not "a red balls"); other own words stay as they are."""
        if not word or concept is None:
            return word
        if self.language == "ar":
            plural = getattr(self.lexicon, "plural", None)
            try:
                is_plural = plural is not None and plural(concept, "ar") == word
            except (KeyError, ValueError):
                is_plural = False
            return None if is_plural else word  # كرات -> the concept's own singular noun
        names = {concept, self.name_of(concept, "en")}
        return next((c for c in english.inflection_candidates(word) if c in names), word)

    def remember_word(self, concept: str, word: str | None) -> None:
        """Keep the user's own noun for ``concept`` ("my mug") for later replies."""
        word = self._singular(word, concept)
        if word and self.language == "en" and word != self.name_of(concept, "en"):
            self.user_words[concept] = word

    def seen_type(self, obj: SeenObject) -> str | None:
        """What an object in view is: its learned label, else the 3-D kind perception gave."""
        label = self.recognise(obj)
        return label[0] if label else self.view.kind_concept(obj)

    def seen_word(self, obj: SeenObject, type: str | None) -> str | None:
        """The English noun for ``obj`` as ``type``: the user's word, else the kind
        perception gave when it names the type differently ("mug" for cup)."""
        if type is None or self.language != "en":
            return None
        if type in self.user_words:
            return self.user_words[type]
        if (
            obj.kind
            and self.view.kind_concept(obj) == type
            and obj.kind != self.name_of(type, "en")
        ):
            return obj.kind
        return None

    def seen_phrase(self, obj: SeenObject, *, definite: bool = False) -> str:
        type = self.seen_type(obj)
        return self.phrase(
            type=type,
            colour=obj.colour,
            shape=obj.shape,
            word=self.seen_word(obj, type),
            definite=definite,
        )

    def seen_noun(self, obj: SeenObject) -> Noun:
        return self.noun(self.seen_type(obj), obj.shape)

    # ------------------------------------------------------------------ perception

    def visible(self) -> list[SeenObject]:
        return self.view.visible()

    def refer(self, obj: SeenObject, type: str | None = None, word: str | None = None) -> None:
        """Make ``obj`` the object under discussion."""
        if type is None and self.referent is not None and self.referent.obj.id == obj.id:
            type, word = self.referent.type, word or self.referent.word
        self.referent = Referent(obj=obj, type=type, word=word)

    def recognise(self, obj: SeenObject) -> tuple[str, float] | None:
        """The label of an object in view, or None (see :meth:`View.recognise`)."""
        return self.view.recognise(obj)

    def forget_recognitions(self) -> None:
        self.view.forget()

    def where_in_view(self, obj: SeenObject) -> str:
        x = obj.position[0]
        key = "left" if x < 0.4 else "right" if x > 0.6 else "centre"
        where = replies.POSITIONS[key][self.language]
        others = [o for o in self.visible() if o.id != obj.id]
        if others:
            nearest = min(
                others, key=lambda o: abs(o.position[0] - x) + abs(o.position[1] - obj.position[1])
            )
            side = "left_of" if x < nearest.position[0] else "right_of"
            other = self.seen_phrase(nearest, definite=True)
            sep = ", " if self.language == "en" else "، "
            where += sep + replies.POSITIONS[side][self.language].format(other=other)
        return where

    # ------------------------------------------------------------------ acting

    def do(self, name: str, *args: Any, target: str | None = None) -> ActionResult:
        """Ask the motion port for action ``name``; the result (never a bare
        bool) is kept for the turn's ``action``."""
        method = getattr(self.motion, name, None)
        if method is None:
            result = ActionResult(name, False, "no_arm", target)
        else:
            result = as_result(method(*args), name, target)
        self.actions.append(result)
        return result

    def action_reply(
        self,
        result: ActionResult,
        done_key: str,
        *,
        phrase: str,
        noun: Noun | None,
        verb: str,
        **fields: object,
    ) -> str:
        """What to say about an action, built from its result only."""
        if result.ok and result.imagined:
            for key in (f"imagined_{verb}", f"imagined_{result.name}"):
                if key in replies.TEMPLATES:
                    return self.say(key, noun, phrase=phrase, **fields)
        if result.ok:
            return self.say(done_key, noun, phrase=phrase, **fields)
        key = f"cause_{result.cause}"
        verb_text = self.phrasing.verb(verb, noun)
        if key in replies.TEMPLATES:
            return self.say(key, noun, phrase=phrase, verb=verb_text, **fields)
        return self.say("motion_failed", noun, phrase=phrase, verb=verb_text)


def is_dont_know(command: Command) -> bool:
    """ "I don't know" / لا أعرف as an answer: the same as "no" to a question."""
    if command.intent == Intent.NO:
        return True
    text = " ".join(command.text.casefold().replace("’", "'").split())
    return any(phrase in text for phrase in _DONT_KNOW)


def _script_language(text: str, default: str) -> str:
    try:
        from teachbot.language.detect import detect_language
    except ImportError:
        arabic = sum(1 for ch in text if "\u0600" <= ch <= "\u06ff")
        latin = sum(1 for ch in text if ch.isascii() and ch.isalpha())
        if arabic == latin:
            return default
        return "ar" if arabic > latin else "en"
    return detect_language(text, default=default)
