"""``teachbot evaluate language``: options -> :class:`LanguageParams` -> the report, printed."""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from teachbot.config import Settings
from teachbot.evaluation.language import (
    COMMAND_SPLITS,
    LANGUAGES,
    SLOTS,
    SPLITS,
    LanguageParams,
    LanguageReport,
    evaluate_language,
)
from teachbot.interfaces.evaluate._progress import Bars


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "language",
        help="intent and slot accuracy of the English / Arabic parser",
        description="Parse the labelled utterance sets utterances_en.tsv and "
        "utterances_ar.tsv and print, per language, intent accuracy, slot "
        "accuracy (per slot, and exact match of intent plus all slots) and "
        "parse latency. Figures are given for all rows and per split: dev rows "
        "were looked at while improving the parser, test rows were written at "
        "the same time but not looked at, heldout .. heldout6 rows were each "
        "written after a freeze of the parser and scored once before any fix "
        "(docs/EVALUATION.md ## Language gives those first scores); followup rows "
        "were written with the follow-up fixes the dialogue asked for. "
        "The household command corpus commands_<lang>.tsv (issue 9) is scored on "
        "intent steps, the object's head noun as said, and the place, for its "
        "tune part (looked at while tuning) and its held-out part (other "
        "templates, objects and places; never tuned on).",
    )
    parser.add_argument(
        "--set",
        choices=("all", "utterances", "commands"),
        default="all",
        help="which sets to score: the labelled utterances, the household command "
        "corpus, or both (default)",
    )
    parser.add_argument(
        "--data",
        type=Path,
        default=None,
        help="folder holding utterances_<lang>.tsv (default: evaluation/language of the project)",
    )
    parser.add_argument(
        "--lang",
        choices=LANGUAGES,
        action="append",
        help="evaluate only this language (repeatable; default both)",
    )
    parser.add_argument(
        "--repeats",
        type=int,
        default=LanguageParams.repeats,
        help="parses per utterance for the latency median (default 5)",
    )
    parser.add_argument(
        "--failures",
        action="store_true",
        help="also list every utterance that was not exactly right",
    )
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.set_defaults(func=run)


def params_from(args: argparse.Namespace) -> LanguageParams:
    """The parameters the options ask for (ValueError on a bad repeat count)."""
    return LanguageParams(set=args.set, data=args.data,
                          languages=tuple(args.lang) if args.lang else LANGUAGES,
                          repeats=args.repeats)


def run(args: argparse.Namespace, settings: Settings) -> int:
    report = evaluate_language(params_from(args), settings, progress=Bars())
    if args.json:
        print(json.dumps(report.to_dict(), ensure_ascii=False, indent=2))
        return 0
    print_tables(report, show_failures=args.failures)
    return 0


def print_tables(report: LanguageReport, *, show_failures: bool) -> None:
    for lang, score in report.languages.items():
        if score.utterances is not None:
            _print_table(lang, score.utterances, show_failures=show_failures)
        if score.commands is not None:
            _print_commands(lang, score.commands, show_failures=show_failures)


def _print_commands(lang: str, result: dict[str, Any], *, show_failures: bool) -> None:
    print(f"## {lang} household commands  ({result['data']})")
    names = ["all", *(k for k in COMMAND_SPLITS if result.get(k, {}).get("n"))]
    head = f"{'metric':28} " + " ".join(f"{k:>8}" for k in names)
    print(head)
    print("-" * len(head))
    parts = [result[k] for k in names]
    print(f"{'commands':28} " + " ".join(f"{p['n']:>8}" for p in parts))
    for key, label in (
        ("intent_accuracy", "intent (all steps) %"),
        ("object_accuracy", "object head noun %"),
        ("place_accuracy", "place %"),
        ("all_three", "all three right %"),
    ):
        print(f"{label:28} " + " ".join(f"{_pct(p[key]):>8}" for p in parts))
    lat = result["latency_ms"]
    print(f"parse latency ms: median {lat['median']:.3f}, p95 {lat['p95']:.3f}")
    if show_failures:
        for f in result["failures"]:
            print(f"  [{f['split']}] {f['utterance']!r}: expected {f['expected']}, got {f['got']}")
    print()


def _pct(value: float | None) -> str:
    return "  -  " if value is None else f"{100 * value:5.1f}"


def _print_table(lang: str, result: dict[str, Any], *, show_failures: bool) -> None:
    print(f"## {lang}  ({result['data']})")
    names = ["all", *(k for k in SPLITS if result.get(k, {}).get("n"))]
    head = f"{'metric':28} " + " ".join(f"{k:>8}" for k in names)
    print(head)
    print("-" * len(head))
    parts = [result[k] for k in names]
    print(f"{'utterances':28} " + " ".join(f"{p['n']:>8}" for p in parts))
    print(
        f"{'intent accuracy %':28} " + " ".join(f"{_pct(p['intent_accuracy']):>8}" for p in parts)
    )
    print(
        f"{'exact match (intent+slots) %':28} "
        + " ".join(f"{_pct(p['exact_match']):>8}" for p in parts)
    )
    for slot in SLOTS:
        print(
            f"{'slot ' + slot + ' %':28} "
            + " ".join(f"{_pct(p['slot_accuracy'][slot]):>8}" for p in parts)
        )
    for slot in SLOTS:
        label = f"  {slot} where set %"
        print(
            f"{label:28} "
            + " ".join(f"{_pct(p['slot_accuracy_where_set'][slot]):>8}" for p in parts)
        )
    lat = result["latency_ms"]
    print(
        f"parse latency ms: median {lat['median']:.3f}, p95 {lat['p95']:.3f}, max {lat['max']:.3f}"
    )
    if show_failures:
        for f in result["failures"]:
            exp = {k: v for k, v in f["expected_slots"].items() if v}
            got = {k: v for k, v in f["got_slots"].items() if v}
            print(
                f"  [{f['split']}] {f['utterance']!r}: expected {f['expected_intent']} {exp}, "
                f"got {f['got_intent']} {got}"
            )
    print()
