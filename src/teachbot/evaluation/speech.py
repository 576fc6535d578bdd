"""``teachbot evaluate speech``: espeak-ng en-us -> PocketSphinx grammar round trip.

Each command is synthesised, decoded with the lexicon grammar and scored by
word accuracy (1 - word edit distance / words said), sentence accuracy and
meaning accuracy (the parser's intent and slots of what was heard equal those
of what was said). Out-of-grammar sentences measure the rejection rate.
"""

from __future__ import annotations

import argparse
import json
import sys
import time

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


#: Voices and speeds of the large round trip (issue 15: >= 4 voices and speeds).
ROUND_TRIP_VOICES = (("en-us", None), ("en-us", 140), ("en-us+klatt3", None), ("mb-us1", None))
#: Seeds of the sampled command sets: tune on "dev", report "heldout" untouched.
GRAMMAR_SEEDS = {"dev": 1, "heldout": 2}


def conversation_recogniser():
    """The recogniser the chat's voice channel uses in its idle state."""
    from teachbot.agent.voice import VoiceChannel
    from teachbot.language import Lexicon

    lexicon = Lexicon()
    return VoiceChannel(lambda: lexicon.forms("en"), lambda: "idle").recogniser()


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


def evaluate_speech(
    commands=COMMANDS, out_of_grammar=OUT_OF_GRAMMAR, *, voice=None, rate=None, progress=True,
    recogniser=None,
) -> dict:
    """Round-trip figures; see the module docstring."""
    from tqdm import tqdm

    from teachbot.agent.voice import lexicon_recogniser
    from teachbot.speech.tts import synthesise

    if recogniser is None:  # the sweep applies thresholds
        recogniser = lexicon_recogniser(min_confidence=0.0)
    rows, errors, words, decode_s = [], 0, 0, []
    items = [(s, True) for s in commands] + [(s, False) for s in out_of_grammar]
    for said, in_grammar in tqdm(items, desc="speech", disable=not progress, file=sys.stderr):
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
        }
        if in_grammar:
            row["word_errors"] = word_errors(said, result.text)
            row["meaning_ok"] = bool(result.text) and _meaning(said) == _meaning(result.text)
            errors += row["word_errors"]
            words += len(said.split())
        rows.append(row)
    ins = [r for r in rows if r["in_grammar"]]
    outs = [r for r in rows if not r["in_grammar"]]
    accepted = [r for r in ins if not r["rejected"]]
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
        "rows": rows,
    }


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "speech",
        help="espeak-ng -> PocketSphinx round trip: word accuracy and rejection rate",
        description="Synthesise 20 English commands (or 10 held-out ones) and 10 "
        "out-of-grammar sentences with espeak-ng en-us, decode them with the "
        "lexicon command grammar and print word / sentence / meaning accuracy "
        "and the rejection rates.",
    )
    parser.add_argument(
        "--voice", default=None, help="espeak-ng voice (default en-us), e.g. en-us+klatt3"
    )
    parser.add_argument(
        "--set",
        choices=("dev", "heldout", "grammar", "grammar-heldout"),
        default="dev",
        help="dev: the 20 commands the voice was chosen on; heldout: 10 written after; "
        "grammar / grammar-heldout: --n commands sampled from the chat's conversation grammar "
        "(two seeds) and 50 sentences outside it, in each of 4 voices and speeds",
    )
    parser.add_argument("--n", type=int, default=200, help="with --set grammar: commands")
    parser.add_argument("--rate", type=int, default=None, help="espeak-ng words per minute")
    parser.add_argument("--rows", action="store_true", help="also print every utterance")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.set_defaults(func=handle)


def handle(args: argparse.Namespace, settings: object) -> int:
    from teachbot.speech.tts import SpeechUnavailable

    if args.set.startswith("grammar"):
        return _handle_grammar(args)
    try:
        result = evaluate_speech(
            HELDOUT_COMMANDS if args.set == "heldout" else COMMANDS,
            voice=args.voice,
            rate=args.rate,
            progress=not args.json,
        )
    except SpeechUnavailable as exc:
        print(f"teachbot evaluate speech: {exc}", file=sys.stderr)
        return 2
    if args.json:
        print(json.dumps(result, ensure_ascii=False))
        return 0
    for key, value in result.items():
        if key not in ("rows", "threshold_sweep"):
            print(f"{key:28} {value:.3f}" if isinstance(value, float) else f"{key:28} {value}")
    print("min_confidence  in-grammar rejected  out-of-grammar rejected  accepted meaning acc")
    for row in result["threshold_sweep"]:
        print(
            f"{row['min_confidence']:14.2f}  {row['in_grammar_rejected']:19.2f}  "
            f"{row['out_of_grammar_rejected']:23.2f}  {row['accepted_meaning_accuracy']:20.2f}"
        )
    if args.rows:
        for r in result["rows"]:
            flag = "REJ" if r["rejected"] else "ok "
            print(f"{flag} {r['confidence']:.3f}  {r['said']!r} -> {r['heard']!r}")
    return 0


def _handle_grammar(args: argparse.Namespace) -> int:
    from teachbot.speech.tts import SpeechUnavailable

    if args.n < 1:
        print("teachbot evaluate speech: --n must be >= 1", file=sys.stderr)
        return 2
    split = "heldout" if args.set == "grammar-heldout" else "dev"
    recogniser = conversation_recogniser()
    commands = grammar_commands(args.n, split, recogniser)
    voices = [(args.voice, args.rate)] if args.voice else list(ROUND_TRIP_VOICES)
    table = []
    for voice, rate in voices:
        try:
            result = evaluate_speech(commands, OUT_OF_GRAMMAR_50, voice=voice, rate=rate,
                                     progress=not args.json, recogniser=recogniser)
        except SpeechUnavailable as exc:
            print(f"teachbot evaluate speech: {voice}: {exc}", file=sys.stderr)
            continue
        result.pop("rows")
        table.append({"voice": voice, "rate": rate, **result})
    if args.json:
        print(json.dumps({"set": split, "commands": len(commands), "voices": table}))
        return 0 if table else 2
    print(f"{len(commands)} commands ({split} seed) and {len(OUT_OF_GRAMMAR_50)} "
          "out-of-grammar sentences")
    print("voice            rate  word acc  sentence  meaning  in-gram rej  out-gram rej")
    for row in table:
        print(f"{row['voice']:16} {row['rate'] or 175:4}  {row['word_accuracy']:8.3f}  "
              f"{row['sentence_accuracy']:8.3f}  {row['meaning_accuracy']:7.3f}  "
              f"{row['in_grammar_rejected']:11.3f}  {row['out_of_grammar_rejected']:12.3f}")
    return 0 if table else 2
