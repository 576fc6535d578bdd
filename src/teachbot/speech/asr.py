"""Speech recognition with PocketSphinx 5 and a JSGF command grammar (seed 002 §3).

The default n-gram model does badly on synthetic speech; a small grammar of
command templates filled with the lexicon's words decodes it well. A grammar
forces any speech onto some phrase, so out-of-grammar speech is caught two
ways: the grammar search reaches no final state (no hypothesis), or the
hypothesis' posterior probability from the word lattice is below
``min_confidence`` (measured in docs/EVALUATION.md ## Speech).

Only English: pocketsphinx ships an en-us acoustic model and dictionary; no
Arabic model is available, so ``language="ar"`` raises
:class:`~teachbot.speech.tts.SpeechUnavailable`.
"""

from __future__ import annotations

import re
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

from teachbot.speech.tts import Audio, SpeechUnavailable, resample

SAMPLE_RATE = 16000
# Posterior below which a hypothesis is rejected. Measured (evaluate speech):
# posteriors of correct and wrong decodes overlap (0.004..0.2 both), so the
# default rejects only incomplete paths; raise it to trade recall for safety.
DEFAULT_MIN_CONFIDENCE = 0.0
_WORD = re.compile(r"^[a-z][a-z']*$")


@dataclass(frozen=True)
class DecoderParams:
    """Every PocketSphinx setting of the grammar decoder, in one place.

    ``None`` leaves PocketSphinx's own default. Chosen on the dev set (seed 1) of
    ``teachbot evaluate speech --set grammar``; docs/evaluation/speech.md has the sweep.

    Attributes
    ----------
    dither, seed : bool, int
        PocketSphinx's 1/2-bit dither with a fixed seed (digital silence breaks
        its noise estimate otherwise).
    language_weight : float or None
        ``-lw``, the weight of the grammar's transition probabilities against
        the acoustic score (PocketSphinx's 6.5). On dev, meaning accuracy of
        en-us / en-us 140 wpm / klatt3 / mb-us1: 6.5 0.770 / 0.785 / 0.885 / 0.940,
        **10** 0.830 / 0.835 / 0.905 / 0.950, 13 0.870 / 0.870 / 0.915 / 0.955,
        16 0.895 / 0.890 / 0.905 / 0.950, 20 collapses (0.700-0.780). 13 and above
        lose the one-word "stop" (espeak-ng en-us: no path reaches the end), so
        the default stays at 10, the highest that keeps it.
    word_insertion : float or None
        ``-wip``, the word insertion penalty (PocketSphinx's 0.65).
    beam, wbeam, pbeam : float or None
        ``-beam`` / ``-wbeam`` / ``-pbeam`` (PocketSphinx's 1e-48 / 7e-29 / 1e-48).
    use_filler : bool or None
        ``-fsgusefiller``: silence and noise fillers between grammar words.
    top_gaussians : int or None
        ``-topn``, the Gaussians scored per codebook and frame (PocketSphinx's 4).
        **8** on dev, grammar alone: en-us / en-us 140 / klatt3 / mb-us1 0.830 /
        0.835 / 0.905 / 0.950 at 4, 0.880 / 0.855 / 0.915 / 0.965 at 8, 0.880 /
        0.860 / 0.905 / 0.965 at 16; with the second opinion at 0.25, 0.682 right
        and 0.925 outside speech rejected (0.664 and 0.920 at 4).
    """

    dither: bool = True
    seed: int = 7
    language_weight: float | None = 10.0
    word_insertion: float | None = None
    beam: float | None = None
    wbeam: float | None = None
    pbeam: float | None = None
    use_filler: bool | None = None
    top_gaussians: int | None = 8

    def __post_init__(self) -> None:
        for name in ("language_weight", "word_insertion", "beam", "wbeam", "pbeam"):
            value = getattr(self, name)
            if value is not None and not (isinstance(value, (int, float)) and value > 0):
                raise ValueError(f"{name} must be > 0 or None, got {value!r}")
        top = self.top_gaussians
        if top is not None and (isinstance(top, bool) or not isinstance(top, int) or top < 1):
            raise ValueError(f"top_gaussians must be an int >= 1 or None, got {top!r}")

    def options(self) -> dict[str, object]:
        """The PocketSphinx ``Decoder`` keyword options these settings ask for."""
        named = {"lw": self.language_weight, "wip": self.word_insertion, "beam": self.beam,
                 "wbeam": self.wbeam, "pbeam": self.pbeam, "fsgusefiller": self.use_filler}
        options: dict[str, object] = {"dither": self.dither, "seed": self.seed}
        options.update({k: (float(v) if not isinstance(v, bool) else v)
                        for k, v in named.items() if v is not None})
        if self.top_gaussians is not None:
            options["topn"] = self.top_gaussians
        return options


