"""A second opinion for rejecting speech outside the grammar.

The grammar decoder maps any sentence onto its nearest command, and its own
confidence does not separate "said a command" from "said something else"
(docs/evaluation/speech.md). The open-vocabulary decoder
(:mod:`teachbot.speech.openvocab`) may hear any English word; when what it
heard shares too little with the grammar's hypothesis, the grammar's
hypothesis was forced and is rejected.

:func:`agreement` is the share of letters the two hypotheses have in common,
in order (twice the longest common subsequence of the two strings without
spaces over their total length): letters rather than words, because the open
decoder splits and joins words freely ("pick up" / "pickup", "the box" / "that
box"); both lengths count, so a long sentence is not taken for the short
command hidden in it (on the dev set this lost 0.27 of in-grammar commands at
0.90 out-of-grammar rejected, against 0.35 for the grammar's share alone).
The grammar's own lattice posterior adds a little (:func:`check_score`).

By default the two hypotheses are compared as *phones* (each word's first
pronunciation in the CMU dictionary, ``RejectParams.units``) rather than
letters: "where is the tray" / "where is the train" or "cans" / "cannes"
differ in spelling more than in sound. On the dev set (seed 1, -lw 10) this
lost 0.25 of in-grammar commands at 0.905 out-of-grammar rejected, against
0.32 for letters (docs/evaluation/speech.md, 2026-12-24); the whole dev sweep
with the default decoder settings is in the same file (2026-12-25).

The open decoder hears synthetic speech as near-homophones, so the grammar's
hypothesis is compared with each of the open decoder's n-best hypotheses and
the best agreement counts; when that is still too low, a second, slower look
with PocketSphinx's full beams is taken (``RejectParams.second_look``). On dev
(``teachbot evaluate speech --set grammar``) this kept 0.845 of commands right at
0.905 outside speech rejected (threshold 0.30), against 0.664 at 0.920 (0.25)
with the fast 1-best alone; held out 0.856 at 0.955 (docs/evaluation/speech.md).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

from teachbot.speech.asr import GrammarRecogniser, Recognition
from teachbot.speech.openvocab import OpenHypothesis, OpenRecogniser, OpenVocabParams
from teachbot.speech.tts import Audio


@dataclass(frozen=True)
class RejectParams:
    """When the open decoder's second opinion rejects a grammar hypothesis.

    Attributes
    ----------
    enabled : bool
        Ask the open decoder at all (it costs about 1 s per second of speech).
    min_score : float
        :func:`check_score` below which an accepted hypothesis is rejected.
        0.30 (with ``confidence_weight`` 0.2, phones, n-best agreement and the
        second look, ``-lw`` 10, ``-topn 8``) was chosen on the dev set's sweep as
        the lowest threshold that rejects >= 90 % of out-of-grammar sentences
        (0.905; 0.25 rejects 0.860) over the four voices (docs/evaluation/speech.md,
        2026-12-25, later).
    confidence_weight : float
        Weight of log10 of the grammar's posterior in the score.
    units : {"phones", "letters"}
        What :func:`agreement` compares: the words' dictionary phones, or their letters.
    second_look : {"doubt", "always", "never"}
        When the open decoder is asked again with PocketSphinx's full beams (about 3x
        slower): ``"doubt"`` only when the fast decode's score is below ``min_score``
        (the score taken is the better of the two, so this equals ``"always"`` for
        every threshold, and costs the slow pass for about a fifth of utterances);
        ``"always"`` for a sweep of thresholds; ``"never"`` for the fast decode alone.
    """

    enabled: bool = True
    min_score: float = 0.30
    confidence_weight: float = 0.2
    units: str = "phones"
    second_look: str = "doubt"

    def __post_init__(self) -> None:
        if not -1.0 <= self.min_score <= 1.0:
            raise ValueError(f"min_score must be in -1..1, got {self.min_score!r}")
        if not 0.0 <= self.confidence_weight <= 1.0:
            raise ValueError(f"confidence_weight must be in 0..1, got {self.confidence_weight!r}")
        if self.units not in UNITS:
            raise ValueError(f"units must be one of {', '.join(UNITS)}, got {self.units!r}")
        if self.second_look not in SECOND_LOOKS:
            raise ValueError(f"second_look must be one of {', '.join(SECOND_LOOKS)}, "
                             f"got {self.second_look!r}")


#: What :func:`agreement` may compare.
UNITS = ("phones", "letters")
#: When the open decoder takes a second, slower look (:attr:`RejectParams.second_look`).
SECOND_LOOKS = ("doubt", "always", "never")


def _lcs(a: str, b: str) -> int:
    row = [0] * (len(b) + 1)
    for ca in a:
        prev = 0
        for j, cb in enumerate(b, 1):
            prev, row[j] = row[j], (prev + 1 if ca == cb else max(row[j], row[j - 1]))
    return row[-1]


def _symbols(text: str, pronounce: Callable[[str], str | None] | None,
             table: dict[str, str]) -> str:
    """One character per letter, or per phone when ``pronounce`` knows the word."""
    out = []
    for word in text.lower().split():
        base = word.split("(")[0]
        if base.startswith(("<", "[")):  # a filler, not a word
            continue
        phones = (pronounce(word) or pronounce(base)) if pronounce is not None else None
        if phones:
            out += [table.setdefault(p, chr(0x100 + len(table))) for p in phones.split()]
        else:
            out.append(base)
    return "".join(out)


def agreement(grammar_text: str, open_text: str,
              pronounce: Callable[[str], str | None] | None = None) -> float:
    """Share (0..1) of letters (or phones) the two hypotheses have in common, in order.

    ``pronounce(word)`` gives a word's space-separated phones (None when unknown,
    whose letters are compared then); without it the letters are compared.

    >>> round(agreement("where is the tray", "where is the train"), 3)
    0.897
    >>> agreement("", "anything")
    0.0
    """
    table: dict[str, str] = {}
    said = _symbols(grammar_text, pronounce, table)
    heard = _symbols(open_text, pronounce, table)
    if not said:
        return 0.0
    return 2 * _lcs(said, heard) / (len(said) + len(heard))


def check_score(agreement_share: float, confidence: float, confidence_weight: float) -> float:
    """Agreement plus ``confidence_weight`` x log10 of the posterior (floored at 1e-6)."""
    return agreement_share + confidence_weight * math.log10(max(confidence, 1e-6))


@dataclass(frozen=True)
class CheckedRecognition:
    """A grammar decode with the open decoder's second opinion.

    ``open`` is the open decode whose hypotheses agreed best (the fast one or the
    second look); ``looks`` counts the open decodes made (0, 1 or 2);
    ``first_score`` is the fast look's score alone.
    """

    recognition: Recognition
    open: OpenHypothesis | None
    agreement: float
    score: float
    rejected: bool
    looks: int = 0
    first_score: float = 0.0


class SecondOpinion:
    """The open decoder's opinion on grammar decodes, for any grammar.

    Parameters
    ----------
    open_recogniser : OpenRecogniser, optional
        The fast open decoder; built on first use (it loads the 30 MB language model).
    careful_recogniser : OpenRecogniser, optional
        The second look (PocketSphinx's full beams); built on first use.
    params : RejectParams
        When the second opinion rejects; ``enabled=False`` skips it.
    """

    def __init__(self, open_recogniser: OpenRecogniser | None = None,
                 careful_recogniser: OpenRecogniser | None = None,
                 params: RejectParams | None = None) -> None:
        self._open = open_recogniser
        self._careful = careful_recogniser
        self.params = params or RejectParams()

    @property
    def open_recogniser(self) -> OpenRecogniser:
        if self._open is None:
            self._open = OpenRecogniser()
        return self._open

    @property
    def careful_recogniser(self) -> OpenRecogniser:
        if self._careful is None:
            self._careful = OpenRecogniser(OpenVocabParams(fast=False))
        return self._careful

    def _agreement(self, first: Recognition, heard: OpenHypothesis) -> float:
        pronounce = self.open_recogniser.pronunciation if self.params.units == "phones" else None
        return max(agreement(first.text, text, pronounce)
                   for text in (heard.alternatives or (heard.text,)))

    def check(self, audio: Audio, first: Recognition) -> CheckedRecognition:
        """The second opinion on a grammar decode ``first`` of ``audio``."""
        if first.rejected or not first.text or not self.params.enabled:
            return CheckedRecognition(first, None, 0.0, 0.0, first.rejected or not first.text)
        weight = self.params.confidence_weight
        heard = self.open_recogniser.recognise(audio)
        share = self._agreement(first, heard)
        score, looks = check_score(share, first.confidence, weight), 1
        first_score = score
        look_again = self.params.second_look == "always" or (
            self.params.second_look == "doubt" and score < self.params.min_score)
        if look_again:
            careful = self.careful_recogniser.recognise(audio)
            looks = 2
            careful_share = self._agreement(first, careful)
            if careful_share > share:
                heard, share = careful, careful_share
                score = check_score(share, first.confidence, weight)
        return CheckedRecognition(first, heard, share, score, score < self.params.min_score,
                                  looks, first_score)


class CheckedRecogniser:
    """A grammar recogniser whose accepted hypotheses need the open decoder's agreement.

    Parameters
    ----------
    grammar : GrammarRecogniser
        The first opinion (and the text that goes into the conversation).
    open_recogniser, careful_recogniser : OpenRecogniser, optional
        The second opinion's fast decoder and its second look; built on first use.
    params : RejectParams
        When the second opinion rejects; ``enabled=False`` skips it.
    """

    def __init__(self, grammar: GrammarRecogniser, open_recogniser: OpenRecogniser | None = None,
                 params: RejectParams | None = None, *,
                 careful_recogniser: OpenRecogniser | None = None) -> None:
        self.grammar = grammar
        self.opinion = SecondOpinion(open_recogniser, careful_recogniser, params=params)

    @property
    def params(self) -> RejectParams:
        return self.opinion.params

    @property
    def open_recogniser(self) -> OpenRecogniser:
        return self.opinion.open_recogniser

    def recognise(self, audio: Audio) -> CheckedRecognition:
        """Decode with the grammar; if accepted, ask the open decoder."""
        return self.check(audio, self.grammar.recognise(audio))

    def check(self, audio: Audio, first: Recognition) -> CheckedRecognition:
        """The second opinion on a grammar decode ``first`` of ``audio``."""
        return self.opinion.check(audio, first)
