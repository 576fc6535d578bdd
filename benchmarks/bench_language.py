"""Benchmark of the language parser against a keyword-spotting baseline.

Baseline ("keywords"): whitespace tokens, lower case, Arabic diacritics
stripped (pyarabic) but no alef / taa marbuta normalisation, no clitic or
suffix removal and no grammar; each token is looked up among the exact seed
forms; the first verb / question / yes-no word gives the intent, a leading
demonstrative gives "teach", any slot word alone gives "answer"; the first
type, colour, shape, size and place words fill the slots. It is what a
simple command spotter does, and shows what normalisation, clitic removal
and the small grammar add.

Measured on the project's evaluation sets (evaluation/language), one core:

1. accuracy (intent, exact match of intent + slots) per language, ours vs baseline;
2. parse latency per utterance: median over utterances of the median of
   repeated runs, ours vs baseline, with the ratio;
3. building the seed lexicon (ours) vs building the baseline's dict;
4. parse latency on the household command corpus (commands_<lang>.tsv: open
   vocabulary, sequences, base motion): median and p99 over commands of the
   median of repeated runs.

Run: ``.venv/bin/python benchmarks/bench_language.py [SETS_DIR]``.
"""

from __future__ import annotations

import re
import statistics
import sys
import time
from pathlib import Path

import pyarabic.araby as araby

from teachbot.knowledge.vocabulary import SEED_VOCABULARY
from teachbot.language import Lexicon, parse
from teachbot.language.evaluate import SLOTS, parse_command_rows, parse_rows
from teachbot.types import Command, Intent, ObjectDescription

REPEATS = 7
_SPLIT = re.compile(r"[^\w']+")
_DEMONSTRATIVES = {"this", "that", "these", "هذا", "هذه", "ذلك", "تلك"}
_VERBS = {
    "look", "find", "bring", "grip", "release", "track", "describe", "learn", "put", "stop",
    "cancel",
}  # fmt: skip


def build_keywords() -> dict[str, list[tuple[str, str]]]:
    table: dict[str, list[tuple[str, str]]] = {}
    for entry in SEED_VOCABULARY:
        for form in (*entry.en, *entry.ar):
            if " " not in form:
                key = araby.strip_tashkeel(form).lower()
                table.setdefault(key, []).append((entry.concept, entry.kind))
    return table


def keyword_parse(text: str, table: dict[str, list[tuple[str, str]]]) -> Command:
    tokens = [t for t in _SPLIT.split(araby.strip_tashkeel(text).lower()) if t]
    obj = ObjectDescription()
    intent = None
    has_slot = False
    for index, token in enumerate(tokens):
        if index == 0 and token in _DEMONSTRATIVES:
            intent = Intent.TEACH
        for concept, kind in table.get(token, ()):
            if kind == "verb" and intent is None and concept in _VERBS:
                intent = Intent(concept)
            elif kind == "question" and intent is None and concept == "where":
                intent = Intent.WHERE
            elif kind == "question" and concept == "what" and intent is None:
                intent = Intent.WHAT
            elif kind == "question" and concept == "colour" and intent == Intent.WHAT:
                intent = Intent.WHAT_COLOUR
            elif kind == "answer" and intent is None:
                intent = Intent.YES if concept == "yes" else Intent.NO
            elif kind in ("type", "category") and obj.type is None and concept != "thing":
                obj.type, has_slot = concept, True
            elif kind == "colour" and obj.colour is None:
                obj.colour, has_slot = concept, True
            elif kind == "shape" and obj.shape is None:
                obj.shape, has_slot = concept, True
            elif kind == "size" and obj.size is None:
                obj.size, has_slot = concept, True
            elif kind == "place" and obj.place is None:
                obj.place, has_slot = concept, True
            elif kind == "function" and obj.function is None:
                obj.function, has_slot = concept, True
            else:
                continue
            break
    if intent is None:
        intent = Intent.ANSWER if has_slot else Intent.UNKNOWN
    return Command(text=text, language="en", intent=intent, object=obj)