# PocketSphinx's noise estimate breaks on digital silence (synthetic speech, a
# muted line): adding its own 1/2-bit dither raised espeak-ng en-us word accuracy
# from 0.56 to 0.92 on the evaluation set (docs/EVALUATION.md ## Speech). A fixed
# seed keeps decoding repeatable. The open decoder and the bare baseline of
# benchmarks/bench_voice.py take these alone (PocketSphinx's own language weight).
DEFAULT_DECODER_OPTIONS: Mapping[str, object] = DecoderParams(language_weight=None,
                                                             top_gaussians=None).options()

# Command templates: <slot> names a word list, [..] is optional, | alternatives.
COMMAND_TEMPLATES = (
    "<verb> [the | a] [<size>] [<colour>] <thing> [(on | in | from) the <place>]",
    "where is the [<size>] [<colour>] <thing>",
    "what (colour | color | shape) is the <thing>",
    "(go to | look at) the <place>",
    "this is a [<colour>] <thing>",
    "<answer>",
)


@dataclass(frozen=True)
class Recognition:
    """One decoded utterance.

    Attributes
    ----------
    text : str
        The grammar phrase decoded ("" when nothing matched at all).
    confidence : float
        Posterior probability of the hypothesis (0..1) from the lattice.
    score : float
        PocketSphinx's hypothesis score as its Python API reports it; 0 when none.
    rejected : bool
        True when the speech is judged out of grammar; ``text`` is then only a guess.
    """

    text: str
    confidence: float
    score: float
    rejected: bool


def model_paths(language: str = "en") -> tuple[Path, Path]:
    """Acoustic model folder and pronunciation dictionary shipped with pocketsphinx."""
    if language == "ar":
        raise SpeechUnavailable(
            "no Arabic speech recognition: pocketsphinx ships only an English (en-us) "
            "acoustic model and dictionary, and no Arabic model is installed"
        )
    if language != "en":
        raise ValueError(f"language must be 'en' or 'ar', got {language!r}")
    try:
        import pocketsphinx
    except ImportError as exc:  # pragma: no cover - installed in the venv
        raise SpeechUnavailable("pocketsphinx is not installed: pip install pocketsphinx") from exc
    root = Path(pocketsphinx.get_model_path()) / "en-us"
    hmm, dictionary = root / "en-us", root / "cmudict-en-us.dict"
    if not hmm.is_dir() or not dictionary.is_file():
        raise SpeechUnavailable(f"pocketsphinx en-us model not found under {root}")
    return hmm, dictionary


def _alternatives(phrases: Sequence[str]) -> str:
    return " | ".join(f"({p})" if " " in p else p for p in phrases)


def phrases_jsgf(phrases: Sequence[str], *, name: str = "phrases") -> str:
    """A JSGF grammar accepting exactly the given phrases."""
    cleaned = [" ".join(p.lower().split()) for p in phrases if p and p.strip()]
    if not cleaned:
        raise ValueError(f"need at least one non-empty phrase, got {list(phrases)!r}")
    return f"#JSGF V1.0;\ngrammar {name};\npublic <utterance> = {_alternatives(cleaned)};\n"


def _usable_templates(words: Mapping[str, Sequence[str]], templates: Sequence[str]) -> list[str]:
    """Templates whose required slots all have words; optional parts with empty slots removed."""

    def drop_optional(match: re.Match) -> str:
        missing = any(not words.get(s) for s in re.findall(r"<(\w+)>", match.group(0)))
        return "" if missing else match.group(0)

    usable = []
    for template in templates:
        trimmed = " ".join(re.sub(r"\[[^\[\]]*\]", drop_optional, template).split())
        if all(words.get(slot) for slot in re.findall(r"<(\w+)>", trimmed)):
            usable.append(trimmed)
    return usable


