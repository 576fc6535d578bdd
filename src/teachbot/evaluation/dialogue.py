"""``teachbot evaluate dialogue``: reply latency per turn and the seed 000 learning test.

Runs the example dialogues (``examples/dialogues/*.txt``) through the full
:class:`~teachbot.agent.controller.Controller` (parser, dialogue FSM, SQLite
knowledge store in a temporary file, WAL mode; scripted demo scene; no
speech) and times every ``respond`` call. Each script is run ``--repeats``
times, each time with a fresh database, so learning turns (writes) are
measured as often as questions (reads).

It runs the conversation suite (issue 9): whole conversations in English
and Arabic (``examples/dialogues/conversations/tuned.json``, the ones the
dialogue was fixed against, and ``held_out.json``, never tuned on), each
checked in the memory afterwards (which object got which label or place)
and in its replies, and reports the share that goes right per language.

It also runs the seed 000 learning test: a command the robot cannot carry
out, the learning dialogue, then the same command again -- in the same
session and after a restart on the same database file -- and counts how often
the command works afterwards.
"""

from __future__ import annotations

import json
import statistics
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from teachbot.config import Settings
from teachbot.evaluation.progress import Progress, Steps

_PROJECT_ROOT = Path(__file__).resolve().parents[4]
DEFAULT_SCRIPTS = Path("examples") / "dialogues"
CONVERSATION_SETS = ("tuned", "held_out")
#: Words a reply uses to claim an action happened (never after a failed one).
CLAIMS = ("Here is", "I am holding", "I put", "I let", "I would", "I am pointing", "كنت سأ")
TARGET_MS = 20.0

# evaluate_dialogue (and evaluate_dialogue_sim) measure and return a report;
# teachbot.interfaces.evaluate.dialogue parses the options and prints (issue 11 §1).

#: (language, setup utterances that teach, the command to repeat, what a working reply contains).
#: The demo scene imagines its actions, and a working reply says so ("I would bring ...").
LEARNING_TESTS: tuple[tuple[str, tuple[str, ...], str, str], ...] = (
    ("en", ("bring the zorb", "a ball"), "bring the zorb", "I would bring the zorb"),
    ("en", ("where is the ball?", "in the kitchen"), "where is the ball?", "kitchen"),
    (
        "en",
        ("what is this yellow triangle?", "a gizmo", "a toy", "no"),
        "find the gizmo",
        "point at",
    ),
    (
        "en",
        ("find the wug", "I don't know", "an animal", "blue", "square", "no"),
        "find the wug",
        "point at",
    ),
    ("en", ("learn", "this is a blue cube", "yes"), "what is this blue square?", "cube"),
    ("ar", ("أحضر الزورب", "كرة"), "أحضر الزورب", "كنت سأحضر الزورب"),
    ("ar", ("أين الكرة؟", "في المطبخ"), "أين الكرة؟", "المطبخ"),
    ("ar", ("ما هذا المثلث الأصفر؟", "لعبة"), "ما هذا المثلث الأصفر؟", "لعبة"),
)


def _scripts_dir(arg: Path | None) -> Path:
    if arg is not None:
        return arg
    if DEFAULT_SCRIPTS.is_dir():
        return DEFAULT_SCRIPTS
    return _PROJECT_ROOT / DEFAULT_SCRIPTS


def _lines(path: Path) -> list[str]:
    return [
        line.strip()
        for line in path.read_text(encoding="utf-8").splitlines()
        if line.strip() and not line.strip().startswith("#")
    ]


def _percentile(values: list[float], share: float) -> float:
    ordered = sorted(values)
    index = min(len(ordered) - 1, max(0, round(share * (len(ordered) - 1))))
    return ordered[index]


def _summary(times_ms: list[float]) -> dict[str, float]:
    return {
        "turns": len(times_ms),
        "median_ms": round(statistics.median(times_ms), 2),
        "p95_ms": round(_percentile(times_ms, 0.95), 2),
        "max_ms": round(max(times_ms), 2),
        "within_target": round(sum(t <= TARGET_MS for t in times_ms) / len(times_ms), 3),
    }


def measure_latency(scripts: list[Path], *, repeats: int,
                    progress: Steps | None = None) -> dict[str, dict]:
    """Per-language latency summaries over ``repeats`` runs of each script (``progress``
    counts the turns)."""
    from teachbot.agent.controller import Controller

    per_language: dict[str, list[float]] = {}
    learning_turns: list[float] = []
    errors = 0
    with tempfile.TemporaryDirectory() as folder:
        for run in range(repeats):
            for script in scripts:
                url = f"sqlite:///{folder}/run{run}_{script.stem}.db"
                with Controller.open(url, scene="demo") as controller:
                    for line in _lines(script):
                        start = time.perf_counter()
                        turn = controller.respond(line)
                        elapsed = (time.perf_counter() - start) * 1000.0
                        per_language.setdefault(turn.language, []).append(elapsed)
                        if turn.learned:
                            learning_turns.append(elapsed)
                        errors += turn.error is not None
                        if progress is not None:
                            progress.update(1)
    result = {lang: _summary(times) for lang, times in sorted(per_language.items())}
    result["all"] = _summary([t for times in per_language.values() for t in times])
    if learning_turns:
        result["learning_turns"] = _summary(learning_turns)
    result["all"]["internal_errors"] = errors
    return result