def _slots(command: Command) -> dict[str, str | None]:
    obj = command.object
    return {
        "type": obj.type, "colour": obj.colour, "shape": obj.shape, "size": obj.size,
        "place": obj.place, "target_place": command.target_place, "function": obj.function,
    }  # fmt: skip


def _accuracy(rows, parser) -> tuple[float, float]:
    intent_ok = exact_ok = 0
    for row in rows:
        command = parser(row.utterance)
        ok_intent = command.intent.value == row.intent
        got = _slots(command)
        intent_ok += ok_intent
        exact_ok += ok_intent and all(got[s] == row.slots[s] for s in SLOTS)
    return intent_ok / len(rows), exact_ok / len(rows)


def _latency_ms(rows, parser) -> float:
    per_row = []
    for row in rows:
        runs = []
        for _ in range(REPEATS):
            start = time.perf_counter()
            parser(row.utterance)
            runs.append((time.perf_counter() - start) * 1000)
        per_row.append(statistics.median(runs))
    return statistics.median(per_row)


def _build_ms(builder) -> float:
    runs = []
    for _ in range(REPEATS):
        start = time.perf_counter()
        builder()
        runs.append((time.perf_counter() - start) * 1000)
    return statistics.median(runs)


def _row_ms(text: str, parser) -> float:
    runs = []
    for _ in range(REPEATS):
        start = time.perf_counter()
        parser(text)
        runs.append((time.perf_counter() - start) * 1000)
    return statistics.median(runs)


def main(argv: list[str]) -> int:
    sets = Path(argv[1]) if len(argv) > 1 else Path(__file__).resolve().parents[1] / "evaluation"
    if (sets / "language").is_dir():
        sets = sets / "language"
    lexicon = Lexicon()
    table = build_keywords()

    def ours(text: str) -> Command:
        return parse(text, lexicon)

    def baseline(text: str) -> Command:
        return keyword_parse(text, table)

    print(
        f"{'set':4} {'n':>4} {'ours intent':>11} {'base intent':>11} {'ours exact':>10} "
        f"{'base exact':>10} {'ours ms':>8} {'base ms':>8} {'ratio':>6}"
    )
    for lang in ("en", "ar"):
        path = sets / f"utterances_{lang}.tsv"
        rows = parse_rows(path.read_text(encoding="utf-8").splitlines(), source=str(path))
        ours_intent, ours_exact = _accuracy(rows, ours)
        base_intent, base_exact = _accuracy(rows, baseline)
        ours_ms = _latency_ms(rows, ours)
        base_ms = _latency_ms(rows, baseline)
        print(
            f"{lang:4} {len(rows):>4} {100 * ours_intent:>10.1f}% {100 * base_intent:>10.1f}% "
            f"{100 * ours_exact:>9.1f}% {100 * base_exact:>9.1f}% {ours_ms:>8.4f} "
            f"{base_ms:>8.4f} {ours_ms / base_ms:>6.1f}"
        )
    for lang in ("en", "ar"):
        path = sets / f"commands_{lang}.tsv"
        if not path.is_file():
            continue
        commands = parse_command_rows(path.read_text(encoding="utf-8").splitlines())
        per_row = sorted(_row_ms(row.utterance, ours) for row in commands)
        p99 = per_row[min(len(per_row) - 1, int(0.99 * len(per_row)))]
        print(
            f"commands {lang}: n {len(per_row)}, parse median {statistics.median(per_row):.4f} ms, "
            f"p99 {p99:.4f} ms, max {per_row[-1]:.4f} ms"
        )
    lex_ms = _build_ms(Lexicon)
    dict_ms = _build_ms(build_keywords)
    print(
        f"build: seed Lexicon {lex_ms:.2f} ms, keyword dict {dict_ms:.2f} ms, "
        f"ratio {lex_ms / dict_ms:.1f}"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
