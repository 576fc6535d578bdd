"""The robot's ears and voice in the conversation (seed 002: PocketSphinx in, speech out).

:class:`VoiceChannel` turns an utterance of audio into a text turn of the
same conversation: it decodes with a JSGF grammar generated from the
lexicon (learned words included) and from what the dialogue is waiting for
(an answer to the pending question may be a bare name, "yes", a colour ...),
and rebuilds that grammar whenever the words or the question change.
Speech outside the grammar, or decoded with low confidence, is rejected: the
robot says it did not catch that and acts on nothing. A grammar maps any
sentence onto its nearest command, so an accepted hypothesis also needs a
second opinion: the open-vocabulary decoder (any English word) must have heard
much the same (:mod:`teachbot.speech.reject`).

A new name cannot be recognised before it is in a grammar, so when the robot
waits for a name and the speech is rejected it asks the person to type it
(:meth:`VoiceConversation.respond_to` reads the typed line when given a way to);
once typed and learned, the word is in every later grammar.

Only English is decoded: no Arabic acoustic model ships with PocketSphinx.
Arabic is spoken (espeak-ng / MBROLA) and typed.
"""

from __future__ import annotations

import warnings
from collections import defaultdict
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, replace

from teachbot.speech.asr import COMMAND_TEMPLATES, DecoderParams, GrammarRecogniser, Recognition
from teachbot.speech.reject import CheckedRecognition, RejectParams, SecondOpinion
from teachbot.speech.tts import Audio

# Grammar slots (the names speech.asr's templates use) -> the lexicon kinds filling them.
LEXICON_SLOTS: Mapping[str, tuple[str, ...]] = {
    "verb": ("verb",),
    "colour": ("colour",),
    "thing": ("type", "shape"),
    "shape": ("shape",),
    "place": ("place",),
    "size": ("size",),
    "answer": ("answer",),
}

#: Commands and questions beyond speech.asr's: the ones a person says most to
#: this robot (issue 15 found "what is this", "describe the scene", "stop" and
#: "track the red cube" rejected by the old grammar).
CONVERSATION_TEMPLATES: tuple[str, ...] = (
    *COMMAND_TEMPLATES,
    "(what | which) (object | thing) is (this | that)",
    "what is (this | that) [<colour>] [<thing>]",
    "(describe the (scene | table) | describe what you see | what do you see)",
    "(stop | cancel | never mind)",
    "track the [<colour>] <thing>",
    "put the [<colour>] <thing> (on | in) the <place>",
    "(turn | go) (left | right)",
    "(go | move) (forward | back | backward)",
    "the [<colour>] <thing> is (in | on) the <place>",
)

#: One-word commands are easily swallowed by longer paths through noise.
SHORT_COMMANDS = ("(stop | cancel | never mind)", "<answer>")
SHORT_COMMAND_WEIGHT = 5.0
ANSWER_WEIGHT = 20.0

#: What may answer each kind of pending question, by a word in the state name
#: (the dialogue's waiting states are named like ``teach_name``, ``learn_colour``).
ANSWER_TEMPLATES: Mapping[str, tuple[str, ...]] = {
    "confirm": ("(yes | no | right | wrong)", "no (it is | it's) a [<colour>] <thing>",
                "no [<colour>] <thing>"),
    "name": ("[<colour>] <thing>", "(it is | it's | this is) a [<colour>] <thing>"),
    "type": ("[<colour>] <thing>", "(it is | it's) a [<colour>] <thing>"),
    "meaning": ("[<colour>] <thing>", "(it is | it's) a [<colour>] <thing>"),
    "category": ("[a | an] <thing>", "(it is | it's) a <thing>"),
    "colour": ("<colour>", "(it is | it's) <colour>"),
    "shape": ("<shape>", "(it is | it's) a <shape>"),
    "place": ("[(in | on) the] <place>", "(it is | it's) (in | on) the <place>"),
    "missing": ("[the] [<colour>] <thing>", "[(in | on) the] <place>"),
    # "did you mean ...?" and "I see a ... instead: shall I?" are answered yes or no
    "mean": ("(yes | no | right | wrong)",),
    "other": ("(yes | no | right | wrong)",),
}

#: States whose answer is a name the grammar may not contain yet.
NAME_STATES = ("name", "type", "meaning")


#: Verb concepts that take no object: they have their own template ("stop", "cancel").
NO_OBJECT_VERBS = frozenset({"stop", "cancel"})


def _inflected(form: str, same_concept: Iterable[str]) -> bool:
    """Whether ``form`` is another form's -s / -es / -ing ("looks", "describing")."""
    return any(form in (b + "s", b + "es", b + "ing", b[:-1] + "ing")
               for b in same_concept if b != form)


def _shape_adjective(form: str) -> bool:
    """A shape word that is no noun ("round", "circular", "cubic"): not a thing to name."""
    return form == "round" or form.endswith(("al", "ar", "ic"))