def _template_regex(template: str, slot_patterns: Mapping[str, str]) -> str:
    out = re.sub(r"<(\w+)>", lambda m: slot_patterns[m.group(1)], template)
    out = out.replace("[", "(?:").replace("]", ")?").replace("(", "(?:").replace("(?:?:", "(?:")
    return out


def grammar_regex(jsgf_slots: Mapping[str, Sequence[str]], templates: Sequence[str]) -> re.Pattern:
    """A regex matching the word strings of :func:`command_jsgf` (single spaces).

    PocketSphinx returns the best *partial* path when no final grammar state is
    reached; a hypothesis that does not match this regex is therefore rejected.
    """
    slots = {
        slot: "(?:" + "|".join(re.escape(" ".join(f.lower().split())) for f in forms) + ")"
        for slot, forms in jsgf_slots.items()
        if forms
    }
    used = _usable_templates(jsgf_slots, templates)
    pattern = "|".join(f"(?:{_template_regex(t, slots)})" for t in used)
    # words separated by spaces in the template; optional parts leave doubled spaces
    return re.compile(pattern.replace(" ", " ?"))


def command_jsgf(
    words: Mapping[str, Sequence[str]],
    *,
    templates: Sequence[str] = COMMAND_TEMPLATES,
    name: str = "commands",
    weights: Mapping[str, float] | None = None,
) -> str:
    """A JSGF grammar of command templates filled with word lists.

    Parameters
    ----------
    words : mapping of slot name to list of str
        E.g. ``{"verb": ["find", "pick up"], "colour": [...], "thing": [...]}``;
        every required ``<slot>`` of a template needs a non-empty list, else the
        template is left out; optional ``[..]`` parts with an empty slot are removed.
    templates : sequence of str
        JSGF right-hand sides using ``<slot>`` references.
    weights : mapping of template to float, optional
        JSGF alternative weights (default 1): an expected answer can be made
        likelier than a whole command while a question is pending.
    """
    rules, used = [], _usable_templates(words, templates)
    if not used:
        raise ValueError(f"no template can be filled from word lists {sorted(words)}")
    for slot in sorted({s for t in used for s in re.findall(r"<(\w+)>", t)}):
        forms = sorted({" ".join(w.lower().split()) for w in words[slot]})
        rules.append(f"<{slot}> = {_alternatives(forms)};")
    if weights:
        # each template's weight goes to its trimmed form (empty optional slots removed)
        trimmed_weight = {}
        for template in templates:
            for form in _usable_templates(words, [template]):
                trimmed_weight.setdefault(form, float(weights.get(template, 1.0)))
        body = " | ".join(f"/{trimmed_weight.get(t, 1.0):g}/ ({t})" for t in used)
    else:
        body = " | ".join(f"({t})" for t in used)
    return f"#JSGF V1.0;\ngrammar {name};\npublic <command> = {body};\n" + "\n".join(rules) + "\n"


