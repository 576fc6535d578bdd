"""Benchmark of the robot's ears and voice: latency, against bare PocketSphinx and espeak-ng.

1. End of speech -> reply text: a whole utterance (espeak-ng en-us, synthesised
   once) handed to :meth:`VoiceConversation.respond_to` with the demo scene and a
   fresh SQLite memory: grammar decode (+ the open decoder's second opinion when
   the grammar accepted) + the dialogue turn. Median and p95 over
   ``REPEATS`` rounds of the utterances, with the second opinion on and off.
   Baseline: a bare ``pocketsphinx.Decoder`` with the same JSGF text on the same
   16 kHz samples (no resampling, no checks).
2. Hearing speech outside the grammar that the grammar forced onto a command: the
   open decoder's fast look alone against the chat's default, which takes a
   second look with full beams when the first is in doubt.
3. Speaking latency to first audio: :class:`SpeechQueue` ``say()`` -> the reply's
   samples ready to be written / played (``SpokenReply.first_audio_s``; the queue
   synthesises a whole reply before it plays it). Baseline: a bare
   ``espeak-ng -v en-us --stdout`` subprocess of the same text, to its exit.

The machine is shared: figures from a loaded machine are upper bounds.

Run: ``.venv/bin/python benchmarks/bench_voice.py [REPEATS]``.
"""

from __future__ import annotations

import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPEATS = 3
UTTERANCES = ("describe the scene", "what is this", "where is the red ball", "stop",
              "find the green box")
#: Outside the grammar, but forced onto a command by it: the second opinion is in doubt.
OUTSIDE = ("send an email to my boss", "the weather is nice today", "call my mother")
REPLIES = ("I see a red ball and a green box.", "Sorry, I did not catch that. Please say it again.",
           "The red ball is on the table.")


def _stats(values: list[float]) -> str:
    ordered = sorted(values)
    p95 = ordered[min(len(ordered) - 1, round(0.95 * (len(ordered) - 1)))]
    return f"median {statistics.median(ordered) * 1000:7.0f} ms  p95 {p95 * 1000:7.0f} ms  " \
           f"(n={len(ordered)})"


def bench_listening(repeats: int) -> None:
    from pocketsphinx import Decoder

    from teachbot.agent.controller import Controller
    from teachbot.agent.voice import VoiceConversation
    from teachbot.speech.asr import DEFAULT_DECODER_OPTIONS, model_paths
    from teachbot.speech.reject import RejectParams
    from teachbot.speech.tts import resample, synthesise

    audio = {text: resample(synthesise(text), 16000) for text in UTTERANCES}
    print(f"utterances: {len(UTTERANCES)} x {repeats}, median speech "
          f"{statistics.median(a.duration for a in audio.values()):.2f} s")
    for label, params in (("grammar + second opinion", RejectParams()),
                          ("grammar only", RejectParams(enabled=False))):
        with tempfile.TemporaryDirectory() as tmp, \
                Controller.open(f"sqlite:///{Path(tmp) / 'm.db'}", scene="demo") as controller:
            talk = VoiceConversation(controller, reject=params)
            talk.ears.recogniser()  # grammar built before timing, as in a running chat
            talk.respond_to(audio[UTTERANCES[0]])  # warm: the open model loaded once
            times, decode = [], []
            for _ in range(repeats):
                for text in UTTERANCES:
                    if controller.state != "idle":
                        controller.respond("cancel")
                    start = time.perf_counter()
                    turn = talk.respond_to(audio[text])
                    times.append(time.perf_counter() - start)
                    assert turn.reply, text
                    start = time.perf_counter()
                    talk.ears.hear(audio[text])
                    decode.append(time.perf_counter() - start)
            jsgf = talk.ears.recogniser().jsgf
        print(f"end of speech -> reply, {label:26}: {_stats(times)}")
        print(f"  of which hearing (decode{' + check' if params.enabled else ''}){'':9}: "
              f"{_stats(decode)}")
    hmm, dictionary = model_paths()
    bare = Decoder(hmm=str(hmm), dict=str(dictionary), lm=None, loglevel="FATAL",
                   **DEFAULT_DECODER_OPTIONS)
    bare.add_jsgf_string("grammar", jsgf)
    bare.activate_search("grammar")
    times = []
    for _ in range(repeats):
        for text in UTTERANCES:
            raw = audio[text].samples.astype("<i2").tobytes()
            start = time.perf_counter()
            bare.start_utt()
            bare.process_raw(raw, full_utt=True)
            bare.end_utt()
            bare.hyp()
            times.append(time.perf_counter() - start)
    print(f"baseline: bare pocketsphinx decode, same JSGF{'':4}: {_stats(times)}")


def bench_doubt(repeats: int) -> None:
    """Hearing outside speech: the fast open look alone, against the chat's default
    (a second look with full beams when the first is in doubt)."""
    from teachbot.agent.voice import VoiceChannel
    from teachbot.language import Lexicon
    from teachbot.speech.reject import RejectParams
    from teachbot.speech.tts import resample, synthesise

    audio = [resample(synthesise(text), 16000) for text in OUTSIDE]
    lexicon = Lexicon()
    for label, params in (("one look (fast n-best)", RejectParams(second_look="never")),
                          ("in doubt, a second look", RejectParams())):
        ears = VoiceChannel(lambda: lexicon.forms("en"), lambda: "idle", reject=params)
        ears.hear(audio[0])  # warm: grammar built, open models loaded
        times, rejected = [], 0
        for _ in range(repeats):
            for sample in audio:
                start = time.perf_counter()
                rejected += ears.hear(sample).text is None
                times.append(time.perf_counter() - start)
        print(f"outside speech, hearing, {label:24}: {_stats(times)}  "
              f"rejected {rejected}/{len(times)}")


def bench_speaking(repeats: int) -> None:
    from teachbot.speech.queue import SpeechQueue, VoiceParams

    firsts = []
    with tempfile.TemporaryDirectory() as tmp:
        queue = SpeechQueue(VoiceParams(voices={"en": "en-us"}, play="never"), out_dir=tmp)
        for _ in range(repeats):
            for text in REPLIES:
                reply = queue.say(text, "en")
                reply.done.wait(60)
                if reply.first_audio_s is not None:
                    firsts.append(reply.first_audio_s)
        queue.close()
    print(f"say() -> first audio ready (SpeechQueue){'':9}: {_stats(firsts)}")
    bare = []
    for _ in range(repeats):
        for text in REPLIES:
            start = time.perf_counter()
            subprocess.run(["espeak-ng", "-v", "en-us", "--stdout"], input=text.encode(),
                           capture_output=True, check=True, timeout=60)
            bare.append(time.perf_counter() - start)
    print(f"baseline: bare espeak-ng --stdout{'':17}: {_stats(bare)}")


def main(argv: list[str]) -> int:
    repeats = int(argv[1]) if len(argv) > 1 else REPEATS
    if repeats < 1:
        print("bench_voice: REPEATS must be >= 1", file=sys.stderr)
        return 2
    bench_listening(repeats)
    bench_doubt(repeats)
    bench_speaking(repeats)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