def slot_words(forms: Iterable[tuple[str, str, str]]) -> dict[str, list[str]]:
    """``(form, concept, kind)`` triples (``Lexicon.forms("en")``) to word lists per slot.

    The grammar holds only what a person says as a command: a verb's base form
    (not "looks" / "looking", which the parser reads the same), no "stop" /
    "cancel" verbs before an object, and shape adjectives ("round",
    "cylindrical") not as things. Each word left out is one path less that
    speech outside the grammar could be forced onto (docs/evaluation/speech.md).
    """
    triples = list(forms)
    verbs: dict[str, set[str]] = defaultdict(set)
    for form, concept, kind in triples:
        if kind == "verb":
            verbs[concept].add(form)
    by_kind: dict[str, list[str]] = defaultdict(list)
    for form, concept, kind in triples:
        if kind == "verb" and (concept in NO_OBJECT_VERBS or _inflected(form, verbs[concept])):
            continue
        by_kind[kind].append(form)
    return {slot: [f for k in kinds for f in by_kind[k]
                   if not (slot == "thing" and k == "shape" and _shape_adjective(f))]
            for slot, kinds in LEXICON_SLOTS.items()}


def templates_for(state: str) -> tuple[str, ...]:
    """The grammar templates while the dialogue is in ``state``.

    Every state accepts whole commands (a new command interrupts a question);
    a waiting state adds the short answers its question expects.
    """
    extra: list[str] = []
    for key, answers in ANSWER_TEMPLATES.items():
        if key in state.split("_"):
            extra += answers
    return (*CONVERSATION_TEMPLATES, *extra)


@dataclass(frozen=True)
class Heard:
    """One utterance as the voice channel understood it.

    ``text`` is what goes into the conversation (None when rejected);
    ``reply`` is what the robot says instead when rejected; ``check`` is the
    open decoder's second opinion (None when it was not asked).
    """

    recognition: Recognition
    text: str | None
    reply: str | None
    grammar_state: str
    check: CheckedRecognition | None = None

    @property
    def asks_to_type(self) -> bool:
        """Whether the robot asked for the word to be typed (a name it cannot hear yet)."""
        return self.text is None and any(k in self.grammar_state.split("_") for k in NAME_STATES)


class VoiceChannel:
    """Decode utterances against a grammar that follows the conversation.

    Parameters
    ----------
    forms : callable
        Returns the English ``(form, concept, kind)`` triples now known
        (``lambda: lexicon.forms("en")``): called every turn, so learned words
        reach the grammar.
    state : callable
        Returns the dialogue's state name now (``lambda: controller.state``).
    min_confidence : float
        Lattice posterior below which a decode is rejected.
    recogniser_factory : callable, optional
        ``(words, templates) -> GrammarRecogniser``; injectable for tests.
    reject : RejectParams, optional
        The open decoder's second opinion (default on; ``RejectParams(enabled=False)``
        keeps only the grammar's own rejection).
    decoder : DecoderParams, optional
        The grammar decoder's PocketSphinx settings (default ``DecoderParams()``).
    """

    def __init__(
        self,
        forms: Callable[[], Sequence[tuple[str, str, str]]],
        state: Callable[[], str],
        *,
        min_confidence: float = 0.0,
        recogniser_factory: Callable[..., GrammarRecogniser] | None = None,
        reject: RejectParams | None = None,
        decoder: DecoderParams | None = None,
    ) -> None:
        self._forms = forms
        self._state = state
        self.min_confidence = float(min_confidence)
        self.reject = reject or RejectParams()
        self.decoder = decoder or DecoderParams()
        # one for every grammar: the open decoders' model never changes (built on first use)
        self._opinion = SecondOpinion(params=self.reject)
        self._factory = recogniser_factory or self._build
        self._key: tuple | None = None
        self._recogniser: GrammarRecogniser | None = None
        self.rebuilds = 0

    def _build(self, words: Mapping[str, Sequence[str]], templates: Sequence[str]
               ) -> GrammarRecogniser:
        # While a question is pending its short answers are likelier than a command.
        weights = {t: ANSWER_WEIGHT for t in templates if t not in CONVERSATION_TEMPLATES}
        weights.update({t: SHORT_COMMAND_WEIGHT for t in SHORT_COMMANDS})
        with warnings.catch_warnings():  # forms missing from the CMU dictionary are dropped
            warnings.simplefilter("ignore", UserWarning)
            return GrammarRecogniser.from_words(words, templates=templates, weights=weights,
                                                min_confidence=self.min_confidence,
                                                params=self.decoder)

    def recogniser(self) -> GrammarRecogniser:
        """The recogniser for the words and state now (rebuilt only when they changed)."""
        forms = list(self._forms())
        state = self._state() or "idle"
        words = slot_words(forms)
        templates = templates_for(state)
        key = (tuple(sorted((s, tuple(sorted(set(w)))) for s, w in words.items())), templates)
        if key != self._key or self._recogniser is None:
            self._recogniser = self._factory(words, templates)
            self._key = key
            self.rebuilds += 1
        return self._recogniser

    def hear(self, audio: Audio) -> Heard:
        """Decode one utterance; rejected speech gives a reply, not a turn."""
        state = self._state() or "idle"
        grammar = self.recogniser()
        result = grammar.recognise(audio)
        check = None
        if not result.rejected and result.text and self.reject.enabled:
            check = self._opinion.check(audio, result)
            if check.rejected:
                result = replace(result, rejected=True)
        if not result.rejected and result.text:
            return Heard(result, result.text, None, state, check)
        if any(key in state.split("_") for key in NAME_STATES):
            reply = ("I did not catch that name. A new word is not in what I can hear yet: "
                     "please type it, and from then on I will hear it.")
        else:
            reply = "Sorry, I did not catch that. Please say it again."
        return Heard(result, None, reply, state, check)


