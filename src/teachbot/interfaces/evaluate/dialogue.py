"""``teachbot evaluate dialogue``: options -> :class:`DialogueParams` -> the report,
printed."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from teachbot.config import Settings
from teachbot.evaluation.dialogue import (
    TARGET_MS,
    DialogueParams,
    DialogueReport,
    DialogueSimReport,
    evaluate_dialogue,
    evaluate_dialogue_sim,
    parse_sim_seeds,
)
from teachbot.interfaces.evaluate._progress import Bars


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "dialogue",
        help="reply latency per dialogue turn and the 'same command after learning' test",
        description="Time every turn of the example dialogues through the full controller "
        "(parser + dialogue + SQLite store, demo scene, no speech; target <= 20 ms a turn) "
        "and run the seed 000 learning test: after a learning dialogue, the same command "
        "works, in the same session and after a restart on the same database file.",
    )
    parser.add_argument(
        "--scripts",
        type=Path,
        default=None,
        help="folder of dialogue scripts *.txt (default: examples/dialogues of the project)",
    )
    parser.add_argument(
        "--repeats",
        type=int,
        default=DialogueParams.repeats,
        help="runs of each script, fresh database each (default 5)",
    )
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument(
        "--sim",
        action="store_true",
        help="instead: whole conversations in the simulator over --seeds, judged by memory "
        "and ground truth (seed 0 tuned, the rest held out)",
    )
    parser.add_argument(
        "--seeds", default="0-4", help="scene seeds for --sim: '0-4', '0,3,7' (default 0-4)"
    )
    parser.set_defaults(func=run)


def run(args: argparse.Namespace, settings: Settings) -> int:
    if args.sim:
        try:
            seeds = parse_sim_seeds(args.seeds)
        except ValueError as exc:
            print(exc, file=sys.stderr)
            return 2
        sim_report = evaluate_dialogue_sim(
            DialogueParams(sim=True, seeds=seeds),  # --repeats is not used by --sim
            settings, progress=Bars("conversation"))
        if args.json:
            print(json.dumps(sim_report.to_dict(), ensure_ascii=False))
        else:
            print_sim(sim_report)
        return 0
    report = evaluate_dialogue(DialogueParams(scripts=args.scripts, repeats=args.repeats),
                               settings, progress=Bars("turn"))
    if args.json:
        print(json.dumps(report.to_dict(), ensure_ascii=False))
    else:
        print_tables(report)
    return 0


def print_sim(sim_report: DialogueSimReport) -> None:
    report = sim_report.figures
    print("Conversations in the simulator (memory and ground truth checked afterwards)")
    print(
        "| set | language | conversations | right (all judges) | share | right without "
        "the displacement judge | share |"
    )
    print("|---|---|---|---|---|---|---|")
    for part, langs in report["sets"].items():
        for lang, row in langs.items():
            print(
                f"| {part} | {lang} | {row['conversations']} | {row['right']} | "
                f"{row['share']:.2f} | {row['right_dialogue']} | {row['share_dialogue']:.2f} |"
            )
    for fail in report["failures"]:
        print(
            f"  [seed {fail['seed']} {fail['name']}] {fail['failures']} displaced "
            f"{fail['displaced']}"
        )
    print(f"{report['seconds']} s")


def print_tables(report: DialogueReport) -> None:
    suite, latency = report.conversations, report.latency
    warm, learning = report.warm_session, report.learning_test
    print("Conversation suite (issue 9: whole conversations, memory checked afterwards)")
    print("| set | language | conversations | right | share |")
    print("|---|---|---|---|---|")
    for name, part in suite.items():
        for lang, row in part["per_language"].items():
            print(
                f"| {name} | {lang} | {row['conversations']} | {row['right']} | "
                f"{row['share']:.2f} |"
            )
    for name, part in suite.items():
        for row in part["rows"]:
            if row["problems"]:
                print(f"  [{name} FAIL] {row['language']} {row['lines']}: {row['problems'][0]}")
    print()
    print(
        f"Reply latency per turn ({report.scripts} scripts x {report.repeats} runs, "
        f"target <= {TARGET_MS:g} ms)"
    )
    print("| set | turns | median ms | p95 ms | max ms | share <= 20 ms |")
    print("|---|---|---|---|---|---|")
    for name, row in latency.items():
        print(
            f"| {name} | {row['turns']} | {row['median_ms']} | {row['p95_ms']} | "
            f"{row['max_ms']} | {row['within_target']:.3f} |"
        )
    print(f"internal errors: {latency['all']['internal_errors']}")
    print()
    print("One long session (new word, then its meaning, 40 times; first 5 left out)")
    print("| turns | n | median ms | p95 ms | max ms | share <= 20 ms |")
    print("|---|---|---|---|---|---|")
    for name, row in warm.items():
        print(
            f"| {name} | {row['turns']} | {row['median_ms']} | {row['p95_ms']} | "
            f"{row['max_ms']} | {row['within_target']:.3f} |"
        )
    print()
    print("Learning test (seed 000: the same command works after the learning dialogue)")
    print(
        f"cases {learning['cases']}: worked before {learning['worked_before']}, "
        f"same session {learning['same_session']}, after restart {learning['after_restart']}"
    )
    for row in learning["rows"]:  # type: ignore[union-attr]
        mark = "ok" if row["same_session"] and row["after_restart"] else "FAIL"
        print(f"  [{mark}] {row['language']} {row['command']!r} -> {row['reply_after_restart']}")
