"""``teachbot say`` (espeak-ng) and ``teachbot listen`` (PocketSphinx + the lexicon grammar)."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path


def register(subparsers: argparse._SubParsersAction) -> None:
    say = subparsers.add_parser(
        "say",
        help="speak a sentence with espeak-ng into a WAV file",
        description="Synthesise TEXT with espeak-ng (en-us, or ar / MBROLA mb-ar1 "
        "when installed) and write a 16-bit mono 22,050 Hz WAV file. Nothing is "
        "played: the machine has no sound card.",
    )
    say.add_argument("text", help="what to say")
    say.add_argument("--lang", choices=("en", "ar"), default="en", help="language (default en)")
    say.add_argument("--voice", default=None, help="explicit espeak-ng voice, e.g. mb-ar2")
    say.add_argument("--rate", type=int, default=None, help="words per minute (80..450)")
    say.add_argument("--out", type=Path, default=Path("say.wav"), help="WAV file (default say.wav)")
    say.set_defaults(func=handle_say)

    listen = subparsers.add_parser(
        "listen",
        help="recognise an English command in a WAV file",
        description="Decode FILE.wav with PocketSphinx and a grammar of command "
        "templates filled with the lexicon's English words, then print the "
        "text and what the parser makes of it. Out-of-grammar speech is "
        "reported as rejected.",
    )
    listen.add_argument(
        "wav", type=Path, help="16-bit PCM WAV file (any rate, resampled to 16 kHz)"
    )
    listen.add_argument(
        "--min-confidence", type=float, default=None, help="posterior below which to reject"
    )
    listen.add_argument("--json", action="store_true", help="print one JSON object")
    listen.set_defaults(func=handle_listen)


def handle_say(args: argparse.Namespace, settings: object) -> int:
    from teachbot.agent.speech_files import SpeechUnavailable, say_to_file

    try:
        said = say_to_file(args.text, args.out, language=args.lang, voice=args.voice,
                           rate=args.rate)
    except (ValueError, SpeechUnavailable) as exc:
        print(f"teachbot say: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:
        print(f"teachbot say: cannot write {args.out}: {exc.strerror or exc}", file=sys.stderr)
        return 2
    print(f"wrote {args.out} ({said.seconds:.2f} s at {said.sample_rate} Hz)")
    return 0


def handle_listen(args: argparse.Namespace, settings: object) -> int:
    from teachbot.agent.speech_files import SpeechUnavailable, listen_file

    try:
        heard = listen_file(args.wav, min_confidence=args.min_confidence)
    except (ValueError, SpeechUnavailable) as exc:
        print(f"teachbot listen: {exc}", file=sys.stderr)
        return 2
    if args.json:
        out = {
            "text": heard.text,
            "confidence": round(heard.confidence, 4),
            "rejected": heard.rejected,
            "intent": heard.intent,
            "object": heard.object,
        }
        print(json.dumps(out, ensure_ascii=False))
        return 0
    state = "rejected (out of grammar)" if heard.rejected else "accepted"
    print(f"heard: {heard.text or '(nothing)'}  [{state}, confidence {heard.confidence:.3f}]")
    if heard.intent is not None:
        print(f"intent: {heard.intent}  object: {heard.object}")
    return 0