class GrammarRecogniser:
    """Decode 16 kHz speech against a fixed grammar with PocketSphinx.

    Parameters
    ----------
    grammar : sequence of str, or str
        Phrases to accept, or a JSGF grammar text (starting ``#JSGF``).
    language : {"en", "ar"}
        Only "en" is available; "ar" raises :class:`SpeechUnavailable`.
    min_confidence : float
        Lattice posterior below which a hypothesis is rejected.
    accepts : re.Pattern, optional
        Full-match pattern of complete grammar phrases; a partial path that
        PocketSphinx returns when no final state was reached is rejected.
        Built automatically for phrase lists and :meth:`from_words`.
    params : DecoderParams, optional
        Every PocketSphinx setting (default ``DecoderParams()``: dither on, fixed
        seed, ``-lw`` 10).
    """

    def __init__(
        self,
        grammar: Sequence[str] | str,
        *,
        language: str = "en",
        min_confidence: float = DEFAULT_MIN_CONFIDENCE,
        accepts: re.Pattern | None = None,
        params: DecoderParams | None = None,
    ) -> None:
        hmm, dictionary = model_paths(language)
        from pocketsphinx import Decoder

        self.params = params or DecoderParams()
        self._decoder = Decoder(
            hmm=str(hmm), dict=str(dictionary), lm=None, loglevel="FATAL",
            **self.params.options()
        )
        if isinstance(grammar, str):
            if not grammar.lstrip().startswith("#JSGF"):
                raise ValueError(
                    "a str grammar must be JSGF text starting '#JSGF'; "
                    "pass a list of phrases otherwise"
                )
            jsgf = grammar
        else:
            kept = self.known_phrases(list(grammar))
            jsgf = phrases_jsgf(kept)
            accepts = re.compile("|".join(re.escape(p) for p in kept))
        try:
            self._decoder.add_jsgf_string("grammar", jsgf)
        except ValueError as exc:
            raise ValueError(f"PocketSphinx rejected the grammar: {exc}\n{jsgf}") from exc
        self._decoder.activate_search("grammar")
        self.jsgf = jsgf
        self.accepts = accepts
        self.language = language
        self.min_confidence = float(min_confidence)

    @classmethod
    def from_words(
        cls,
        words: Mapping[str, Sequence[str]],
        *,
        templates: Sequence[str] = COMMAND_TEMPLATES,
        language: str = "en",
        min_confidence: float = DEFAULT_MIN_CONFIDENCE,
        weights: Mapping[str, float] | None = None,
        params: DecoderParams | None = None,
    ) -> GrammarRecogniser:
        """A recogniser for command templates over word lists (verbs, colours, things...).

        Forms with a word missing from the pronunciation dictionary are dropped
        with a :class:`UserWarning`.
        """
        probe = cls(  # a throw-away decoder just for dictionary look-ups
            ["yes"], language=language, min_confidence=min_confidence
        )
        kept = {slot: probe.known_phrases(list(forms)) for slot, forms in words.items()}
        return cls(
            command_jsgf(kept, templates=templates, weights=weights),
            language=language,
            min_confidence=min_confidence,
            accepts=grammar_regex(kept, templates),
            params=params,
        )

    def in_dictionary(self, word: str) -> bool:
        """Whether the pronunciation dictionary knows a (lower-case) word."""
        return bool(_WORD.match(word)) and self._decoder.lookup_word(word) is not None

    def known_phrases(self, phrases: Sequence[str]) -> list[str]:
        """The phrases all of whose words are in the dictionary; warns about the rest."""
        kept, dropped = [], []
        for phrase in phrases:
            words = phrase.lower().split()
            if words and all(self.in_dictionary(w) for w in words):
                kept.append(" ".join(words))
            else:
                dropped.append(phrase)
        if dropped:
            warnings.warn(
                f"dropped {len(dropped)} phrase(s) with words not in the pronunciation "
                f"dictionary: {dropped}",
                UserWarning,
                stacklevel=2,
            )
        return kept

    def recognise(self, audio: Audio) -> Recognition:
        """Decode one utterance; audio at another rate is resampled to 16 kHz first."""
        if not isinstance(audio, Audio):
            raise ValueError(f"audio must be a teachbot.speech.tts.Audio, got {type(audio)!r}")
        if audio.samples.ndim != 1 or len(audio.samples) == 0:
            raise ValueError(f"audio must be non-empty mono, got shape {audio.samples.shape}")
        audio = resample(audio, SAMPLE_RATE)
        decoder = self._decoder
        # PocketSphinx carries its cepstral mean, noise estimate and dither
        # generator from one utterance to the next, so a decode depended on the
        # ones before it (docs/evaluation/speech.md): start each from the same state.
        decoder.reinit_feat()
        decoder.start_utt()
        decoder.process_raw(audio.samples.astype("<i2").tobytes(), full_utt=True)
        decoder.end_utt()
        hyp = decoder.hyp()
        if hyp is None or not hyp.hypstr:
            return Recognition("", 0.0, 0, True)
        confidence = float(hyp.prob)
        complete = self.accepts is None or self.accepts.fullmatch(hyp.hypstr) is not None
        rejected = not complete or confidence < self.min_confidence
        return Recognition(hyp.hypstr, confidence, float(hyp.score), rejected=rejected)
