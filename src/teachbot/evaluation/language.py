"""``teachbot evaluate language``: intent and slot accuracy of the parser, per language."""

from __future__ import annotations

import argparse
import json
import sys
from dataclasses import asdict
from pathlib import Path

from teachbot.language.evaluate import (
    COMMAND_SPLITS,
    SLOTS,
    SPLITS,
    evaluate_commands,
    evaluate_rows,
    parse_command_rows,
    parse_rows,
)

LANGUAGES = ("en", "ar")
_PROJECT_ROOT = Path(__file__).resolve().parents[4]
DEFAULT_DATA = Path("evaluation") / "language"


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
        default=5,
        help="parses per utterance for the latency median (default 5)",
    )
    parser.add_argument(
        "--failures",
        action="store_true",
        help="also list every utterance that was not exactly right",
    )
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.set_defaults(func=handle)


def _data_dir(arg: Path | None) -> Path:
    if arg is not None:
        return arg
    if DEFAULT_DATA.is_dir():
        return DEFAULT_DATA
    return _PROJECT_ROOT / DEFAULT_DATA


def handle(args: argparse.Namespace, settings: object) -> int:
    from tqdm import tqdm

    data = _data_dir(args.data)
    languages = tuple(args.lang) if args.lang else LANGUAGES
    if args.repeats < 1:
        print(f"--repeats must be >= 1, got {args.repeats}", file=sys.stderr)
        return 2
    results: dict[str, dict] = {}
    for lang in languages:
        results[lang] = {}
        if args.set in ("all", "commands"):
            path = data / f"commands_{lang}.tsv"
            if path.is_file():
                with path.open(encoding="utf-8") as handle_:
                    command_rows = parse_command_rows(handle_, source=str(path))
                commands = evaluate_commands(command_rows, lang)
                commands["data"] = str(path)
                results[lang]["commands"] = commands
            elif args.set == "commands":
                print(f"no command corpus at {path} (use --data DIR)", file=sys.stderr)
                return 2
        if args.set == "commands":
            continue
        path = data / f"utterances_{lang}.tsv"
        if not path.is_file():
            print(f"no evaluation set at {path} (use --data DIR)", file=sys.stderr)
            return 2
        with path.open(encoding="utf-8") as handle_:
            rows = parse_rows(handle_, source=str(path))
        result = evaluate_rows(
            rows,
            repeats=args.repeats,
            progress=lambda it, lang=lang: tqdm(
                it, desc=f"language {lang}", file=sys.stderr, leave=False
            ),
        )
        result["failures"] = [asdict(f) for f in result["failures"]]
        result["data"] = str(path)
        results[lang].update(result)
    if args.json:
        print(json.dumps(results, ensure_ascii=False, indent=2))
        return 0
    for lang, result in results.items():
        if "data" in result:
            _print_table(lang, result, show_failures=args.failures)
        if "commands" in result:
            _print_commands(lang, result["commands"], show_failures=args.failures)
    return 0


def _print_commands(lang: str, result: dict, *, show_failures: bool) -> None:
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


def _print_table(lang: str, result: dict, *, show_failures: bool) -> None:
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
