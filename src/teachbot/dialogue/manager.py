"""The dialogue manager: a hierarchical finite-state machine over parsed commands.

States (``transitions.extensions.HierarchicalMachine``; nested names are
joined with ``_``)::

    idle
    teach      name, confirm          seed 002 teaching dialogue
    classify   confirm                seed 002 classification dialogue
    learn      type, category, colour, shape, use
                                      seed 000 learning dialogue (unknown object)
    word       meaning                new-word acquisition
    syntax     missing                a command without its object / place
    where      place                  where-is, when memory has no answer

Every state but ``idle`` waits for an answer. From every state ``cancel``
and ``stop`` go back to ``idle``; a waiting state older than ``timeout_s``
(on the injectable ``clock``) is dropped politely on the next turn. An
utterance that is not an answer to the pending question (a new command)
drops the question and is handled as a command. Find, fetch, grip, track,
describe and the knowledge questions answer at once from ``idle``.

Each turn runs in one store transaction: whatever the turn learns is
committed together, or (on an internal error) not at all.
"""

from __future__ import annotations

import re
import time
import traceback
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Any

from transitions.extensions import HierarchicalMachine

from teachbot.dialogue import replies
from teachbot.dialogue.ports import (
    AppearancePort,
    MotionPort,
    NoMotion,
    PerceptionPort,
    SeenObject,
)
from teachbot.knowledge.store import KnowledgeStore
from teachbot.types import Command, Intent, ObjectDescription

STATES: list[Any] = [
    "idle",
    {"name": "teach", "children": ["name", "confirm"]},
    {"name": "classify", "children": ["confirm"]},
    {"name": "learn", "children": ["type", "category", "colour", "shape", "use"]},
    {"name": "word", "children": ["meaning"]},
    {"name": "syntax", "children": ["missing"]},
    {"name": "where", "children": ["place"]},
]

#: The waiting (leaf) states, each entered by the trigger ``ask_<state>``.
WAITING_STATES = (
    "teach_name",
    "teach_confirm",
    "classify_confirm",
    "learn_type",
    "learn_category",
    "learn_colour",
    "learn_shape",
    "learn_use",
    "word_meaning",
    "syntax_missing",
    "where_place",
)

#: Utterances longer than this are cut before parsing (a pasted book should
#: not stall the robot); the reply still comes.
MAX_UTTERANCE_CHARS = 2000

_OBJECT_VERBS = (Intent.FIND, Intent.BRING, Intent.GRIP, Intent.TRACK, Intent.LOOK, Intent.PUT)
_ANSWERISH = (Intent.ANSWER, Intent.YES, Intent.NO, Intent.TEACH, Intent.TELL_PLACE, Intent.UNKNOWN)
_NEGATIVE_WORDS = {"no", "nothing", "dont", "don't", "know", "unknown", "idk", "لا", "أعرف", "اعرف"}


@dataclass
class Turn:
    """One exchange: what was heard, what was understood, what the robot said."""

    utterance: str
    language: str
    intent: str
    object: dict[str, str | None]
    unknown_words: list[str]
    state: str
    reply: str
    learned: list[str] = field(default_factory=list)
    error: str | None = None

    def to_dict(self) -> dict[str, Any]:
        data = {
            "utterance": self.utterance,
            "language": self.language,
            "intent": self.intent,
            "object": self.object,
            "unknown_words": self.unknown_words,
            "state": self.state,
            "reply": self.reply,
            "learned": self.learned,
        }
        if self.error is not None:
            data["error"] = self.error
        return data


@dataclass
class _Learning:
    """What the learning dialogue has gathered so far."""

    name: str | None = None
    surface: str | None = None  # the word the user used for the new name
    language: str = "en"
    category: str | None = None
    colour: str | None = None
    shape: str | None = None
    use: str | None = None
    obj: SeenObject | None = None
    retry: Command | None = None
    asked: set[str] = field(default_factory=set)
    is_new: bool = True


def _default_parse() -> Callable[..., Command] | None:
    try:
        from teachbot.language import parse  # type: ignore[attr-defined]
    except ImportError:  # the language layer is not there (yet)
        return None
    return parse