@dataclass
class VoiceTurn:
    """One spoken exchange: what was heard, the turn it made (None when rejected), the reply.

    ``typed`` is the line the person typed when the robot asked for a name it
    cannot hear yet; ``turn`` and ``reply`` are then the typed line's.
    """

    heard: Heard
    turn: object | None
    reply: str
    typed: str | None = None


class VoiceConversation:
    """A conversation with a controller by voice: hear, respond, speak.

    Parameters
    ----------
    controller
        Anything with ``respond(text) -> Turn`` (``turn.reply``), ``state`` and
        ``dialogue.lexicon`` (:class:`teachbot.agent.controller.Controller`).
    speaker : SpeechQueue, optional
        Where replies are spoken; None keeps them as text only.
    language : str
        The language replies to rejected speech are spoken in.
    reject : RejectParams, optional
        The open decoder's second opinion on accepted speech (default on).
    """

    def __init__(self, controller: object, *, speaker: object | None = None,
                 min_confidence: float = 0.0, language: str = "en",
                 reject: RejectParams | None = None) -> None:
        self.controller = controller
        self.speaker = speaker
        self.language = language
        lexicon = controller.dialogue.lexicon  # type: ignore[attr-defined]
        self.ears = VoiceChannel(lambda: lexicon.forms("en"),
                                 lambda: str(controller.state),  # type: ignore[attr-defined]
                                 min_confidence=min_confidence, reject=reject)

    def speak(self, text: str, language: str | None = None) -> None:
        """Hand ``text`` to the speaker (when there is one); never blocks."""
        if self.speaker is not None and text:
            self.speaker.say(text, language or self.language)  # type: ignore[attr-defined]

    def respond_to(self, audio: Audio, *,
                   typed: Callable[[str], str | None] | None = None) -> VoiceTurn:
        """Hear one utterance and answer it.

        Parameters
        ----------
        audio : Audio
            One utterance.
        typed : callable, optional
            ``prompt -> line or None``: how to read a typed line (the chat's
            keyboard). When the robot asks for a name it cannot hear yet, the
            typed line is the answer; None or an empty line leaves the question open.
        """
        heard = self.ears.hear(audio)
        if heard.text is None:
            reply = heard.reply or ""
            self.speak(reply)
            line = typed(reply) if typed is not None and heard.asks_to_type else None
            if line and line.strip():
                turn = self.respond_to_text(line.strip())
                return VoiceTurn(heard, turn, str(getattr(turn, "reply", "")), line.strip())
            return VoiceTurn(heard, None, reply)
        turn = self.controller.respond(heard.text)  # type: ignore[attr-defined]
        reply = str(getattr(turn, "reply", ""))
        self.speak(reply, getattr(turn, "language", None))
        return VoiceTurn(heard, turn, reply)

    def respond_to_text(self, text: str) -> object:
        """A typed turn in the same conversation (a name the ears could not catch)."""
        turn = self.controller.respond(text)  # type: ignore[attr-defined]
        self.speak(str(getattr(turn, "reply", "")), getattr(turn, "language", None))
        return turn


def lexicon_words(lexicon: object | None = None, *, language: str = "en") -> dict[str, list[str]]:
    """The lexicon's surface forms as plain word lists per grammar slot."""
    from teachbot.language import Lexicon

    return slot_words((lexicon or Lexicon()).forms(language))  # type: ignore[attr-defined]


def lexicon_recogniser(*, min_confidence: float | None = None) -> GrammarRecogniser:
    """A recogniser for the command grammar over the seed lexicon's English forms."""
    options = {} if min_confidence is None else {"min_confidence": min_confidence}
    with warnings.catch_warnings():
        # the lexicon holds a few forms the CMU dictionary lacks; dropping them is expected
        warnings.simplefilter("ignore", UserWarning)
        return GrammarRecogniser.from_words(lexicon_words(), **options)
