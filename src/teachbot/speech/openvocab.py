"""Open-vocabulary decoding with PocketSphinx's general English language model.

The grammar decoder forces any speech onto some command, so it cannot tell by
itself that a sentence was not a command at all. A second decoder that is free
to hear any English word (the trigram model ``en-us.lm.bin`` and the CMU
dictionary that ship in the pocketsphinx wheel) gives an opinion that does not
share the grammar's bias; :mod:`teachbot.speech.reject` compares the two.

The beams are narrowed and the second (flat) search pass is off, so a decode
costs about one second per second of speech on this project's 2-core machine
instead of 2-3 (measured in docs/evaluation/speech.md).
"""

from __future__ import annotations

import itertools
import time
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

from teachbot.speech.asr import DEFAULT_DECODER_OPTIONS, SAMPLE_RATE, model_paths
from teachbot.speech.tts import Audio, SpeechUnavailable, resample

#: Narrow beams, no flat-lexicon pass: 2-3x faster than PocketSphinx's defaults.
FAST_LM_OPTIONS: Mapping[str, object] = {
    "fwdflat": False, "bestpath": False, "maxhmmpf": 3000, "maxwpf": 10,
    "beam": 1e-40, "wbeam": 1e-30, "pbeam": 1e-35,
}


@dataclass(frozen=True)
class OpenVocabParams:
    """Settings of the open-vocabulary decoder.

    Attributes
    ----------
    fast : bool
        Use :data:`FAST_LM_OPTIONS` (narrow beams); False is PocketSphinx's defaults.
    options : mapping
        Further PocketSphinx options (override the above).
    alternatives : int
        How many distinct hypotheses of the decoder's n-best list to keep (the
        best first; >= 1). The second opinion agrees with the grammar if any of
        them does: the general model hears synthetic speech as near-homophones
        ("the metal" / "the mental" / "the rental"), and its best is often not
        the nearest (docs/evaluation/speech.md, 2026-12-25).
    """

    fast: bool = True
    options: Mapping[str, object] = field(default_factory=dict)
    alternatives: int = 10

    def __post_init__(self) -> None:
        n = self.alternatives
        if isinstance(n, bool) or not isinstance(n, int) or n < 1:
            raise ValueError(f"alternatives must be an int >= 1, got {n!r}")


@dataclass(frozen=True)
class OpenHypothesis:
    """What the open-vocabulary decoder heard and how long it took.

    ``alternatives`` are the distinct hypotheses of its n-best list, ``text`` first.
    """

    text: str
    seconds: float
    alternatives: tuple[str, ...] = ()

    @property
    def words(self) -> list[str]:
        """The words heard, without PocketSphinx's alternate-pronunciation marks."""
        return [w.split("(")[0] for w in self.text.split()]


def language_model_path() -> Path:
    """The general English trigram model that ships in the pocketsphinx wheel."""
    hmm, _dictionary = model_paths("en")
    path = hmm.parent / "en-us.lm.bin"
    if not path.is_file():
        raise SpeechUnavailable(f"pocketsphinx's general English model is missing: {path}")
    return path


class OpenRecogniser:
    """Decode 16 kHz English speech with the general language model (any word)."""

    def __init__(self, params: OpenVocabParams | None = None) -> None:
        from pocketsphinx import Decoder

        self.params = params or OpenVocabParams()
        hmm, dictionary = model_paths("en")
        options = dict(DEFAULT_DECODER_OPTIONS)
        if self.params.fast:
            options.update(FAST_LM_OPTIONS)
        options.update(self.params.options)
        self._decoder = Decoder(hmm=str(hmm), dict=str(dictionary),
                                lm=str(language_model_path()), loglevel="FATAL", **options)

    def pronunciation(self, word: str) -> str | None:
        """A word's phones in the CMU dictionary ("HH AH L OW"), None when unknown.

        ``word(2)`` is its second pronunciation, as the decoder marks it in a hypothesis.
        """
        if not word or any(c.isspace() for c in word):
            return None
        phones = self._decoder.lookup_word(word.lower())
        return str(phones) if phones else None

    def recognise(self, audio: Audio) -> OpenHypothesis:
        """Decode one utterance (any rate; resampled to 16 kHz)."""
        if not isinstance(audio, Audio):
            raise ValueError(f"audio must be a teachbot.speech.tts.Audio, got {type(audio)!r}")
        if audio.samples.ndim != 1 or len(audio.samples) == 0:
            raise ValueError(f"audio must be non-empty mono, got shape {audio.samples.shape}")
        audio = resample(audio, SAMPLE_RATE)
        start = time.perf_counter()
        self._decoder.reinit_feat()  # each utterance from the same CMN/noise/dither state
        self._decoder.start_utt()
        self._decoder.process_raw(audio.samples.astype("<i2").tobytes(), full_utt=True)
        self._decoder.end_utt()
        hyp = self._decoder.hyp()
        text = hyp.hypstr if hyp is not None else ""
        return OpenHypothesis(text, time.perf_counter() - start, self._alternatives(text))

    def _alternatives(self, best: str) -> tuple[str, ...]:
        """Up to ``params.alternatives`` distinct n-best hypotheses, ``best`` first."""
        seen = [best]
        wanted = self.params.alternatives
        if wanted > 1:
            # the list repeats a text once per segmentation: look a little further
            for entry in itertools.islice(self._decoder.nbest() or (), 3 * wanted):
                if entry is None:
                    break
                if entry.hypstr not in seen:
                    seen.append(entry.hypstr)
                if len(seen) >= wanted:
                    break
        return tuple(seen)