def warm_session(cycles: int = 40) -> dict[str, dict]:
    """One long session on one database: ``cycles`` times a new word ("bring the
    zorbNN" -> the robot asks) and its meaning ("a ball" -> stores the synonym,
    then fetches). Times the question turns and the learning turns after the
    first five cycles (SQLAlchemy compiles each statement once per engine)."""
    from teachbot.agent.controller import Controller

    ask: list[float] = []
    learn: list[float] = []
    with tempfile.TemporaryDirectory() as folder:
        with Controller.open(f"sqlite:///{folder}/warm.db", scene="demo") as controller:
            for i in range(cycles):
                word = "zorb" + chr(97 + i % 26) + chr(97 + i // 26 % 26)
                for text, bucket in ((f"bring the {word}", ask), ("a ball", learn)):
                    start = time.perf_counter()
                    controller.respond(text)
                    if i >= 5:
                        bucket.append((time.perf_counter() - start) * 1000.0)
    return {"question_turns": _summary(ask), "learning_turns": _summary(learn)}


def learning_test() -> dict[str, object]:
    """The seed 000 test: the same command works after the learning dialogue."""
    from teachbot.agent.controller import Controller

    rows = []
    with tempfile.TemporaryDirectory() as folder:
        for index, (lang, setup, command, expect) in enumerate(LEARNING_TESTS):
            url = f"sqlite:///{folder}/learn{index}.db"
            with Controller.open(url, scene="demo") as controller:
                before = controller.respond(command).reply
                controller.respond("cancel" if lang == "en" else "ألغ")
                for line in setup:
                    controller.respond(line)
                same_session = controller.respond(command).reply
            with Controller.open(url, scene="demo") as controller:
                after_restart = controller.respond(command).reply
            rows.append(
                {
                    "language": lang,
                    "command": command,
                    "before": before,
                    "worked_before": expect in before,
                    "same_session": expect in same_session,
                    "after_restart": expect in after_restart,
                    "reply_after_restart": after_restart,
                }
            )
    return {
        "cases": len(rows),
        "worked_before": sum(r["worked_before"] for r in rows),
        "same_session": sum(r["same_session"] for r in rows),
        "after_restart": sum(r["after_restart"] for r in rows),
        "rows": rows,
    }


def _conversation_failures(convo: dict, turns: list, store: object) -> list[str]:
    """Why one conversation went wrong (empty when it went right)."""
    problems = []
    for turn in turns:
        if turn.error:
            problems.append(f"internal error on {turn.utterance!r}")
        action = turn.action
        if action and not action["ok"] and any(c in turn.reply for c in CLAIMS):
            problems.append(f"claims a failed action: {turn.reply!r}")
        if action and action["ok"] and action["imagined"]:
            if "imagined" not in turn.reply and "متخيل" not in turn.reply:
                problems.append(f"imagined action told as real: {turn.reply!r}")
    objects = store.objects()  # type: ignore[attr-defined]
    for spec, expected in convo.get("labels", {}).items():
        colour, shape = spec.split()
        got = {o.type for o in objects if o.colour == colour and o.shape == shape}
        if got != set(expected):
            problems.append(f"{spec} labelled {sorted(got)}, expected {sorted(expected)}")
    places = {o.type: o.place for o in objects if o.place}
    for label, place in convo.get("places", {}).items():
        if places.get(label) != place:
            problems.append(f"{label} at {places.get(label)}, expected {place}")
    for label in convo.get("no_place", []):
        if label in places:
            problems.append(f"{label} got a place ({places[label]}) nobody gave it")
    for index, text in convo.get("contains", []):
        if text not in turns[index].reply:
            problems.append(f"turn {index} reply {turns[index].reply!r} lacks {text!r}")
    for index, text in convo.get("absent", []):
        if text in turns[index].reply:
            problems.append(f"turn {index} reply {turns[index].reply!r} has {text!r}")
    return problems


def conversation_suite(folder: Path | None = None) -> dict[str, dict]:
    """Share of conversations that go right, per set (tuned / held out) and language."""
    from teachbot.agent.controller import Controller

    folder = folder or _scripts_dir(None) / "conversations"
    report: dict[str, dict] = {}
    with tempfile.TemporaryDirectory() as tmp:
        for name in CONVERSATION_SETS:
            path = folder / f"{name}.json"
            if not path.is_file():
                continue
            convos = json.loads(path.read_text(encoding="utf-8"))["conversations"]
            rows = []
            for index, convo in enumerate(convos):
                url = f"sqlite:///{tmp}/{name}{index}.db"
                with Controller.open(url, scene="demo") as controller:
                    turns = [controller.respond(line) for line in convo["lines"]]
                    problems = _conversation_failures(convo, turns, controller.store)
                rows.append(
                    {"language": convo["language"], "lines": convo["lines"], "problems": problems}
                )
            per_language: dict[str, dict] = {}
            for lang in sorted({r["language"] for r in rows}):
                mine = [r for r in rows if r["language"] == lang]
                right = sum(not r["problems"] for r in mine)
                per_language[lang] = {
                    "conversations": len(mine),
                    "right": right,
                    "share": round(right / len(mine), 3),
                }
            report[name] = {"per_language": per_language, "rows": rows}
    return report


@dataclass(frozen=True)
class DialogueParams:
    """What ``evaluate dialogue`` runs.

    Parameters
    ----------
    scripts : Path or None
        Folder of dialogue scripts ``*.txt`` (and ``conversations/``); None: the
        project's ``examples/dialogues``.
    repeats : int
        Runs of each script, a fresh database each (>= 1).
    sim : bool
        Instead: whole conversations in the simulator over ``seeds``.
    seeds : tuple of int
        Scene seeds for ``sim`` (seed 0 tuned, the rest held out).
    """

    scripts: Path | None = None
    repeats: int = 5
    sim: bool = False
    seeds: tuple[int, ...] = (0, 1, 2, 3, 4)

    def __post_init__(self) -> None:
        if isinstance(self.repeats, bool) or not isinstance(self.repeats, int) \
                or self.repeats < 1:
            raise ValueError(f"--repeats must be >= 1, got {self.repeats}")
        if self.sim and not self.seeds:
            raise ValueError("seeds must name at least one scene seed")


@dataclass(frozen=True)
class DialogueReport:
    """Reply latency per language, the long session, the learning test and the
    conversation suite (the dicts of :func:`measure_latency`, :func:`warm_session`,
    :func:`learning_test`, :func:`conversation_suite`)."""

    scripts: int
    repeats: int
    latency: dict[str, Any]
    warm_session: dict[str, Any]
    learning_test: dict[str, Any]
    conversations: dict[str, Any]

    def to_dict(self) -> dict[str, Any]:
        """The ``--json`` object: latency, warm_session, learning_test, conversations."""
        return {"latency": self.latency, "warm_session": self.warm_session,
                "learning_test": self.learning_test, "conversations": self.conversations}


@dataclass(frozen=True)
class DialogueSimReport:
    """The simulator conversation suite as :func:`dialogue_sim.summarise` gives it
    (``sets`` per part and language, ``failures``, ``seconds``)."""

    figures: dict[str, Any] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        """The ``--json`` object of ``--sim``."""
        return self.figures


def evaluate_dialogue(params: DialogueParams, settings: Settings | None = None, *,
                      progress: Progress | None = None) -> DialogueReport:
    """Time the example dialogues, run the long session, the learning test and the
    conversation suite (``params.sim`` is for :func:`evaluate_dialogue_sim`).

    Parameters
    ----------
    params : DialogueParams
    settings : Settings, optional
        Not read (a demo scene and temporary databases); taken like every area's.
    progress : callable, optional
        ``progress(stage, done, total)`` per turn timed, stage ``"turns"``.

    Returns
    -------
    DialogueReport

    Raises
    ------
    ValueError
        The folder holds no ``*.txt`` script.
    """
    folder = _scripts_dir(params.scripts)
    scripts = sorted(folder.glob("*.txt"))
    if not scripts:
        raise ValueError(f"no dialogue scripts (*.txt) in {folder} (use --scripts DIR)")
    total = params.repeats * sum(len(_lines(s)) for s in scripts)
    latency = measure_latency(scripts, repeats=params.repeats,
                              progress=Steps("turns", total, progress))
    return DialogueReport(scripts=len(scripts), repeats=params.repeats, latency=latency,
                          warm_session=warm_session(), learning_test=learning_test(),
                          conversations=conversation_suite(folder / "conversations"))


def evaluate_dialogue_sim(params: DialogueParams, settings: Settings | None = None, *,
                          progress: Progress | None = None) -> DialogueSimReport:
    """Whole conversations in the simulator over ``params.seeds``, judged by memory and
    ground truth (:mod:`teachbot.evaluation.dialogue_sim`).

    Parameters
    ----------
    params : DialogueParams
    settings : Settings, optional
        Not read; taken like every area's.
    progress : callable, optional
        ``progress(stage, done, total)`` per conversation, stage ``"conversations"``.

    Returns
    -------
    DialogueSimReport
    """
    from teachbot.evaluation import dialogue_sim

    names = list(dialogue_sim.CONVERSATIONS)
    steps = Steps("conversations", len(params.seeds) * len(names), progress)
    outcomes = []
    for seed in params.seeds:
        for name in names:
            outcomes.append(dialogue_sim.run_conversation(name, seed))
            steps.update()
    return DialogueSimReport(dialogue_sim.summarise(outcomes))


def parse_sim_seeds(text: str) -> tuple[int, ...]:
    """``--seeds`` of ``--sim`` (``'0-4'``, ``'0,3,7'``); ValueError says what is accepted."""
    from teachbot.evaluation import dialogue_sim

    return tuple(dialogue_sim.parse_seeds(text))
