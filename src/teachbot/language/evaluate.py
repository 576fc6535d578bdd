"""Scoring the parser on a labelled utterance set (intent and slot accuracy, latency).

The sets live in ``evaluation/language/utterances_<lang>.tsv`` at the project
root: one utterance a row with its expected intent and slots, ``#`` lines
are comments. Reading the file is left to the caller
(:func:`parse_rows` takes its lines) so this module stays free of I/O.
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field

from teachbot.language.lexicon import Lexicon
from teachbot.language.parser import parse
from teachbot.types import Command

SLOTS = ("type", "colour", "shape", "size", "place", "target_place", "function")
COLUMNS = ("utterance", "intent", *SLOTS, "split")
SPLITS = (
    "dev",
    "test",
    "heldout",
    "heldout2",
    "heldout3",
    "heldout4",
    "heldout5",
    "heldout6",
    "followup",
)
"""dev: looked at while improving the parser; test: written with dev, not looked
at; heldout: written after freezing the parser, scored once, then looked at;
heldout2: written after a second freeze, scored once, not fixed for; heldout3:
written after a third freeze, scored once, then fixed; heldout4: written later,
scored once, then fixed; heldout5: written after a later change, scored
once, then fixed; heldout6: written after the session's final parser change,
scored once, never fixed for; followup: written with the follow-up fixes the
dialogue asked for (place chains, new words said to be a kind, shape questions),
looked at while fixing."""


@dataclass(frozen=True)
class LabelledUtterance:
    """One row of an evaluation set."""

    utterance: str
    intent: str
    slots: dict[str, str | None]
    split: str = "test"


def parse_rows(lines: Iterable[str], *, source: str = "<lines>") -> list[LabelledUtterance]:
    """Read TSV lines (header first, ``#`` comments skipped) into rows.

    Raises
    ------
    ValueError
        On a missing header or a row with the wrong number of fields,
        naming ``source`` and the line number.
    """
    rows: list[LabelledUtterance] = []
    header: list[str] | None = None
    for number, raw in enumerate(lines, start=1):
        line = raw.rstrip("\n").rstrip("\r")
        if not line.strip() or line.startswith("#"):
            continue
        fields_ = line.split("\t")
        if header is None:
            header = fields_
            missing = [c for c in ("utterance", "intent") if c not in header]
            if missing:
                raise ValueError(f"{source}:{number}: header lacks {missing}; got {header}")
            continue
        if len(fields_) != len(header):
            raise ValueError(
                f"{source}:{number}: expected {len(header)} tab-separated fields "
                f"({', '.join(header)}), got {len(fields_)}"
            )
        record = dict(zip(header, fields_, strict=True))
        slots = {s: (record.get(s) or None) for s in SLOTS}
        rows.append(
            LabelledUtterance(
                record["utterance"], record["intent"], slots, record.get("split") or "test"
            )
        )
    if header is None:
        raise ValueError(f"{source}: no header line found")
    return rows


def command_slots(command: Command) -> dict[str, str | None]:
    """The evaluated slots of a parsed command."""
    obj = command.object
    return {
        "type": obj.type,
        "colour": obj.colour,
        "shape": obj.shape,
        "size": obj.size,
        "place": obj.place,
        "target_place": command.target_place,
        "function": obj.function,
    }


@dataclass
class Score:
    """Accuracy figures of one set (or one split of it)."""

    n: int = 0
    intent_correct: int = 0
    exact_correct: int = 0
    slot_correct: dict[str, int] = field(default_factory=lambda: dict.fromkeys(SLOTS, 0))
    slot_active: dict[str, int] = field(default_factory=lambda: dict.fromkeys(SLOTS, 0))
    slot_active_correct: dict[str, int] = field(default_factory=lambda: dict.fromkeys(SLOTS, 0))

    def add(self, expected: LabelledUtterance, command: Command) -> bool:
        got = command_slots(command)
        self.n += 1
        intent_ok = command.intent.value == expected.intent
        self.intent_correct += intent_ok
        all_ok = intent_ok
        for slot in SLOTS:
            ok = got[slot] == expected.slots[slot]
            self.slot_correct[slot] += ok
            if got[slot] is not None or expected.slots[slot] is not None:
                self.slot_active[slot] += 1
                self.slot_active_correct[slot] += ok
            all_ok = all_ok and ok
        self.exact_correct += all_ok
        return all_ok

    def as_dict(self) -> dict[str, object]:
        def ratio(a: int, b: int) -> float | None:
            return round(a / b, 4) if b else None

        return {
            "n": self.n,
            "intent_accuracy": ratio(self.intent_correct, self.n),
            "exact_match": ratio(self.exact_correct, self.n),
            "slot_accuracy": {s: ratio(self.slot_correct[s], self.n) for s in SLOTS},
            "slot_accuracy_where_set": {
                s: ratio(self.slot_active_correct[s], self.slot_active[s]) for s in SLOTS
            },
            "slot_rows_set": dict(self.slot_active),
        }


@dataclass
class Failure:
    utterance: str
    split: str
    expected_intent: str
    got_intent: str
    expected_slots: dict[str, str | None]
    got_slots: dict[str, str | None]


def evaluate_rows(
    rows: list[LabelledUtterance],
    *,
    lexicon: Lexicon | None = None,
    repeats: int = 5,
    progress: Callable[[Iterable], Iterable] | None = None,
) -> dict[str, object]:
    """Parse every row, score it, and time it.

    Parameters
    ----------
    rows : list of LabelledUtterance
    lexicon : Lexicon, optional
        Seed lexicon by default.
    repeats : int
        Each utterance is parsed this many times; the latency of a row is
        the median of its runs.
    progress : callable, optional
        Wraps the row iterable (e.g. ``tqdm``).

    Returns
    -------
    dict
        ``{"all": Score dict, "dev": ..., "test": ..., "heldout": ...,
        "heldout2": ..., "latency_ms": {...}, "failures": [Failure, ...]}``
        (one Score dict per split of :data:`SPLITS` and any other split found).
    """
    if repeats < 1:
        raise ValueError(f"repeats must be >= 1, got {repeats}")
    lexicon = lexicon if lexicon is not None else Lexicon()
    scores = {"all": Score()}
    for split in SPLITS:
        scores[split] = Score()
    latencies: list[float] = []
    failures: list[Failure] = []
    iterable = progress(rows) if progress else rows
    for row in iterable:
        times = []
        command = None
        for _ in range(repeats):
            start = time.perf_counter()
            command = parse(row.utterance, lexicon)
            times.append((time.perf_counter() - start) * 1000.0)
        assert command is not None
        latencies.append(statistics.median(times))
        ok = scores["all"].add(row, command)
        scores.setdefault(row.split, Score()).add(row, command)
        if not ok:
            failures.append(
                Failure(
                    row.utterance,
                    row.split,
                    row.intent,
                    command.intent.value,
                    row.slots,
                    command_slots(command),
                )
            )
    ordered = sorted(latencies)
    latency = {
        "median": round(statistics.median(ordered), 4) if ordered else None,
        "p95": round(ordered[min(len(ordered) - 1, int(0.95 * len(ordered)))], 4)
        if ordered
        else None,
        "max": round(ordered[-1], 4) if ordered else None,
    }
    return {
        **{name: score.as_dict() for name, score in scores.items()},
        "latency_ms": latency,
        "failures": failures,
    }
