"""``teachbot evaluate speech``: espeak-ng en-us -> PocketSphinx grammar round trip.

Each command is synthesised, decoded with the lexicon grammar and scored by
word accuracy (1 - word edit distance / words said), sentence accuracy and
meaning accuracy (the parser's intent and slots of what was heard equal those
of what was said). Out-of-grammar sentences measure the rejection rate.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

from teachbot.config import Settings
from teachbot.evaluation.progress import Progress, tracked

if TYPE_CHECKING:  # the speech parts load numpy and scipy: only when a set is run
    from teachbot.speech.asr import DecoderParams
    from teachbot.speech.reject import RejectParams

# evaluate_speech measures and returns a report; teachbot.interfaces.evaluate.speech
# parses the options and prints (issue 11 §1).

COMMANDS = (
    "find the red ball",
    "bring the blue cube",
    "where is the green box",
    "pick up the yellow cup",
    "show me the small orange apple",
    "fetch the black bottle",
    "grab the white mug",
    "where is the purple book",
    "look at the kitchen",
    "give me the pink toy car",
    "what colour is the ball",
    "yes",
    "no",
    "bring the big blue box",
    "this is a green apple",
    "find the banana",
    "take the cup from the shelf",
    "where is the cyan cylinder",
    "hold the red pen",
    "find the yellow triangle",
)
# Written after the voice comparison on COMMANDS, scored once per voice.
HELDOUT_COMMANDS = (
    "find the green cup",
    "bring the red apple",
    "where is the white ball",
    "grab the blue bottle",
    "show me the big yellow box",
    "fetch the orange book",
    "where is the black car",
    "pick up the small green cube",
    "give me the purple pen",
    "take the red mug from the table",
)
OUT_OF_GRAMMAR = (
    "the weather is nice today",
    "i like to eat pizza",
    "tell me a joke",
    "how old are you",
    "turn on the radio",
    "my name is john",
    "it is raining outside",
    "open the window please",
    "play some music",
    "good morning everybody",
)


def word_errors(said: str, heard: str) -> int:
    """Word-level Levenshtein distance."""
    a, b = said.split(), heard.split()
    row = list(range(len(b) + 1))
    for i, wa in enumerate(a, 1):
        prev, row[0] = row[0], i
        for j, wb in enumerate(b, 1):
            prev, row[j] = row[j], min(row[j] + 1, row[j - 1] + 1, prev + (wa != wb))
    return row[-1]


SWEEP = (0.0, 0.01, 0.02, 0.05, 0.1, 0.2)


def threshold_sweep(rows: list[dict], thresholds=SWEEP) -> list[dict]:
    """Rejection rates and accepted meaning accuracy if ``min_confidence`` were each threshold.

    ``rows`` were decoded at ``min_confidence=0`` (only incomplete paths rejected).
    """
    out = []
    for t in thresholds:
        ins = [r for r in rows if r["in_grammar"]]
        outs = [r for r in rows if not r["in_grammar"]]
        kept = [r for r in ins if not (r["rejected"] or r["confidence"] < t)]
        out.append(
            {
                "min_confidence": t,
                "in_grammar_rejected": 1 - len(kept) / max(len(ins), 1),
                "out_of_grammar_rejected": sum(r["rejected"] or r["confidence"] < t for r in outs)
                / max(len(outs), 1),
                "accepted_meaning_accuracy": sum(r["meaning_ok"] for r in kept) / max(len(kept), 1),
            }
        )
    return out


def _meaning(text: str) -> tuple:
    from teachbot.language import parse
    from teachbot.language.evaluate import command_slots

    command = parse(text, language="en")
    return (command.intent.value, tuple(sorted(command_slots(command).items())))


#: Sentences outside the grammar (everyday talk near a robot), for rejection.
OUT_OF_GRAMMAR_50 = (
    "the weather is nice today", "i like to eat pizza", "tell me a joke", "how old are you",
    "turn on the radio", "my name is john", "it is raining outside", "open the window please",
    "play some music", "good morning everybody", "what time is it", "i am going to work now",
    "call my mother", "set an alarm for seven", "how are you doing today", "the bus is late again",
    "we need more milk", "did you sleep well", "this movie is boring", "let us go for a walk",
    "my phone battery is low", "can you sing a song", "who won the game last night",
    "i forgot my password", "it smells like coffee in here", "the dog wants to go out",
    "please be quiet for a minute", "what is the capital of france", "i love this song",
    "send an email to my boss", "the children are sleeping", "how much does it cost",
    "remind me tomorrow morning", "the train leaves at noon", "my head hurts a little",
    "where did you buy that jacket", "we are having pasta for dinner", "it was a long day",
    "thank you very much for your help", "see you later alligator", "i think it will snow",
    "the meeting starts in ten minutes", "turn up the volume", "my sister lives in london",
    "i have to water the plants", "the shop closes at six", "happy birthday to you",
    "let me think about it", "nobody knows the answer", "the coffee is too hot",
)


#: 50 more sentences outside the grammar, written on 2026-12-25 after every threshold
#: was chosen on :data:`OUT_OF_GRAMMAR_50`: the outside speech of ``grammar-heldout3``,
#: so that its rejection rate is held out too (the earlier splits share the first 50).
OUT_OF_GRAMMAR_HELDOUT_50 = (
    "the kettle has just boiled", "could you lend me a pen", "our flight was cancelled",
    "i need a new pair of shoes", "the garden looks lovely in spring", "who is coming to dinner",
    "my keys must be somewhere", "the baby is crying again", "we ran out of bread",
    "did anyone feed the cat", "the printer is jammed", "i will call you back later",
    "the soup needs more salt", "my brother plays the guitar", "the car will not start",
    "it is too cold to swim", "have you seen my glasses", "the library opens at nine",
    "she painted the kitchen yellow", "i am learning to cook", "the neighbours are very noisy",
    "let us watch a film tonight", "the river is flooding", "my back is a bit sore",
    "we should plant some tomatoes", "the match was a draw", "i lost my umbrella on the bus",
    "the lights keep flickering", "he speaks three languages", "the cake is in the oven",
    "tomorrow is a holiday", "my grandmother is ninety", "the tickets were sold out",
    "i prefer tea to coffee", "the road is closed for repairs", "we met at university",
    "this jacket is too small", "the doctor will see you now", "my computer is very slow",
    "the birds are singing outside", "i have a dentist appointment", "the fridge is empty",
    "she is running a marathon", "we painted the fence last summer", "the queue is very long",
    "my favourite season is autumn", "the taxi is waiting downstairs", "i can hear thunder",
    "the paint is still wet", "they moved to a bigger house",
)
#: The outside sentences of each grammar split.
GRAMMAR_OUTSIDE = {"dev": OUT_OF_GRAMMAR_50, "heldout": OUT_OF_GRAMMAR_50,
                   "heldout2": OUT_OF_GRAMMAR_50, "heldout3": OUT_OF_GRAMMAR_HELDOUT_50}

#: Voices and speeds of the large round trip (issue 15: >= 4 voices and speeds).
ROUND_TRIP_VOICES = (("en-us", None), ("en-us", 140), ("en-us+klatt3", None), ("mb-us1", None))
#: Seeds of the sampled command sets: tune on "dev", report a held-out set untouched.
#: "heldout" (seed 2) was scored twice by 2026-12-24 and is no longer untouched;
#: "heldout2" (seed 3) was added then and scored once, after tuning on dev, on 2026-12-25;
#: "heldout3" (seed 4) was added after that, for the settings tuned on dev later that day.
GRAMMAR_SEEDS = {"dev": 1, "heldout": 2, "heldout2": 3, "heldout3": 4}
#: ``--set`` name of each grammar split.
GRAMMAR_SETS = {"grammar": "dev", "grammar-heldout": "heldout", "grammar-heldout2": "heldout2",
                "grammar-heldout3": "heldout3"}


def conversation_recogniser(decoder=None):
    """The recogniser the chat's voice channel uses in its idle state
    (``decoder``: its :class:`~teachbot.speech.asr.DecoderParams`, default the chat's)."""
    from teachbot.agent.voice import VoiceChannel
    from teachbot.language import Lexicon

    lexicon = Lexicon()
    return VoiceChannel(lambda: lexicon.forms("en"), lambda: "idle", decoder=decoder).recogniser()


def grammar_commands(n: int = 200, split: str = "dev", recogniser=None) -> list[str]:
    """``n`` commands sampled from the conversation grammar (seeded by ``split``),
    with only words the recogniser's dictionary knows."""
    from teachbot.agent.voice import CONVERSATION_TEMPLATES, slot_words
    from teachbot.language import Lexicon
    from teachbot.speech.sampling import sample_commands

    recogniser = recogniser or conversation_recogniser()
    words = {slot: recogniser.known_phrases(forms) if forms else []
             for slot, forms in slot_words(Lexicon().forms("en")).items()}
    return sample_commands(words, CONVERSATION_TEMPLATES, n, GRAMMAR_SEEDS[split])


#: check_score thresholds swept for the open decoder's second opinion (chosen on dev: 0.25).
CHECK_SWEEP = (-1.0, 0.0, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.5, 0.6)


def check_sweep(rows: list[dict], thresholds=CHECK_SWEEP) -> list[dict]:
    """Accepted-wrong vs rejected-right if the second opinion's ``min_score`` were each value.

    ``rows`` carry ``check_score`` for every hypothesis the grammar accepted.
    """
    ins = [r for r in rows if r["in_grammar"]]
    outs = [r for r in rows if not r["in_grammar"]]

    def kept(r: dict, t: float) -> bool:
        return not r["rejected"] and r.get("check_score", 1.0) >= t

    return [{
        "min_score": t,
        "in_grammar_rejected": sum(not kept(r, t) for r in ins) / max(len(ins), 1),
        "accepted_wrong": sum(kept(r, t) and not r["meaning_ok"] for r in ins) / max(len(ins), 1),
        "meaning_accuracy": sum(kept(r, t) and r["meaning_ok"] for r in ins) / max(len(ins), 1),
        "out_of_grammar_rejected": sum(not kept(r, t) for r in outs) / max(len(outs), 1),
    } for t in thresholds]


def round_trip(
    commands=COMMANDS, out_of_grammar=OUT_OF_GRAMMAR, *, voice=None, rate=None,
    progress: Progress | None = None, recogniser=None, checker=None,
) -> dict:
    """Round-trip figures of one voice; see the module docstring.

    ``progress(stage, done, total)`` is told the stage ``"speech"`` per utterance.

    ``checker`` (a :class:`teachbot.speech.reject.CheckedRecogniser` around
    ``recogniser``) adds the open decoder's second opinion to every accepted
    hypothesis; the figures then include :func:`check_sweep`.
    """
    from teachbot.agent.voice import lexicon_recogniser
    from teachbot.speech.tts import synthesise

    if recogniser is None:  # the sweep applies thresholds
        recogniser = lexicon_recogniser(min_confidence=0.0)
    rows, errors, words, decode_s = [], 0, 0, []
    items = [(s, True) for s in commands] + [(s, False) for s in out_of_grammar]
    for said, in_grammar in tracked(items, "speech", progress):
        audio = synthesise(said, voice=voice, rate=rate)
        start = time.perf_counter()
        result = recogniser.recognise(audio)
        decode_s.append(time.perf_counter() - start)
        row = {
            "said": said,
            "heard": result.text,
            "confidence": round(result.confidence, 4),
            "rejected": result.rejected,
            "in_grammar": in_grammar,
            "speech_s": round(audio.duration, 3),
        }
        if checker is not None and not result.rejected:
            check = checker.check(audio, result)
            row.update(check_score=round(check.score, 4), agreement=round(check.agreement, 4),
                       first_score=round(check.first_score, 4),
                       open_heard=check.open.text if check.open else "",
                       open_s=round(check.open.seconds, 3) if check.open else 0.0)
        if in_grammar:
            row["word_errors"] = word_errors(said, result.text)
            row["meaning_ok"] = bool(result.text) and _meaning(said) == _meaning(result.text)
            errors += row["word_errors"]
            words += len(said.split())
        rows.append(row)
    ins = [r for r in rows if r["in_grammar"]]
    outs = [r for r in rows if not r["in_grammar"]]
    accepted = [r for r in ins if not r["rejected"]]
    open_s = sorted(r["open_s"] for r in rows if "open_s" in r)
    checked = [r for r in rows if "first_score" in r]
    extra = {} if checker is None else {
        "check_sweep": check_sweep(rows),
        # how often the chat (second_look="doubt") would decode twice at its threshold
        "second_look_share": sum(r["first_score"] < checker.params.min_score for r in checked)
        / max(len(rows), 1),
        "median_second_pass_s": open_s[len(open_s) // 2] if open_s else None,
        "median_speech_s": sorted(r["speech_s"] for r in rows)[len(rows) // 2],
    }
    return {
        "commands": len(ins),
        "out_of_grammar": len(outs),
        "word_accuracy": 1 - errors / max(words, 1),
        "sentence_accuracy": sum(r["word_errors"] == 0 for r in ins) / max(len(ins), 1),
        "meaning_accuracy": sum(r["meaning_ok"] for r in ins) / max(len(ins), 1),
        "in_grammar_rejected": sum(r["rejected"] for r in ins) / max(len(ins), 1),
        "accepted_meaning_accuracy": sum(r["meaning_ok"] for r in accepted) / max(len(accepted), 1),
        "out_of_grammar_rejected": sum(r["rejected"] for r in outs) / max(len(outs), 1),
        "median_decode_s": sorted(decode_s)[len(decode_s) // 2],
        "threshold_sweep": threshold_sweep(rows),
        **extra,
        "rows": rows,
    }


#: A grammar for "go forward ten meters" like the one it was recorded for (goforward.gram).
GOFORWARD_JSGF = (
    "#JSGF V1.0;\ngrammar goforward;\npublic <move> = go (forward | backward) "
    "(one | two | three | four | five | six | seven | eight | nine | ten) [meter | meters];\n"
)


def evaluate_human(root: Path | None = None) -> dict:
    """Recordings of people (pocketsphinx's test data): their own grammar, the general
    model, and whether the chat's grammar (with and without the second opinion) rejects them.

    Raises
    ------
    teachbot.speech.recordings.RecordingsMissing
        When ``make speech-data`` has not fetched them.
    """
    from teachbot.speech.asr import GrammarRecogniser
    from teachbot.speech.openvocab import OpenRecogniser, OpenVocabParams
    from teachbot.speech.recordings import DEFAULT_ROOT, cards_grammar, pocketsphinx_recordings
    from teachbot.speech.reject import CheckedRecogniser

    root = DEFAULT_ROOT if root is None else root
    recordings = pocketsphinx_recordings(root)
    own = {"goforward": GrammarRecogniser(GOFORWARD_JSGF),
           "cards": GrammarRecogniser(cards_grammar(root))}
    general = {"fast": OpenRecogniser(), "full": OpenRecogniser(OpenVocabParams(fast=False))}
    chat = CheckedRecogniser(conversation_recogniser(), general["fast"],
                             careful_recogniser=general["full"])
    rows = []
    for rec in recordings:
        said = rec.transcript.replace("mister", "mr")  # the general model's spelling
        row = {"corpus": rec.corpus, "name": rec.name, "said": rec.transcript,
               "speech_s": round(rec.audio.duration, 2)}
        if rec.corpus in own:
            heard = own[rec.corpus].recognise(rec.audio).text
            row.update(grammar_heard=heard, grammar_word_errors=word_errors(said, heard))
        for key, decoder in general.items():
            hyp = decoder.recognise(rec.audio)
            row.update({f"lm_{key}_heard": hyp.text, f"lm_{key}_s": round(hyp.seconds, 2),
                        f"lm_{key}_word_errors": word_errors(said, hyp.text)})
        checked = chat.recognise(rec.audio)
        row.update(chat_heard=checked.recognition.text,
                   chat_grammar_rejected=checked.recognition.rejected,
                   chat_rejected=checked.rejected)
        rows.append(row)

    def accuracy(key: str, subset: list[dict]) -> float | None:
        words = sum(len(r["said"].split()) for r in subset)
        return 1 - sum(r[key] for r in subset) / words if subset else None

    with_grammar = [r for r in rows if "grammar_word_errors" in r]
    return {
        "recordings": len(rows),
        "grammar_word_accuracy": accuracy("grammar_word_errors", with_grammar),
        "lm_fast_word_accuracy": accuracy("lm_fast_word_errors", rows),
        "lm_full_word_accuracy": accuracy("lm_full_word_errors", rows),
        "chat_grammar_rejected": sum(r["chat_grammar_rejected"] for r in rows) / len(rows),
        "chat_rejected_with_second_opinion": sum(r["chat_rejected"] for r in rows) / len(rows),
        "rows": rows,
    }


SETS = ("dev", "heldout", *GRAMMAR_SETS, "human")


@dataclass(frozen=True)
class SpeechParams:
    """What ``evaluate speech`` measures.

    Parameters
    ----------
    set : str
        One of :data:`SETS`: ``dev`` (20 commands), ``heldout`` (10 written after),
        ``grammar`` / ``grammar-heldout`` / ``grammar-heldout2`` / ``grammar-heldout3``
        (``n`` commands sampled from the chat's grammar, seeds 1 / 2 / 3 / 4 of
        :data:`GRAMMAR_SEEDS`,
        in every voice of :data:`ROUND_TRIP_VOICES`) or
        ``human`` (pocketsphinx's recordings of people).
    voice : str or None
        espeak-ng voice; None: en-us (with a grammar set: all four voices).
    rate : int or None
        espeak-ng words per minute; None: the voice's default.
    n : int
        Commands sampled with a grammar set (>= 1).
    grammar_only : bool
        With a grammar set: no second opinion of the open decoder (faster).
    language_weight : float or None
        With a grammar set: the grammar decoder's ``-lw`` (None: the chat's,
        ``DecoderParams().language_weight``), for a sweep.
    top_gaussians : int or None
        With a grammar set: the grammar decoder's ``-topn`` (None: the chat's,
        ``DecoderParams().top_gaussians``), for a sweep.
    agreement_units : {"phones", "letters"} or None
        With a grammar set: what the second opinion compares (None: the chat's,
        ``RejectParams().units``); its thresholds are swept.
    """

    set: str = "dev"
    voice: str | None = None
    rate: int | None = None
    n: int = 200
    grammar_only: bool = False
    language_weight: float | None = None
    top_gaussians: int | None = None
    agreement_units: str | None = None

    def __post_init__(self) -> None:
        if self.set not in SETS:
            raise ValueError(f"set must be one of {', '.join(SETS)}, got {self.set!r}")
        if isinstance(self.n, bool) or not isinstance(self.n, int) or self.n < 1:
            raise ValueError(f"--n must be >= 1, got {self.n!r}")
        self.decoder()  # ValueError now, not after the first voice
        self.reject()

    def decoder(self) -> DecoderParams | None:
        """The grammar decoder's settings asked for (None: the chat's)."""
        asked = {name: value for name, value in (("language_weight", self.language_weight),
                                                  ("top_gaussians", self.top_gaussians))
                 if value is not None}
        if not asked:
            return None
        from teachbot.speech.asr import DecoderParams

        return DecoderParams(**asked)

    def reject(self) -> RejectParams | None:
        """The second opinion's settings asked for (None: the chat's)."""
        if self.agreement_units is None:
            return None
        from teachbot.speech.reject import RejectParams

        return RejectParams(units=self.agreement_units)


@dataclass(frozen=True)
class SpeechReport:
    """Figures of one voice on ``dev`` or ``heldout`` (the keys of :func:`round_trip`)."""

    figures: dict[str, Any]

    def to_dict(self) -> dict[str, Any]:
        """The ``--json`` object."""
        return dict(self.figures)


@dataclass(frozen=True)
class SpeechGrammarReport:
    """A grammar set in every voice: one row of :func:`round_trip` figures per voice
    (without its utterance rows); ``unavailable`` maps a voice espeak-ng could not
    speak to the reason."""

    set: str
    commands: int
    voices: list[dict[str, Any]] = field(default_factory=list)
    unavailable: dict[str, str] = field(default_factory=dict)
    settings: dict[str, Any] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        """The ``--json`` object: ``{"set", "commands", "settings", "voices": [...]}``
        (``settings``: the decoder's ``-lw`` and the second opinion's units)."""
        return {"set": self.set, "commands": self.commands, "settings": dict(self.settings),
                "voices": list(self.voices)}


@dataclass(frozen=True)
class SpeechHumanReport:
    """Recordings of people (the keys of :func:`evaluate_human`)."""

    figures: dict[str, Any]

    def to_dict(self) -> dict[str, Any]:
        """The ``--json`` object."""
        return dict(self.figures)


def evaluate_speech(
    params: SpeechParams, settings: Settings | None = None, *,
    progress: Progress | None = None,
) -> SpeechReport | SpeechGrammarReport | SpeechHumanReport:
    """The round trip (or the recordings of people) ``params.set`` asks for.

    Parameters
    ----------
    params : SpeechParams
        Set, voice, speed and sample size.
    settings : Settings, optional
        Not used (the sets are built in); taken for the common signature.
    progress : callable, optional
        ``progress("speech", done, total)`` per utterance (once per voice).

    Returns
    -------
    SpeechReport, SpeechGrammarReport or SpeechHumanReport

    Raises
    ------
    teachbot.speech.tts.SpeechUnavailable
        espeak-ng cannot speak (``dev`` / ``heldout``).
    teachbot.speech.recordings.RecordingsMissing
        ``human`` without ``make speech-data``.
    """
    del settings
    if params.set.startswith("grammar"):
        return _evaluate_grammar(params, progress)
    if params.set == "human":
        return SpeechHumanReport(evaluate_human())
    commands = HELDOUT_COMMANDS if params.set == "heldout" else COMMANDS
    return SpeechReport(round_trip(commands, voice=params.voice, rate=params.rate,
                                   progress=progress))


def _evaluate_grammar(params: SpeechParams, progress: Progress | None) -> SpeechGrammarReport:
    from teachbot.speech.reject import CheckedRecogniser, RejectParams
    from teachbot.speech.tts import SpeechUnavailable

    split = GRAMMAR_SETS[params.set]
    recogniser = conversation_recogniser(params.decoder())
    # every accepted utterance gets both looks, so that the sweep is exact for any
    # threshold: the chat's "doubt" takes the better of the two whenever the first
    # is below its threshold, which accepts exactly what "always" does
    reject = replace(params.reject() or RejectParams(), second_look="always")
    checker = None if params.grammar_only else CheckedRecogniser(recogniser, params=reject)
    commands = grammar_commands(params.n, split, recogniser)
    voices = [(params.voice, params.rate)] if params.voice else list(ROUND_TRIP_VOICES)
    table, unavailable = [], {}
    for voice, rate in voices:
        try:
            result = round_trip(commands, GRAMMAR_OUTSIDE[split], voice=voice, rate=rate,
                                progress=progress, recogniser=recogniser, checker=checker)
        except SpeechUnavailable as exc:
            unavailable[str(voice)] = str(exc)
            continue
        result.pop("rows")
        table.append({"voice": voice, "rate": rate, **result})
    settings = {"language_weight": recogniser.params.language_weight,
                "top_gaussians": recogniser.params.top_gaussians,
                "agreement_units": None if checker is None else checker.params.units,
                "min_score": None if checker is None else checker.params.min_score}
    return SpeechGrammarReport(set=split, commands=len(commands), voices=table,
                               unavailable=unavailable, settings=settings)


def unavailable_errors() -> tuple[type[Exception], ...]:
    """The errors :func:`evaluate_speech` raises when a part is missing (espeak-ng, the
    recordings), imported only when asked so that the command's parser stays light."""
    from teachbot.speech.recordings import RecordingsMissing
    from teachbot.speech.tts import SpeechUnavailable

    return (SpeechUnavailable, RecordingsMissing)
