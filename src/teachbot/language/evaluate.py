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
from teachbot.language.parsing import parse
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


# -- the household command corpus (issue 9 section 7) --------------------------------
COMMAND_SPLITS = ("tune", "heldout", "heldout2", "heldout3")
"""tune: looked at while improving the parser; heldout: other templates, other
objects and other places, written at the same time, never tuned on; heldout2:
a third template, object and place set written after the first round of parser
changes; heldout and heldout2 were scored once, then their failures were looked
at and fixed for; heldout3: a fourth set written after those fixes, scored once
and never fixed for (evaluation/language/make_commands.py)."""


@dataclass(frozen=True)
class CommandRow:
    """One row of ``commands_<lang>.tsv``: intent steps, head noun and place."""

    utterance: str
    intent: str
    object: str
    place: str
    place_word: str
    split: str


def parse_command_rows(lines: Iterable[str], *, source: str = "<lines>") -> list[CommandRow]:
    """Read a command corpus (TSV, header first, ``#`` comments skipped).

    Raises
    ------
    ValueError
        On a missing header column or a row with the wrong number of fields.
    """
    columns = ("utterance", "intent", "object", "place", "place_word", "split")
    rows: list[CommandRow] = []
    header: list[str] | None = None
    for number, raw in enumerate(lines, start=1):
        line = raw.rstrip("\r\n")
        if not line.strip() or line.startswith("#"):
            continue
        values = line.split("\t")
        if header is None:
            missing = [c for c in columns if c not in values]
            if missing:
                raise ValueError(f"{source}:{number}: header lacks {missing}; got {values}")
            header = values
            continue
        if len(values) != len(header):
            raise ValueError(
                f"{source}:{number}: expected {len(header)} tab-separated fields "
                f"({', '.join(header)}), got {len(values)}"
            )
        record = dict(zip(header, values, strict=True))
        rows.append(CommandRow(*(record[c] for c in columns)))
    if header is None:
        raise ValueError(f"{source}: no header line found")
    return rows


def _noun_key(word: str | None) -> str:
    """A head noun compared without case, Arabic spelling variants or the article."""
    if not word:
        return ""
    from teachbot.language import arabic

    if arabic.ARABIC_LETTER.search(word):
        first, *rest = word.split()
        return " ".join([arabic.normalise(arabic.head_word(first)), *map(arabic.normalise, rest)])
    return " ".join(word.casefold().split())


def command_intent(command: Command) -> str:
    """The intents of a command's steps joined by ">" ("drive>grip")."""
    return ">".join(step.intent.value for step in command.steps())


def command_head_noun(command: Command) -> str | None:
    """The user's head noun of the object acted on: that of the last step that has one."""
    words = [s.object.word for s in command.steps() if s.object.word]
    return words[-1] if words else None


def command_place(command: Command) -> str | None:
    """The place a command names: where to go first (a sequence), else the target
    place, else where the object is."""
    steps = command.steps()
    first = steps[0]
    if len(steps) > 1 and first.target_place:
        return first.target_place
    for step in steps:
        if step.target_place or step.object.place:
            return step.target_place or step.object.place
    return None


def place_matches(got: str | None, row: CommandRow, lexicon: Lexicon, language: str) -> bool:
    """Whether a parsed place is the row's place: the same id, or the user's own
    place word (open vocabulary), or a concept named by that very word (خزانة is
    both closet and cupboard: a translation ambiguity, not a parsing error)."""
    if not row.place:
        return got is None
    if got is None:
        return False
    if got == row.place or _noun_key(got) == _noun_key(row.place_word):
        return True
    forms = lexicon.entry(got)
    if forms is None:
        return False
    said = _noun_key(row.place_word)
    return any(_noun_key(f) == said for f in (forms.en if language == "en" else forms.ar))


@dataclass
class CommandScore:
    """Intent, head-noun and place accuracy of one split."""

    n: int = 0
    intent: int = 0
    object: int = 0
    place: int = 0
    all_three: int = 0

    def as_dict(self) -> dict[str, object]:
        def ratio(a: int) -> float | None:
            return round(a / self.n, 4) if self.n else None

        return {
            "n": self.n,
            "intent_accuracy": ratio(self.intent),
            "object_accuracy": ratio(self.object),
            "place_accuracy": ratio(self.place),
            "all_three": ratio(self.all_three),
        }


def evaluate_commands(
    rows: list[CommandRow],
    language: str,
    *,
    lexicon: Lexicon | None = None,
    progress: Callable[[Iterable], Iterable] | None = None,
) -> dict[str, object]:
    """Parse and score every row of a command corpus.

    Each row is scored on the intent steps (exact), the head noun (the user's
    own word, :func:`command_head_noun`; an empty label must give none) and
    the place (:func:`place_matches`; an empty label must give none).

    Returns
    -------
    dict
        ``{"all": ..., "tune": ..., "heldout": ..., "latency_ms": {...},
        "failures": [dict, ...]}``.
    """
    lexicon = lexicon if lexicon is not None else Lexicon()
    scores: dict[str, CommandScore] = {"all": CommandScore()}
    scores.update({s: CommandScore() for s in COMMAND_SPLITS})
    failures: list[dict[str, object]] = []
    latencies: list[float] = []
    for row in progress(rows) if progress else rows:
        start = time.perf_counter()
        command = parse(row.utterance, lexicon, language=language)
        latencies.append((time.perf_counter() - start) * 1000.0)
        intent = command_intent(command)
        noun = command_head_noun(command)
        place = command_place(command)
        ok = (
            intent == row.intent,
            _noun_key(noun) == _noun_key(row.object),
            place_matches(place, row, lexicon, language),
        )
        for key in ("all", row.split):
            score = scores.setdefault(key, CommandScore())
            score.n += 1
            score.intent += ok[0]
            score.object += ok[1]
            score.place += ok[2]
            score.all_three += all(ok)
        if not all(ok):
            failures.append(
                {
                    "utterance": row.utterance,
                    "split": row.split,
                    "expected": [row.intent, row.object, row.place],
                    "got": [intent, noun, place],
                }
            )
    ordered = sorted(latencies)
    return {
        **{k: v.as_dict() for k, v in scores.items()},
        "latency_ms": {
            "median": round(statistics.median(ordered), 4) if ordered else None,
            "p95": round(ordered[min(len(ordered) - 1, int(0.95 * len(ordered)))], 4)
            if ordered
            else None,
        },
        "failures": failures,
    }