class DialogueManager:
    """Bilingual teaching dialogue over a knowledge store and perception / motion ports.

    Parameters
    ----------
    store : KnowledgeStore
        The memory (concepts, words, places, objects).
    perception : PerceptionPort
        What is in view.
    motion : MotionPort, optional
        Pointing, fetching, gripping; default :class:`~teachbot.dialogue.ports.NoMotion`.
    appearance : AppearancePort, optional
        Learns / recognises the look of objects in view; without it the
        robot recognises objects by the colour and shape it remembered.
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
        store: KnowledgeStore,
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
        #: What the robot holds after bring / grip: (object, its label or None).
        self.holding: tuple[SeenObject, str | None] | None = None
        self._learning: _Learning | None = None
        self._pending: dict[str, Any] = {}
        self._names: dict[tuple[str, str, str | None], str | None] = {}
        self._recognised: dict[tuple[str, str | None, str | None], tuple[str, float] | None] = {}
        self.state = "idle"
        self.machine = HierarchicalMachine(
            model=self,
            states=STATES,
            initial="idle",
            auto_transitions=False,
            after_state_change="_state_changed",
        )
        for leaf in WAITING_STATES:
            self.machine.add_transition(f"ask_{leaf}", "*", leaf)
        self.machine.add_transition("finish", "*", "idle")
        if self.lexicon is None and self.parse is not None:
            self.lexicon = self._build_lexicon()

    # ------------------------------------------------------------------ plumbing

    def _state_changed(self) -> None:
        self.waiting_since = None if self.state == "idle" else self.clock()
        if self.state == "idle":
            self._learning = None
            self._pending = {}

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

    def _wait(
        self,
        state: str,
        *,
        pending: dict[str, Any] | None = None,
        learning: _Learning | None = None,
    ) -> None:
        """Enter a waiting state (trigger ``ask_<state>``) holding what its answer needs."""
        getattr(self, f"ask_{state}")()
        if pending is not None:
            self._pending = pending
        if learning is not None:
            self._learning = learning

    def _teach_lexicon(self, word: str, language: str, concept: str, kind: str) -> None:
        self._names.clear()
        self._recognised = {}
        if self.lexicon is not None and hasattr(self.lexicon, "add"):
            try:
                self.lexicon.add(word, language, concept, kind=kind)
            except ValueError:
                pass

    def name_of(self, concept: str, language: str, form: str | None = None) -> str | None:
        """Display name of a concept (cached; the cache is cleared when words are learned)."""
        key = (concept, language, form)
        if key not in self._names:
            self._names[key] = self.store.word_for(concept, language, form=form)
        return self._names[key]

    def _say(self, key: str, **fields: object) -> str:
        return replies.render(key, self.language, **fields)

    def _phrase(
        self,
        *,
        type: str | None = None,
        colour: str | None = None,
        shape: str | None = None,
        definite: bool = False,
        article: bool = True,
    ) -> str:
        return replies.noun_phrase(
            self.name_of,
            self.language,
            type=type,
            colour=colour,
            shape=shape,
            definite=definite,
            article=article,
        )

    def _it(self, concept: str | None) -> str:
        """ "it" / هو / هي agreeing with the noun."""
        if self.language == "en":
            return "it"
        noun = self.name_of(concept, "ar", None) if concept else None
        return "هي" if noun and replies.is_feminine_arabic(noun) else "هو"

    def _this(self, type_: str | None, shape: str | None = None) -> str:
        """The demonstrative agreeing with the noun: "this" / هذا / هذه."""
        if self.language == "en":
            return "this"
        noun = (
            (self.name_of(type_ or shape or "thing", "ar", None) or "") if (type_ or shape) else ""
        )
        return "هذه" if replies.is_feminine_arabic(noun) else "هذا"

    def _desc_phrase(self, desc: ObjectDescription, *, definite: bool = True) -> str:
        return self._phrase(type=desc.type, colour=desc.colour, shape=desc.shape, definite=definite)

    def _property_name(self, key: str, value: str, noun: str) -> str:
        """A colour agrees with the noun in Arabic (التفاحة حمراء); others as they are."""
        if key == "colour" and self.language == "ar":
            noun_word = self.name_of(noun, "ar", None) or ""
            form = "feminine" if replies.is_feminine_arabic(noun_word) else "masculine"
            return self.name_of(value, "ar", form) or self._concept_name(value)
        return self._concept_name(value)

    def _kind_name(self, category: str) -> str:
        """A kind after "a kind of" / "نوع من": bare in English, definite in Arabic
        (نوع من الفاكهة)."""
        return replies.noun_phrase(
            self.name_of,
            self.language,
            type=category,
            article=False,
            definite=self.language == "ar",
        )

    def _for_use(self, function: str) -> str:
        """ "for playing" / للعب (ل + ال: one lam drops before a word starting with lam)."""
        word = self._concept_name(function)
        if self.language == "en":
            return "for " + word
        if word.startswith("ال"):
            word = word[2:]
        return ("ل" if word.startswith("ل") else "لل") + word

    def _concept_name(self, concept: str) -> str:
        return self.name_of(concept, self.language) or concept.replace("_", " ")

    # ------------------------------------------------------------------ public API

    def respond(self, text: str) -> Turn:
        """Parse one utterance and answer it (never raises for any ``str``)."""
        if not isinstance(text, str):
            raise ValueError(f"respond expects the utterance as str, got {type(text).__name__}")
        return self.handle(self._parse(text), utterance=text)

    def handle(self, command: Command, *, utterance: str | None = None) -> Turn:
        """Answer one parsed command (for callers with their own parser, and tests)."""
        if not isinstance(command, Command):
            raise ValueError(f"handle expects a Command, got {type(command).__name__}")
        self.language = (
            command.language if command.language in replies.LANGUAGES else (self.default_language)
        )
        parts: list[str] = []
        if self.timed_out():
            parts.append(self._say("timeout"))
            self.finish()
        self.last_error = None
        self._recognised = {}
        learned: list[str] = []
        try:
            with self.store.transaction():
                before = self.store.last_event_id()
                parts.append(self._dispatch(command))
                learned = [summary for _id, _kind, summary in self.store.events_since(before)]
        except Exception:  # the dialogue must always reply; the transaction rolled back
            self.last_error = traceback.format_exc()
            self.machine.set_state("idle", model=self)
            self._state_changed()
            parts.append(self._say("internal_error"))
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
                "function": getattr(obj, "function", None),
                "category": getattr(obj, "category", None),
            },
            unknown_words=list(command.unknown_words),
            state=self.state,
            reply=" ".join(p for p in parts if p),
            learned=learned,
            error=self.last_error.strip().splitlines()[-1] if self.last_error else None,
        )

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
        if not _has_letters(clipped):
            command = replace(command, language=self.default_language)
        return command

    def _reparse(self, command: Command) -> Command:
        """After learning words, read a postponed command again."""
        if self.parse is not None and command.text:
            try:
                fresh = self.parse(command.text, self.lexicon, language=command.language)
                return self._resolve_words(fresh)
            except Exception:
                pass
        return self._resolve_words(command)

    def _resolve_words(self, command: Command) -> Command:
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

    # ------------------------------------------------------------------ dispatch

    def _dispatch(self, command: Command) -> str:
        intent = command.intent
        if intent == Intent.CANCEL:
            was_idle = self.state == "idle"
            self.finish()
            return self._say("nothing_to_cancel" if was_idle else "cancelled")
        if intent == Intent.STOP:
            self.motion.stop()
            self.finish()
            return self._say("stopped")
        if self.state != "idle":
            if _is_dont_know(command):
                command = replace(command, intent=Intent.NO)
            handler = getattr(self, f"_answer_{self.state}")
            answer = handler(command)
            if answer is not None:
                return answer
            self.finish()  # not an answer: a new command replaces the question
        return self._command(command)

    def _command(self, command: Command) -> str:
        command = self._resolve_words(command)
        intent = command.intent
        obj = command.object
        needs_object = intent in (*_OBJECT_VERBS, Intent.WHERE, Intent.WHAT_COLOUR)
        if (
            command.unknown_words
            and obj.type is None
            and (needs_object or intent in (Intent.UNKNOWN, Intent.WHAT, Intent.TELL_PLACE))
        ):
            return self._ask_word(command.unknown_words[0], command)
        if intent in (Intent.DESCRIBE, Intent.WHAT) and _only_place(obj):
            return self._contents(obj.place)  # type: ignore[arg-type]
        if intent == Intent.DESCRIBE:
            if obj.type is not None:
                return self._about_concept(obj.type)
            return self._describe()
        if intent == Intent.LOOK and obj.is_empty():
            return self._describe()
        if intent in (Intent.FIND, Intent.BRING, Intent.GRIP, Intent.TRACK, Intent.LOOK):
            if obj.is_empty() or (obj.type is None and obj.colour is None and obj.shape is None):
                return self._ask_missing(command)
            return self._act(command)
        if intent == Intent.PUT:
            return self._put(command)
        if intent == Intent.RELEASE:
            if not self.motion.release():
                return self._say("motion_failed_plain")
            self.holding = None
            return self._say("released")
        if intent == Intent.LEARN:
            if obj.type is not None:
                return self._start_teaching(command)
            self.ask_teach_name()
            self._pending = {"teach": command}
            return self._say("ask_what_to_learn")
        if intent == Intent.TEACH:
            category = getattr(obj, "category", None)
            function = getattr(obj, "function", None)
            if obj.type is not None and (category is not None or function is not None):
                return self._teach_fact(obj.type, category=category, function=function)
            if obj.type is None and command.unknown_words:
                return self._confirm_new_name(command, " ".join(command.unknown_words))
            if obj.type is None:
                self.ask_teach_name()
                return self._say("ask_what_to_learn")
            return self._start_teaching(command)
        if intent == Intent.WHAT:
            category = getattr(obj, "category", None)
            if obj.type is not None and category is not None:
                return self._is_a(obj.type, category)
            if obj.type is not None and self.store.kinds_of(obj.type, kinds=("type",)):
                return self._list_kinds(obj.type)
            if obj.type is not None and obj.type != "thing":
                if not self.store.has_concept(obj.type):
                    return self._start_learning(_Learning(name=obj.type, language=self.language))
                return self._about_concept(obj.type)
            return self._classify(command)
        if intent == Intent.WHAT_COLOUR:
            return self._what_colour(command)
        if intent == Intent.WHERE:
            if obj.type is None and obj.colour is None and obj.shape is None:
                return self._ask_missing(command)
            return self._where(command)
        if intent == Intent.TELL_PLACE:
            return self._tell_place(command)
        name = _introduced_name(command)
        if name is not None:
            # "my name is Sara" / اسمي سارة: who teaches from now on (stored with words).
            self.speaker = name
            return self._say("nice_to_meet", name=name)
        if intent in (Intent.YES, Intent.NO, Intent.ANSWER):
            return self._say("no_question")
        if command.problem is not None and command.problem.understood:
            return self._say("not_understood_part", understood=" ".join(command.problem.understood))
        return self._say("not_understood")

    # ------------------------------------------------------------------ perception helpers

    def _visible(self) -> list[SeenObject]:
        return list(self.perception.visible_objects())

    def _recognise(self, obj: SeenObject) -> tuple[str, float] | None:
        """The label of an object in view (memoised within a turn until something is
        learned): the appearance port first, then memory of objects with the same
        colour and shape."""
        key = (obj.id, obj.colour, obj.shape)
        if key not in self._recognised:
            self._recognised[key] = self._recognise_now(obj)
        return self._recognised[key]

    def _recognise_now(self, obj: SeenObject) -> tuple[str, float] | None:
        if self.appearance is not None:
            result = self.appearance.recognise(obj)
            if result is not None and result[1] >= 0.5:
                return result
        if obj.colour is None and obj.shape is None:
            return None
        remembered = [
            o for o in self.store.objects(colour=obj.colour, shape=obj.shape) if o.type != "thing"
        ]
        if remembered:
            labels = {o.type for o in remembered}
            return remembered[0].type, 1.0 / len(labels)
        return None

    def _matches(self, desc: ObjectDescription) -> tuple[list[SeenObject], bool]:
        """Objects in view fitting ``desc``, best first, and whether the robot is sure."""
        found, level = self._graded_matches(desc)
        return found, level >= 2

    def _graded_matches(self, desc: ObjectDescription) -> tuple[list[SeenObject], int]:
        """Objects in view fitting ``desc``, best first, with the evidence level:
        3 recognised (learned appearance or remembered object), 2 colour and shape
        both fit what is known of the type (or no type asked), 1 one of them fits,
        0 nothing known about the type's look."""
        scored: list[tuple[int, SeenObject]] = []
        type_known = desc.type not in (None, "thing")
        props = self.store.properties(desc.type) if type_known else {}
        for obj in self._visible():
            if desc.colour and obj.colour != desc.colour:
                continue
            if desc.shape and obj.shape != desc.shape:
                continue
            if desc.size and obj.size and obj.size != desc.size:
                continue
            score = 2
            if type_known:
                label = self._recognise(obj)
                if label is not None and self.store.is_a(label[0], desc.type):
                    score = 3
                elif label is not None and label[1] >= 0.99:
                    continue  # confidently something else
                else:
                    expected_colour = (props.get("colour") or [None])[0]
                    expected_shape = (props.get("shape") or [None])[0]
                    if (expected_colour and obj.colour and expected_colour != obj.colour) or (
                        expected_shape and obj.shape and expected_shape != obj.shape
                    ):
                        continue
                    score = sum(
                        1
                        for known, seen in (
                            (desc.colour or expected_colour, obj.colour),
                            (desc.shape or expected_shape, obj.shape),
                        )
                        if known is not None and known == seen
                    )
            scored.append((score, obj))
        if not scored:
            return [], 0
        best = max(s for s, _ in scored)
        chosen = [o for s, o in scored if s == best]
        chosen.sort(key=lambda o: (o.position[0], o.position[1]))
        return chosen, best

    def _where_in_view(self, obj: SeenObject) -> str:
        x = obj.position[0]
        key = "left" if x < 0.4 else "right" if x > 0.6 else "centre"
        where = replies.POSITIONS[key][self.language]
        others = [o for o in self._visible() if o.id != obj.id]
        if others:
            nearest = min(
                others, key=lambda o: abs(o.position[0] - x) + abs(o.position[1] - obj.position[1])
            )
            side = "left_of" if x < nearest.position[0] else "right_of"
            label = self._recognise(nearest)
            other = self._phrase(
                type=label[0] if label else None,
                colour=nearest.colour,
                shape=nearest.shape,
                definite=True,
            )
            sep = ", " if self.language == "en" else "، "
            where += sep + replies.POSITIONS[side][self.language].format(other=other)
        return where

    def _seen_phrase(self, obj: SeenObject, *, definite: bool = False) -> str:
        label = self._recognise(obj)
        return self._phrase(
            type=label[0] if label else None, colour=obj.colour, shape=obj.shape, definite=definite
        )

    def _in_focus(self, desc: ObjectDescription | None = None) -> SeenObject | None:
        """The object "this" refers to: the one matching ``desc``, else the only
        or the most central, largest object in view."""
        objects = self._visible()
        if desc is not None and (desc.colour or desc.shape):
            # A slot perception could not tell (no shape model, say) does not
            # rule an object out; one that contradicts the description does.
            def fits(obj: SeenObject) -> int | None:
                score = 0
                for wanted, seen in ((desc.colour, obj.colour), (desc.shape, obj.shape)):
                    if wanted is None:
                        continue
                    if seen is not None and seen != wanted:
                        return None
                    score += seen == wanted
                return score

            scored = [(fits(o), o) for o in objects]
            candidates = [(score, o) for score, o in scored if score is not None]
            if not candidates:
                return None
            best = max(score for score, _ in candidates)
            objects = [o for score, o in candidates if score == best]
        if not objects:
            return None
        return min(
            objects, key=lambda o: abs(o.position[0] - 0.5) + abs(o.position[1] - 0.5) - o.area
        )

    # ------------------------------------------------------------------ describe

    def _describe(self) -> str:
        objects = sorted(self._visible(), key=lambda o: o.position[0])
        if not objects:
            return self._say("see_nothing")
        items = []
        for obj in objects:
            x = obj.position[0]
            key = "left" if x < 0.4 else "right" if x > 0.6 else "centre"
            items.append(f"{self._seen_phrase(obj)} {replies.POSITIONS[key][self.language]}")
        return self._say(
            "see_objects",
            count=replies.count_phrase(len(objects), self.language),
            items=replies.join_items(items, self.language),
        )

    def _about_concept(self, concept: str) -> str:
        info = self.store.concept(concept)
        if info is None:
            return self._say("kinds_none", name=concept)
        ancestors = [a for a in self.store.ancestors(concept) if a != "thing"][:2]
        props = self.store.properties(concept)
        details = []
        for key in ("colour", "shape"):
            if props.get(key):
                details.append(self._property_name(key, props[key][0], concept))
        for use in props.get("used_for", [])[:2]:
            details.append(self._for_use(use))
        parents = replies.join_items(
            [self._kind_name(a) for a in ancestors] or [self._phrase(type="thing")],
            self.language,
        )
        sep = ", " if self.language == "en" else "، "
        return self._say(
            "know_concept",
            name=self._phrase(type=concept, definite=self.language == "ar"),
            parents=("a kind of " if self.language == "en" else "نوع من ") + parents
            if ancestors
            else parents,
            details=(sep + sep.join(details)) if details else "",
        )

    def _teach_fact(self, name: str, *, category: str | None, function: str | None) -> str:
        """ "an apple is a fruit" / "a ball is used for playing": a fact about a kind."""
        known = (category is None or self.store.is_a(name, category)) and (
            function is None or function in self.store.properties(name).get("used_for", [])
        )
        if not known:
            # a kind named here for the first time ("a gizmo is a toy") gets its word
            # too, so "find the gizmo" is understood afterwards
            is_new = self.store.concept(name) is None
            self.store.add_concept(
                name,
                parents=[category] if category else [],
                properties={"used_for": function} if function else None,
                words=[(name, self.language)] if is_new else [],
                speaker=self.speaker,
            )
            if is_new:
                self._teach_lexicon(name, self.language, name, "type")
        details = []
        if category:
            details.append(
                ("a kind of " if self.language == "en" else "نوع من ") + self._kind_name(category)
            )
        if function:
            details.append(self._for_use(function))
        sep = ", " if self.language == "en" else "، "
        return self._say(
            "fact_known" if known else "fact_learned",
            name=self._phrase(type=name, definite=True),
            details=sep.join(details),
        )

    def _is_a(self, name: str, category: str) -> str:
        fields = {
            "name": self._phrase(type=name, definite=self.language == "ar"),
            "category": replies.noun_phrase(
                self.name_of, self.language, type=category, article=self.language == "en"
            ),
        }
        if self.store.is_a(name, category):
            return self._say("is_a_yes", **fields)
        return self._say("is_a_no", **fields)

    def _list_kinds(self, category: str) -> str:
        kinds = [k for k in self.store.kinds_of(category, kinds=("type",))]
        name = self._concept_name(category)
        if not kinds:
            return self._say("kinds_none", name=name)
        return self._say(
            "kinds_known",
            name=name,
            items=replies.join_items([self._concept_name(k) for k in kinds], self.language),
        )

    # ------------------------------------------------------------------ find / fetch / grip

    def _act(self, command: Command) -> str:
        desc = command.object
        found, level = self._graded_matches(desc)
        phrase = self._desc_phrase(desc)
        if found and level == 1 and command.intent == Intent.FIND:
            # Seed 002 find dialogue: point, but say that it is not sure.
            target = found[0]
            self.motion.point_at(target)
            return self._say("found_unsure", phrase=phrase, where=self._where_in_view(target))
        if found and level == 1 and len(found) == 1:
            level = 2  # the only object that fits what is known: act on it
        if not found or level < 2:
            if command.object.type and not self.store.has_concept(command.object.type):
                return self._start_learning(
                    _Learning(name=command.object.type, retry=command, language=self.language)
                )
            return self._say("not_sure", phrase=self._desc_phrase(desc, definite=False))
        target = found[0]
        where = self._where_in_view(target)
        intent = command.intent
        if intent == Intent.FIND:
            pointed = self.motion.point_at(target)
            if len(found) > 1:
                return self._say("found_several", count=len(found), phrase=phrase, where=where)
            return self._say("found_pointing" if pointed else "found", phrase=phrase, where=where)
        verb, action, done = {
            Intent.BRING: ("bring", self.motion.fetch, "fetched"),
            Intent.GRIP: ("grip", self.motion.grip, "gripped"),
            Intent.TRACK: ("track", self.motion.track, "tracking"),
            Intent.LOOK: ("look", self.motion.point_at, "looking"),
        }[intent]
        if action(target):
            self._remember_seen(target, desc)
            if intent in (Intent.BRING, Intent.GRIP):
                self.holding = (target, self._label_for(target, desc))
            return self._say(done, phrase=phrase)
        return self._say(
            "motion_failed", phrase=phrase, verb=replies.VERB_NAMES[verb][self.language]
        )

    def _label_for(self, obj: SeenObject, desc: ObjectDescription) -> str | None:
        label = desc.type or (self._recognise(obj) or (None, 0))[0]
        return label if label and label != "thing" and self.store.has_concept(label) else None

    def _remember_seen(self, obj: SeenObject, desc: ObjectDescription) -> None:
        label = desc.type or (self._recognise(obj) or (None, 0))[0]
        if label and label != "thing" and self.store.has_concept(label):
            self.store.record_object(
                label, colour=obj.colour, shape=obj.shape, speaker=self.speaker
            )
            self._recognised = {}

    def _put(self, command: Command) -> str:
        place = command.target_place or command.object.place
        if place is None:
            self._pending = {"retry": command, "missing": "place"}
            self.ask_syntax_missing()
            return self._say("ask_missing_place")
        where = self._place_words([place])
        desc = replace(command.object, place=None)
        target = None
        if desc.type or desc.colour or desc.shape:
            found, sure = self._matches(desc)
            if found and sure:
                target = found[0]
        if not self.motion.put(place, target):
            return self._say("motion_failed_plain")
        if not (desc.type or desc.colour or desc.shape) and self.holding is not None:
            # "put it on the table": what the robot holds.
            held, label = self.holding
            desc = ObjectDescription(type=label, colour=held.colour, shape=held.shape)
        self.holding = None
        if desc.type or desc.colour or desc.shape:
            self.store.set_place(
                place,
                type=desc.type,
                colour=desc.colour,
                shape=desc.shape,
                source="seen",
                speaker=self.speaker,
            )
        return self._say("put_done", where=where)

    def _ask_missing(self, command: Command) -> str:
        self._pending = {"retry": command, "missing": "object"}
        self.ask_syntax_missing()
        verb = str(command.intent.value)
        return self._say(
            "ask_missing_object",
            verb=replies.VERB_NAMES.get(verb, replies.VERB_NAMES["find"])[self.language],
        )

    def _answer_syntax_missing(self, command: Command) -> str | None:
        command = self._resolve_words(command)
        retry: Command = self._pending["retry"]
        if self._pending.get("missing") == "place":
            place = command.object.place or command.target_place
            if place is None:
                return None if command.intent not in _ANSWERISH else self._say("ask_missing_place")
            self.finish()
            return self._command(replace(retry, target_place=place))
        obj = command.object
        if obj.type is None and obj.colour is None and obj.shape is None:
            if command.unknown_words and command.intent in _ANSWERISH:
                word = command.unknown_words[0]
                self.finish()
                return self._ask_word(word, replace(retry, text="", unknown_words=[word]))
            return None
        self.finish()
        merged = replace(retry, object=replace(obj, place=obj.place or retry.object.place))
        return self._command(merged)

    # ------------------------------------------------------------------ classification

    def _classify(self, command: Command) -> str:
        target = self._in_focus(command.object)
        if target is None and (command.object.colour or command.object.shape):
            return self._say("not_sure", phrase=self._desc_phrase(command.object, definite=False))
        if target is None:
            return self._say("see_nothing")
        label = self._recognise(target)
        if label is None:
            learning = _Learning(
                obj=target, colour=target.colour, shape=target.shape, language=self.language
            )
            learning.asked.add("type")
            self._wait("learn_type", learning=learning)
            return self._say(
                "unknown_object",
                phrase=self._phrase(colour=target.colour, shape=target.shape, article=False),
            )
        self._wait("classify_confirm", pending={"obj": target, "label": label[0]})
        phrase = self._phrase(type=label[0], colour=target.colour, shape=target.shape)
        return self._say(
            "this_is" if label[1] >= 0.6 else "this_is_unsure",
            phrase=phrase,
            this=self._this(label[0]),
        )

    def _answer_classify_confirm(self, command: Command) -> str | None:
        target: SeenObject = self._pending["obj"]
        label: str = self._pending["label"]
        if command.intent == Intent.YES:
            self._learn_instance(label, target)
            self.finish()
            return self._say("glad_right")
        if command.intent == Intent.NO:
            learning = _Learning(
                obj=target, colour=target.colour, shape=target.shape, language=self.language
            )
            learning.asked.add("type")
            self.ask_learn_type()
            self._learning = learning
            return self._say("ask_type")
        if command.intent in (Intent.TEACH, Intent.ANSWER) and command.object.type:
            self.finish()
            return self._start_teaching(command)
        if command.intent in (Intent.TEACH, Intent.ANSWER) and command.unknown_words:
            self.finish()
            return self._confirm_new_name(command, " ".join(command.unknown_words))
        return None

    # ------------------------------------------------------------------ teaching (seed 002)

    def _start_teaching(self, command: Command) -> str:
        name = command.object.type
        assert name is not None
        self._wait("teach_confirm", pending={"name": name, "surface": None, "command": command})
        target = self._in_focus(command.object)
        colour = command.object.colour or (target.colour if target else None)
        return self._say(
            "confirm_name", phrase=self._phrase(type=name, colour=colour), this=self._this(name)
        )

    def _confirm_new_name(self, command: Command, surface: str) -> str:
        name = _concept_id(surface, self.language)
        pending = {"name": name, "surface": surface, "command": command}
        self.ask_teach_confirm()
        self._pending = pending
        return self._say(
            "confirm_name",
            phrase=self._phrase(type=name, colour=command.object.colour),
            this=self._this(name),
        )

    def _answer_teach_name(self, command: Command) -> str | None:
        command = self._resolve_words(command)
        if command.intent in (Intent.TEACH, Intent.ANSWER, Intent.UNKNOWN, Intent.LEARN):
            if command.object.type is not None:
                return self._start_teaching(command)
            words = _answer_words(command)
            if words:
                return self._confirm_new_name(command, " ".join(words))
            return self._say("ask_what_to_learn")
        return None

    def _answer_teach_confirm(self, command: Command) -> str | None:
        pending = dict(self._pending)
        if command.intent == Intent.YES:
            name, surface, said = pending["name"], pending["surface"], pending["command"]
            target = self._in_focus(said.object)
            colour = said.object.colour or (target.colour if target else None)
            shape = said.object.shape or (target.shape if target else None)
            is_new = not self.store.has_concept(name)
            if is_new:
                self.store.add_concept(
                    name,
                    kind="type",
                    words=[(surface or name, self.language)],
                    speaker=self.speaker,
                )
                self._teach_lexicon(surface or name, self.language, name, "type")
            phrase = self._phrase(type=name, colour=colour)
            if target is None:
                self.finish()
                return self._say("learned_object_no_view", phrase=phrase)
            self._learn_instance(name, target)
            if is_new:
                # A new kind of thing: ask what it is (category) and what it is for (seed 000).
                learning = _Learning(
                    name=name,
                    surface=surface,
                    language=self.language,
                    colour=colour,
                    shape=shape,
                    obj=None,
                    is_new=True,
                )
                learning.asked.update({"type", "colour", "shape"})
                self.finish()
                return (
                    self._say("learned_object", phrase=phrase, this=self._this(name))
                    + " "
                    + self._next_learning(learning)
                )
            self.finish()
            return self._say("learned_object", phrase=phrase, this=self._this(name))
        if command.intent == Intent.NO:
            self.ask_teach_name()
            return self._say("ask_name_again")
        if command.intent in (Intent.TEACH, Intent.ANSWER) and command.object.type:
            return self._start_teaching(command)
        return None

    def _learn_instance(self, name: str, target: SeenObject) -> None:
        self._recognised = {}
        ref = self.appearance.learn(target, name) if self.appearance is not None else None
        self.store.record_object(
            name,
            colour=target.colour,
            shape=target.shape,
            size=target.size,
            appearance_ref=ref,
            speaker=self.speaker,
        )

    # ------------------------------------------------------- learning dialogue (seed 000)

    def _start_learning(self, learning: _Learning) -> str:
        return self._next_learning(learning)

    def _next_learning(self, learning: _Learning) -> str:
        """Ask the next missing slot, or store what was learned when nothing is missing."""
        name_text = self._phrase(type=learning.name, definite=True) if learning.name else ""
        for slot in ("type", "category", "colour", "shape", "use"):
            if slot in learning.asked:
                continue
            if slot == "type" and learning.name is not None:
                continue
            if slot == "category" and not learning.is_new:
                continue
            if slot == "colour" and learning.colour is not None:
                continue
            if slot == "shape" and learning.shape is not None:
                continue
            if slot == "use" and not learning.is_new:
                continue
            learning.asked.add(slot)
            getattr(self, f"ask_learn_{slot}")()
            self._learning = learning
            key = {
                "type": "ask_type",
                "category": "ask_category",
                "colour": "ask_colour",
                "shape": "ask_shape",
                "use": "ask_use",
            }[slot]
            return self._say(key, name=name_text)
        return self._finish_learning(learning)

    def _finish_learning(self, learning: _Learning) -> str:
        assert learning.name is not None
        name = learning.name
        properties: dict[str, str] = {}
        if learning.is_new:
            for key in ("colour", "shape"):
                if getattr(learning, key):
                    properties[key] = getattr(learning, key)
        if learning.use:
            properties["used_for"] = learning.use
        surface = learning.surface or name
        self.store.add_concept(
            name,
            kind="type",
            parents=[learning.category] if learning.category else [],
            properties=properties,
            words=[(surface, learning.language)] if learning.is_new else [],
            speaker=self.speaker,
        )
        if learning.is_new:
            self._teach_lexicon(surface, learning.language, name, "type")
        if learning.category and not self.store.concept(learning.category).words:  # type: ignore[union-attr]
            self.store.add_word(
                learning.category,
                learning.language,
                learning.category,
                form="base",
                speaker=self.speaker,
            )
            self._teach_lexicon(learning.category, learning.language, learning.category, "category")
        if learning.obj is not None:
            self._learn_instance(name, learning.obj)
        details = []
        if learning.category:
            details.append(
                ("a kind of " if self.language == "en" else "نوع من ")
                + self._kind_name(learning.category)
            )
        for key in ("colour", "shape"):
            if properties.get(key):
                details.append(self._property_name(key, properties[key], name))
        if learning.use:
            details.append(self._for_use(learning.use))
        sep = ", " if self.language == "en" else "، "
        if not learning.is_new and learning.obj is not None:
            # A known kind seen in a new object: "this is a ball", not "now I know the ball".
            reply = self._say(
                "learned_object",
                phrase=self._phrase(type=name, colour=learning.obj.colour),
                this=self._this(name),
            )
        else:
            reply = self._say(
                "learned_concept",
                name=self._phrase(type=name, definite=True),
                details=(": " + sep.join(details)) if details else "",
            )
        self.finish()
        if learning.retry is not None:
            reply += " " + self._command(self._reparse(learning.retry))
        return reply

    def _learning_answer(self, command: Command) -> tuple[_Learning, Command] | None:
        learning = self._learning
        if learning is None:
            return None
        return learning, self._resolve_words(command)

    def _answer_learn_type(self, command: Command) -> str | None:
        got = self._learning_answer(command)
        if got is None:
            return None
        learning, command = got
        if command.intent == Intent.NO:
            self.finish()
            return self._say("learning_given_up")
        if command.intent not in _ANSWERISH and command.intent != Intent.WHAT:
            return None
        name = command.object.type
        if name is not None:
            learning.name, learning.is_new = name, not self.store.has_concept(name)
            if not learning.is_new:
                learning.asked.update({"category", "use"})
        else:
            words = _answer_words(command)
            if not words:
                return self._say("ask_type")
            learning.surface = " ".join(words)
            learning.name = _concept_id(learning.surface, self.language)
            learning.is_new = not self.store.has_concept(learning.name)
        if command.object.colour:
            learning.colour = command.object.colour
        return self._next_learning(learning)

    def _answer_learn_category(self, command: Command) -> str | None:
        got = self._learning_answer(command)
        if got is None:
            return None
        learning, command = got
        if command.intent not in _ANSWERISH:
            return None
        if command.intent != Intent.NO:
            category = command.object.type
            if category is None:
                words = _answer_words(command)
                if words:
                    category = _concept_id(" ".join(words), self.language)
            if category is not None and category != learning.name:
                learning.category = category
        return self._next_learning(learning)

    def _answer_learn_slot(self, command: Command, slot: str) -> str | None:
        """An answer to "what colour / shape is it?": fill that slot if it was said."""
        got = self._learning_answer(command)
        if got is None:
            return None
        learning, command = got
        if command.intent not in _ANSWERISH:
            return None
        setattr(learning, slot, getattr(command.object, slot) or getattr(learning, slot))
        return self._next_learning(learning)

    def _answer_learn_colour(self, command: Command) -> str | None:
        return self._answer_learn_slot(command, "colour")

    def _answer_learn_shape(self, command: Command) -> str | None:
        return self._answer_learn_slot(command, "shape")

    def _answer_learn_use(self, command: Command) -> str | None:
        got = self._learning_answer(command)
        if got is None:
            return None
        learning, command = got
        if command.intent not in (*_ANSWERISH, Intent.GRIP, Intent.PUT, Intent.LOOK):
            return None
        if command.intent != Intent.NO:
            learning.use = getattr(command.object, "function", None) or self._function_in(command)
        return self._next_learning(learning)

    def _function_in(self, command: Command) -> str | None:
        """The function concept an answer names ("for playing" -> playing), or its words."""
        functions = set(self.store.concepts(kind="function"))
        tokens = command.text.replace("؟", " ").replace("?", " ").replace(".", " ").split()
        for token in tokens:
            if self.lexicon is not None and hasattr(self.lexicon, "lookup"):
                try:
                    for sense in self.lexicon.lookup(token, command.language):
                        if sense.concept in functions:
                            return sense.concept
                except ValueError:
                    pass
            concept = self.store.concept_for_word(token, command.language)
            if concept in functions:
                return concept
        words = [t for t in tokens if t.casefold() not in _NEGATIVE_WORDS]
        text = command.answer or " ".join(words[-3:])
        return text.strip() or None

    # ------------------------------------------------------------------ new words

    def _ask_word(self, word: str, command: Command) -> str:
        self.ask_word_meaning()
        self._pending = {"word": word, "language": command.language, "retry": command}
        return self._say("ask_word_meaning", word=word)

    def _answer_word_meaning(self, command: Command) -> str | None:
        command = self._resolve_words(command)
        word: str = self._pending["word"]
        language: str = self._pending["language"]
        retry: Command = self._pending["retry"]
        if command.intent not in _ANSWERISH:
            return None
        obj = command.object
        meaning = obj.type or obj.colour or obj.shape or obj.place or obj.size
        if meaning is not None and not self.store.has_concept(meaning):
            meaning = None  # a slot naming nothing the robot knows: learn it as new below
        if meaning is not None and command.intent != Intent.NO:
            self.store.add_word(word, language, meaning, speaker=self.speaker)
            self._teach_lexicon(word, language, meaning, self.store.kind_of(meaning) or "type")
            self.finish()
            reply = self._say("learned_word", word=word, meaning=self._concept_name(meaning))
            if retry.text or retry.unknown_words:
                fixed = self._reparse(retry)
                if word in fixed.unknown_words:  # the parser did not pick the new word up
                    fixed = self._resolve_words(fixed)
                if fixed.intent != Intent.UNKNOWN or fixed.object.type:
                    reply += " " + self._command(fixed)
            return reply
        # Not a known word: it names something new; learn it (seed 000: type, colour, shape, use).
        self.finish()
        learning = _Learning(
            name=_concept_id(word, language),
            surface=word,
            language=language,
            retry=retry if retry.text else None,
            is_new=True,
            colour=retry.object.colour,
            shape=retry.object.shape,
        )
        learning.asked.add("type")
        if command.intent != Intent.NO and command.unknown_words:
            # "it is an animal": the unknown word names its kind.
            learning.category = _concept_id(" ".join(command.unknown_words[-1:]), language)
            learning.asked.add("category")
        elif command.intent != Intent.NO and getattr(command.object, "category", None):
            learning.category = command.object.category
            learning.asked.add("category")
        return self._next_learning(learning)

    # ------------------------------------------------------------------ where / places

    def _place_words(self, chain: list[str] | tuple[str, ...]) -> str:
        levels = {name: level for name, level, _parent in self.store.places()}
        parts = []
        for place in chain:
            level = levels.get(place, "spot")
            name = self._concept_name(place)
            if self.language == "ar" and " " not in name and not name.startswith("ال"):
                name = "ال" + name
            parts.append(replies.PLACE_PREPOSITIONS[level][self.language].format(name=name))
        return " ".join(parts)

    def _where(self, command: Command) -> str:
        desc = command.object
        answer = self.store.where_is(type=desc.type, colour=desc.colour, shape=desc.shape)
        phrase = self._desc_phrase(desc)
        if answer is None:
            self._wait("where_place", pending={"desc": desc, "asked_again": False})
            return self._say("ask_where", phrase=phrase, it=self._it(desc.type or desc.shape))
        how = replies.HOW_KNOWN.get(answer.source or "", {}).get(self.language, "")
        return self._say("is_at", phrase=phrase, where=self._place_words(answer.chain), how=how)

    def _answer_where_place(self, command: Command) -> str | None:
        command = self._resolve_words(command)
        desc: ObjectDescription = self._pending["desc"]
        place = command.object.place or command.target_place
        container = self._safe_container(
            place,
            command.target_place if command.object.place and command.target_place else None,
        )
        if place is None:
            if command.intent not in _ANSWERISH:
                return None
            if command.intent == Intent.NO:
                self.finish()
                return self._say("nothing_to_cancel")
            words = command.unknown_words
            if words:
                # A place the robot has no word for: learn it as a new place.
                surface = " ".join(words)
                place = _concept_id(surface, command.language)
                self.store.add_concept(
                    place,
                    kind="place",
                    parents=["place"],
                    words=[(surface, command.language)],
                    speaker=self.speaker,
                )
                self.store.add_place(place, speaker=self.speaker)
                self._teach_lexicon(surface, command.language, place, "place")
            elif not self._pending.get("asked_again"):
                self._pending["asked_again"] = True
                return self._say("ask_place_again")
            else:
                self.finish()
                return self._say("learning_given_up")
        self.store.set_place(
            place,
            type=desc.type,
            colour=desc.colour,
            shape=desc.shape,
            container=container,
            source="told",
            speaker=self.speaker,
        )
        self.finish()
        chain = self.store.place_chain(place)
        return self._say(
            "place_learned", phrase=self._desc_phrase(desc), where=self._place_words(chain)
        )

    def _safe_container(self, place: str, container: str | None) -> str | None:
        """The containing place, unless it would make the hierarchy circular (dropped)."""
        if container is None or container == place or place in self.store.place_chain(container):
            return None
        return container

    def _contents(self, place: str) -> str:
        """What the robot remembers at a place and the places inside it."""
        where = self._place_words([place])
        objects = self.store.objects_at(place)
        if not objects:
            return self._say("contents_none", where=where)
        items = []
        for info in objects[:8]:
            phrase = self._phrase(
                type=None if info.type == "thing" else info.type,
                colour=info.colour,
                shape=info.shape,
            )
            if info.place and info.place != place:
                phrase += " " + self._place_words([info.place])
            items.append(phrase)
        return self._say("contents", where=where, items=replies.join_items(items, self.language))

    def _tell_place(self, command: Command) -> str:
        desc = command.object
        place = desc.place or command.target_place
        if place is None or (desc.type is None and desc.colour is None and desc.shape is None):
            return self._say("not_understood")
        if desc.type is not None and self.store.kind_of(desc.type) == "place":
            # "the table is in the kitchen": the place hierarchy, not an object.
            inner = (
                self._place_words([desc.type]).split(" ", 1)[-1]
                if self.language == "en"
                else self._concept_name(desc.type)
            )
            if desc.type == place or desc.type in self.store.place_chain(place):
                chain = self.store.place_chain(place)
                outer = self._phrase(type=place, definite=True)
                if len(chain) > 1:
                    fact = f"{outer} {'is ' if self.language == 'en' else ''}"
                    fact += self._place_words(chain[1:])
                else:
                    fact = replies.TEMPLATES["place_in_itself"][self.language]
                return self._say("place_conflict", fact=fact)
            self.store.add_place(desc.type, parent=place, speaker=self.speaker)
            return self._say(
                "place_learned",
                phrase=inner,
                where=self._place_words(self.store.place_chain(place)),
            )
        container = self._safe_container(
            place, command.target_place if desc.place and command.target_place else None
        )
        self.store.set_place(
            place,
            type=desc.type,
            colour=desc.colour,
            shape=desc.shape,
            container=container,
            source="told",
            speaker=self.speaker,
        )
        return self._say(
            "place_learned",
            phrase=self._desc_phrase(replace(desc, place=None)),
            where=self._place_words(self.store.place_chain(place)),
        )

    # ------------------------------------------------------------------ colour questions

    def _what_colour(self, command: Command) -> str:
        desc = command.object
        if desc.is_empty():
            target = self._in_focus()
            if target is None:
                return self._say("see_nothing")
            if target.colour is None:
                return self._say("colour_unknown", name=self._seen_phrase(target, definite=True))
            return self._say(
                "colour_is",
                phrase=self._seen_phrase(target, definite=True),
                colour=self._concept_name(target.colour),
            )
        found, sure = self._matches(desc)
        phrase = self._desc_phrase(desc)
        if found and sure and found[0].colour:
            return self._say("colour_is", phrase=phrase, colour=self._concept_name(found[0].colour))
        remembered = [o for o in self.store.objects(type=desc.type, shape=desc.shape) if o.colour]
        if remembered:
            return self._say(
                "colour_is", phrase=phrase, colour=self._concept_name(remembered[0].colour)
            )  # type: ignore[arg-type]
        if desc.type is not None:
            colours = self.store.properties(desc.type).get("colour")
            if colours:
                return self._say(
                    "colour_usually", name=phrase, colour=self._concept_name(colours[0])
                )
            if not self.store.has_concept(desc.type):
                return self._start_learning(
                    _Learning(name=desc.type, language=self.language, retry=command)
                )
        return self._say("colour_unknown", name=phrase)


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


