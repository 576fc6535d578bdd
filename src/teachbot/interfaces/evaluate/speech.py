"""``teachbot evaluate speech``: options -> :class:`SpeechParams` -> the report, printed."""

from __future__ import annotations

import argparse
import json
import sys

from teachbot.config import Settings
from teachbot.evaluation.speech import (
    GRAMMAR_OUTSIDE,
    SETS,
    SpeechGrammarReport,
    SpeechHumanReport,
    SpeechParams,
    SpeechReport,
    evaluate_speech,
    unavailable_errors,
)
from teachbot.interfaces.evaluate._progress import Bars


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
        choices=SETS,
        default=SpeechParams.set,
        help="dev: the 20 commands the voice was chosen on; heldout: 10 written after; "
        "grammar / grammar-heldout / grammar-heldout2 / grammar-heldout3: --n commands sampled "
        "from the chat's conversation grammar (seeds 1 / 2 / 3 / 4; tune on grammar only) "
        "and 50 sentences outside it, in each of 4 voices and speeds, with the open "
        "decoder's second opinion swept; human: recordings of people from pocketsphinx's "
        "test data (make speech-data)",
    )
    parser.add_argument("--grammar-only", action="store_true",
                        help="with --set grammar: no second opinion (faster)")
    parser.add_argument("--n", type=int, default=SpeechParams.n,
                        help="with --set grammar: commands")
    parser.add_argument("--language-weight", type=float, default=None, metavar="LW",
                        help="with --set grammar: the grammar decoder's -lw (default: the "
                        "chat's, 10; PocketSphinx's own is 6.5)")
    parser.add_argument("--top-gaussians", type=int, default=None, metavar="N",
                        help="with --set grammar: the grammar decoder's -topn (default: the "
                        "chat's, 8; PocketSphinx's own is 4)")
    parser.add_argument("--agreement-units", choices=("phones", "letters"), default=None,
                        help="with --set grammar: what the second opinion compares "
                        "(default: the chat's, phones)")
    parser.add_argument("--rate", type=int, default=None, help="espeak-ng words per minute")
    parser.add_argument("--rows", action="store_true", help="also print every utterance")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.set_defaults(func=run)


def params_from(args: argparse.Namespace) -> SpeechParams:
    """The parameters the options ask for (ValueError on a bad ``--n`` or ``--language-weight``)."""
    return SpeechParams(set=args.set, voice=args.voice, rate=args.rate, n=args.n,
                        grammar_only=args.grammar_only, language_weight=args.language_weight,
                        top_gaussians=args.top_gaussians,
                        agreement_units=args.agreement_units)


def run(args: argparse.Namespace, settings: Settings) -> int:
    try:
        params = params_from(args)
    except ValueError as exc:
        print(f"teachbot evaluate speech: {exc}", file=sys.stderr)
        return 2
    try:
        report = evaluate_speech(params, settings,
                                 progress=None if args.json else Bars("utt"))
    except unavailable_errors() as exc:
        print(f"teachbot evaluate speech: {exc}", file=sys.stderr)
        return 2
    if isinstance(report, SpeechGrammarReport):
        for voice, reason in report.unavailable.items():
            print(f"teachbot evaluate speech: {voice}: {reason}", file=sys.stderr)
        if args.json:
            print(json.dumps(report.to_dict()))
        else:
            print_grammar(report, second_opinion=not params.grammar_only)
        return 0 if report.voices else 2
    if args.json:
        print(json.dumps(report.to_dict(), ensure_ascii=False))
    elif isinstance(report, SpeechHumanReport):
        print_human(report)
    else:
        print_round_trip(report, rows=args.rows)
    return 0


def print_round_trip(report: SpeechReport, *, rows: bool = False) -> None:
    result = report.figures
    for key, value in result.items():
        if key not in ("rows", "threshold_sweep"):
            print(f"{key:28} {value:.3f}" if isinstance(value, float) else f"{key:28} {value}")
    print("min_confidence  in-grammar rejected  out-of-grammar rejected  accepted meaning acc")
    for row in result["threshold_sweep"]:
        print(
            f"{row['min_confidence']:14.2f}  {row['in_grammar_rejected']:19.2f}  "
            f"{row['out_of_grammar_rejected']:23.2f}  {row['accepted_meaning_accuracy']:20.2f}"
        )
    if rows:
        for r in result["rows"]:
            flag = "REJ" if r["rejected"] else "ok "
            print(f"{flag} {r['confidence']:.3f}  {r['said']!r} -> {r['heard']!r}")


def print_grammar(report: SpeechGrammarReport, *, second_opinion: bool) -> None:
    print(f"{report.commands} commands ({report.set} seed) and {len(GRAMMAR_OUTSIDE[report.set])} "
          "out-of-grammar sentences; -lw "
          f"{report.settings.get('language_weight')}, -topn "
          f"{report.settings.get('top_gaussians')}, second opinion compares "
          f"{report.settings.get('agreement_units') or '-'}")
    print("voice            rate  word acc  sentence  meaning  in-gram rej  out-gram rej")
    for row in report.voices:
        print(f"{row['voice']:16} {row['rate'] or 175:4}  {row['word_accuracy']:8.3f}  "
              f"{row['sentence_accuracy']:8.3f}  {row['meaning_accuracy']:7.3f}  "
              f"{row['in_grammar_rejected']:11.3f}  {row['out_of_grammar_rejected']:12.3f}")
    for row in report.voices if second_opinion else []:
        print(f"\nsecond opinion, {row['voice']} {row['rate'] or 175} wpm (median "
              f"{row['median_second_pass_s']:.2f} s per open decode of median "
              f"{row['median_speech_s']:.2f} s speech; a second look for "
              f"{row['second_look_share']:.0%} of utterances at the default threshold)")
        print("min_score  in-gram rej  accepted wrong  meaning acc  out-gram rej")
        for t in row["check_sweep"]:
            print(f"{t['min_score']:9.2f}  {t['in_grammar_rejected']:11.3f}  "
                  f"{t['accepted_wrong']:14.3f}  {t['meaning_accuracy']:11.3f}  "
                  f"{t['out_of_grammar_rejected']:12.3f}")


def print_human(report: SpeechHumanReport) -> None:
    result = report.figures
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
