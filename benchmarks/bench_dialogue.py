"""Dialogue turn latency: the whole turn (parse + session + SQLite store, demo
scene) against the bare parse call of the same utterance, in the same run.

Every conversation of the suite (``examples/dialogues/conversations/*.json``)
and every example script is replayed ``REPEATS`` times, each time on a fresh
SQLite file (learning turns write to it, so they are measured as often as
questions). The first pass warms caches (SQLAlchemy compiles a statement once
per engine, the lexicon loads its word lists) and is left out. Reported:
median and p99 per turn, for all turns and for the learning turns alone, and
the ratio to the bare parse.

Run: ``.venv/bin/python benchmarks/bench_dialogue.py`` (add ``--repeats N``).
"""

from __future__ import annotations

import argparse
import json
import statistics
import tempfile
import time
from pathlib import Path

from teachbot.agent.controller import Controller
from teachbot.language import Lexicon, parse

ROOT = Path(__file__).resolve().parents[1]
REPEATS = 5


def _conversations() -> list[list[str]]:
    out = []
    for path in sorted((ROOT / "examples" / "dialogues" / "conversations").glob("*.json")):
        out += [c["lines"] for c in json.loads(path.read_text(encoding="utf-8"))["conversations"]]
    for path in sorted((ROOT / "examples" / "dialogues").glob("*.txt")):
        lines = [line.strip() for line in path.read_text(encoding="utf-8").splitlines()]
        out.append([line for line in lines if line and not line.startswith("#")])
    return out


def _percentile(values: list[float], share: float) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, round(share * (len(ordered) - 1)))]


def _row(name: str, times: list[float]) -> str:
    return (
        f"| {name} | {len(times)} | {statistics.median(times):.2f} | "
        f"{_percentile(times, 0.99):.2f} |"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=REPEATS)
    args = parser.parse_args()
    conversations = _conversations()
    turns: list[float] = []
    learning: list[float] = []
    parses: list[float] = []
    cpu: list[float] = []  # process CPU time per turn: less skewed by other load
    learning_cpu: list[float] = []
    lexicon = Lexicon()
    with tempfile.TemporaryDirectory() as folder:
        for run in range(args.repeats + 1):
            for index, lines in enumerate(conversations):
                url = f"sqlite:///{folder}/r{run}_{index}.db"
                with Controller.open(url, scene="demo") as controller:
                    for line in lines:
                        language = "ar" if any("\u0600" <= c <= "\u06ff" for c in line) else "en"
                        start = time.perf_counter()
                        parse(line, lexicon, language=language)
                        parsed = (time.perf_counter() - start) * 1000.0
                        start, start_cpu = time.perf_counter(), time.process_time()
                        turn = controller.respond(line)
                        elapsed = (time.perf_counter() - start) * 1000.0
                        spent = (time.process_time() - start_cpu) * 1000.0
                        if run == 0:
                            continue  # warm-up pass
                        parses.append(parsed)
                        turns.append(elapsed)
                        cpu.append(spent)
                        if turn.learned:
                            learning.append(elapsed)
                            learning_cpu.append(spent)
    print(f"Dialogue turn latency ({len(conversations)} conversations x {args.repeats} runs)")
    print("| what | turns | median ms | p99 ms |")
    print("|---|---|---|---|")
    print(_row("bare parse (baseline)", parses))
    print(_row("whole turn", turns))
    print(_row("whole turn, CPU time", cpu))
    if learning:
        print(_row("learning turns", learning))
        print(_row("learning turns, CPU time", learning_cpu))
    ratio = statistics.median(turns) / statistics.median(parses)
    print(f"median whole turn / median bare parse = {ratio:.1f}x")
    try:
        import os

        print(f"load average during the run: {os.getloadavg()[0]:.1f}")
    except OSError:
        pass


if __name__ == "__main__":
    main()