def _is_dont_know(command: Command) -> bool:
    """ "I don't know" / لا أعرف as an answer: the same as "no" to a question."""
    if command.intent == Intent.NO:
        return True
    text = " ".join(command.text.casefold().replace("’", "'").split())
    return any(phrase in text for phrase in _DONT_KNOW)


_INTRODUCTION = re.compile(
    r"^\s*(my name is|my name's|i am|i'm|call me|اسمي|أنا|انا)\s", re.IGNORECASE
)


def _introduced_name(command: Command) -> str | None:
    """The speaker's name in "my name is Sara" / اسمي سارة (parsed as an answer)."""
    if command.intent != Intent.ANSWER or not command.answer:
        return None
    if not _INTRODUCTION.match(command.text):
        return None
    name = command.answer.strip()
    return name[:100] if name else None


def _only_place(obj: ObjectDescription) -> bool:
    """True when a description names a place and nothing else ("the kitchen")."""
    return obj.place is not None and obj.type is None and obj.colour is None and (obj.shape is None)


def _answer_words(command: Command) -> list[str]:
    """The words of an answer that may name something new (none for yes / no)."""
    if command.intent in (Intent.YES, Intent.NO):
        return []
    return list(command.unknown_words) or ([command.answer] if command.answer else [])


def _has_letters(text: str) -> bool:
    return any(ch.isalpha() for ch in text)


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


def _concept_id(surface: str, language: str) -> str:
    """A concept id for a new name: English lower-case words joined by '_', Arabic
    without the article ال (the lexicon strips it from what people type)."""
    words = surface.strip().split()
    if language == "en":
        return "_".join(w.casefold() for w in words)[:200]
    return " ".join(_strip_article(w) for w in words)[:200]


def _strip_article(word: str) -> str:
    return word[2:] if word.startswith("ال") and len(word) > 4 else word
