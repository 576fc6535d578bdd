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


#: check_score thresholds swept for the open decoder's second opinion (chosen on dev: 0.2).
CHECK_SWEEP = (-1.0, 0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6)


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


def evaluate_speech(
    commands=COMMANDS, out_of_grammar=OUT_OF_GRAMMAR, *, voice=None, rate=None, progress=True,
    recogniser=None, checker=None,
) -> dict:
    """Round-trip figures; see the module docstring.

    ``checker`` (a :class:`teachbot.speech.reject.CheckedRecogniser` around
    ``recogniser``) adds the open decoder's second opinion to every accepted
    hypothesis; the figures then include :func:`check_sweep`.
    """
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
            "speech_s": round(audio.duration, 3),
        }
        if checker is not None and not result.rejected:
            check = checker.check(audio, result)
            row.update(check_score=round(check.score, 4), agreement=round(check.agreement, 4),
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
    extra = {} if checker is None else {
        "check_sweep": check_sweep(rows),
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
        choices=("dev", "heldout", "grammar", "grammar-heldout", "human"),
        default="dev",
        help="dev: the 20 commands the voice was chosen on; heldout: 10 written after; "
        "grammar / grammar-heldout: --n commands sampled from the chat's conversation grammar "
        "(two seeds) and 50 sentences outside it, in each of 4 voices and speeds, with the "
        "open decoder's second opinion swept; human: recordings of people from pocketsphinx's "
        "test data (make speech-data)",
    )
    parser.add_argument("--grammar-only", action="store_true",
                        help="with --set grammar: no second opinion (faster)")
    parser.add_argument("--n", type=int, default=200, help="with --set grammar: commands")
    parser.add_argument("--rate", type=int, default=None, help="espeak-ng words per minute")
    parser.add_argument("--rows", action="store_true", help="also print every utterance")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.set_defaults(func=handle)


def handle(args: argparse.Namespace, settings: object) -> int:
    from teachbot.speech.tts import SpeechUnavailable

    if args.set.startswith("grammar"):
        return _handle_grammar(args)
    if args.set == "human":
        return _handle_human(args)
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
    from teachbot.speech.reject import CheckedRecogniser

    recogniser = conversation_recogniser()
    checker = None if args.grammar_only else CheckedRecogniser(recogniser)
    commands = grammar_commands(args.n, split, recogniser)
    voices = [(args.voice, args.rate)] if args.voice else list(ROUND_TRIP_VOICES)
    table = []
    for voice, rate in voices:
        try:
            result = evaluate_speech(commands, OUT_OF_GRAMMAR_50, voice=voice, rate=rate,
                                     progress=not args.json, recogniser=recogniser,
                                     checker=checker)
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
    for row in table if checker is not None else []:
        print(f"\nsecond opinion, {row['voice']} {row['rate'] or 175} wpm (median "
              f"{row['median_second_pass_s']:.2f} s per accepted utterance of median "
              f"{row['median_speech_s']:.2f} s speech)")
        print("min_score  in-gram rej  accepted wrong  meaning acc  out-gram rej")
        for t in row["check_sweep"]:
            print(f"{t['min_score']:9.2f}  {t['in_grammar_rejected']:11.3f}  "
                  f"{t['accepted_wrong']:14.3f}  {t['meaning_accuracy']:11.3f}  "
                  f"{t['out_of_grammar_rejected']:12.3f}")
    return 0 if table else 2


#: A grammar for "go forward ten meters" like the one it was recorded for (goforward.gram).
GOFORWARD_JSGF = (
    "#JSGF V1.0;\ngrammar goforward;\npublic <move> = go (forward | backward) "
    "(one | two | three | four | five | six | seven | eight | nine | ten) [meter | meters];\n"
)


def evaluate_human(root=None) -> dict:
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
    chat = CheckedRecogniser(conversation_recogniser(), general["fast"])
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


def _handle_human(args: argparse.Namespace) -> int:
    from teachbot.speech.recordings import RecordingsMissing

    try:
        result = evaluate_human()
    except RecordingsMissing as exc:
        print(f"teachbot evaluate speech: {exc}", file=sys.stderr)
        return 2
    if args.json:
        print(json.dumps(result, ensure_ascii=False))
        return 0
    for key, value in result.items():
        if key != "rows":
            print(f"{key:36} {value:.3f}" if isinstance(value, float) else f"{key:36} {value}")
    for r in result["rows"]:
        print(f"\n{r['corpus']}/{r['name']} ({r['speech_s']} s): {r['said']!r}")
        if "grammar_heard" in r:
            print(f"  own grammar : {r['grammar_heard']!r}")
        print(f"  general LM  : {r['lm_full_heard']!r} (fast: {r['lm_fast_heard']!r})")
        flag = "rejected" if r["chat_rejected"] else "ACCEPTED"
        if r["chat_rejected"] and not r["chat_grammar_rejected"]:
            flag += " (by the second opinion)"
        print(f"  chat grammar: {r['chat_heard']!r} -> {flag}")
    return 0
