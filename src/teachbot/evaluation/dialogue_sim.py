"""Whole conversations in the simulator, judged by memory and ground truth (issues 9, 10).

Each conversation is built from the seeded scene (which objects perception
sees), typed to a :class:`~teachbot.agent.controller.Controller` opened on
``scene="sim"``, and judged afterwards on what the memory holds and on the
simulator's truth (what moved, where it ended) -- never on reply strings alone.
"""

from __future__ import annotations

import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

#: An object pushed further than this (metres) by a conversation is "displaced".
DISPLACED_M = 0.02
#: A brought object must end within this distance (metres, x-y) of the user place.
AT_USER_M = 0.25


@dataclass
class Outcome:
    """One conversation: its name, language, seed, whether it went right and why not."""

    name: str
    language: str
    seed: int
    ok: bool
    failures: list[str] = field(default_factory=list)
    #: Objects pushed > 2 cm that nobody asked to move (the agent's approach or views).
    displaced: dict[str, float] = field(default_factory=dict)
    replies: list[str] = field(default_factory=list)
    seconds: float = 0.0


def _unique(objects: list[Any]) -> Any | None:
    """An object whose colour and kind are both unique in view (unambiguous)."""
    for obj in sorted(objects, key=lambda o: abs(o.position[0] - 0.5)):
        if obj.kind is None or obj.colour is None:
            continue
        if (
            sum(o.colour == obj.colour for o in objects) == 1
            and sum(o.kind == obj.kind for o in objects) == 1
        ):
            return obj
    return None


def _truth_name(obj: Any, truth: dict) -> str | None:
    name = f"{obj.colour}_{obj.kind}"
    return name if name in truth["objects"] else None


class _Run:
    def __init__(self, controller: Any, outcome: Outcome) -> None:
        self.c = controller
        self.out = outcome
        self.moved: dict[str, float] = {}
        self.all_moved: dict[str, float] = {}
        self.asked_to_move: str | None = None

    def displaced(self, keep: str | None = None) -> dict[str, float]:
        return {n: d for n, d in self.all_moved.items() if n != keep and d > DISPLACED_M}

    def say(self, text: str) -> Any:
        turn = self.c.respond(text)
        truth = self.c.truth() or {"moved": {}, "held": None, "objects": {}}
        for name, d in truth["moved"].items():
            self.moved[name] = max(self.moved.get(name, 0.0), d)
            self.all_moved[name] = max(self.all_moved.get(name, 0.0), d)
        self.out.replies.append(f"> {text} | {turn.reply}")
        if turn.error:
            self.fail(f"internal error on {text!r}: {turn.error}")
        return turn, truth

    def fail(self, why: str) -> None:
        self.out.failures.append(why)

    def check(self, cond: bool, why: str) -> None:
        if not cond:
            self.fail(why)


def _kind_word(c: Any, obj: Any, language: str) -> str:
    concept = c.dialogue.view.kind_concept(obj) or obj.kind
    if language == "en":
        return obj.kind
    return c.store.word_for(concept, "ar") or obj.kind


def teach_and_bring(run: _Run) -> None:
    """Describe; teach one object (own views); ask what it is after moving; bring it."""
    c = run.c
    objects = c.perception.visible_objects()
    target = _unique(objects)
    if target is None:
        run.fail("no object of unique colour and kind in view")
        return
    truth0 = c.truth()
    turn, _ = run.say("describe the scene")
    for obj in objects:
        if obj.kind:
            run.check(obj.kind in turn.reply, f"describe does not name the {obj.kind}")
    concept = c.dialogue.view.kind_concept(target) or target.kind
    run.say(f"this is my {target.kind}")
    run.say("yes")
    taught = [o for o in c.store.objects(type=concept) if o.colour == target.colour]
    run.check(
        bool(taught) and bool(taught[0].appearance_ref),
        f"memory has no {target.colour} {concept} with an appearance",
    )
    others = [o for o in c.store.objects() if o.type == concept and o.colour != target.colour]
    run.check(not others, "another object got the label")
    turn, _ = run.say(f"what is this {target.colour} thing?")
    run.check(target.kind in turn.reply, f"'what is this' does not say {target.kind}")
    run.say("yes")
    name = _truth_name(target, truth0)
    before = {n: np.asarray(p) for n, p in c.truth()["objects"].items()}
    run.moved = {}
    run.asked_to_move = name
    turn, truth = run.say(f"bring the {target.colour} {target.kind}")
    if name is None:
        run.fail(f"{target.colour} {target.kind} is not in the scene's truth")
        return
    user = np.asarray([-0.70, 0.0])
    end = np.asarray(truth["objects"][name][:2])
    run.check(bool(turn.action and turn.action["ok"]), f"bring failed: {turn.reply}")
    run.check(
        float(np.linalg.norm(end - user)) < AT_USER_M,
        f"{name} ended at {end.round(2).tolist()}, not at the user",
    )
    del before


def absent_kind(run: _Run) -> None:
    """Ask for a kind that is not there: nothing moves, the reply names what is."""
    c = run.c
    objects = c.perception.visible_objects()
    seen_kinds = {o.kind for o in objects}
    from teachbot.robot.sim.scenes import KINDS

    absent = [k for k in KINDS if k not in seen_kinds and k != "mug"]
    obj = _unique(objects) or (objects[0] if objects else None)
    if obj is None or not absent:
        run.fail("nothing in view")
        return
    turn, truth = run.say(f"bring the {obj.colour} {absent[0]}")
    run.check(
        f"no {obj.colour} {absent[0]}" in turn.reply, f"does not say it sees none: {turn.reply}"
    )
    run.check(obj.kind in turn.reply, f"does not name the {obj.colour} {obj.kind}")
    run.check(turn.action is None, "an action was started")
    run.say("no")
    run.check(not run.moved and truth["held"] is None, f"something moved: {run.moved}")


def arabic_teach_where(run: _Run) -> None:
    """Arabic: teach one object, then ask where it is (أين)."""
    from teachbot.dialogue.phrasing import guess_gender

    c = run.c
    objects = c.perception.visible_objects()
    target = _unique(objects)
    if target is None:
        run.fail("no object of unique colour and kind in view")
        return
    word = _kind_word(c, target, "ar")
    this = "هذه" if guess_gender(word) == "f" else "هذا"
    run.say(f"{this} {word}")
    run.say("نعم")
    concept = c.dialogue.view.kind_concept(target) or target.kind
    taught = [o for o in c.store.objects(type=concept) if o.colour == target.colour]
    run.check(bool(taught), f"memory has no {target.colour} {concept}")
    # the definite form takes the article on every word: الكرة المصمتة
    definite = " ".join(w if w.startswith("ال") else "ال" + w for w in word.split())
    turn, _ = run.say(f"أين {definite}؟")
    run.check(definite in turn.reply and "لا أرى" not in turn.reply, f"أين: {turn.reply}")


CONVERSATIONS: dict[str, tuple[str, Callable[[_Run], None]]] = {
    "teach_and_bring": ("en", teach_and_bring),
    "absent_kind": ("en", absent_kind),
    "arabic_teach_where": ("ar", arabic_teach_where),
}


def run_conversation(name: str, seed: int, directory: str | Path | None = None) -> Outcome:
    """Run conversation ``name`` on a fresh memory in the simulated scene ``seed``."""
    from teachbot.agent.controller import Controller

    if name not in CONVERSATIONS:
        raise ValueError(f"unknown conversation {name!r}; known: {sorted(CONVERSATIONS)}")
    language, script = CONVERSATIONS[name]
    outcome = Outcome(name=name, language=language, seed=seed, ok=False)
    start = time.monotonic()
    with tempfile.TemporaryDirectory(dir=directory) as tmp:
        with Controller.open(f"sqlite:///{tmp}/memory.db", scene="sim", seed=seed) as c:
            c.truth()
            run = _Run(c, outcome)
            script(run)
            outcome.displaced = run.displaced(run.asked_to_move)
    outcome.ok = not outcome.failures and not outcome.displaced
    outcome.seconds = round(time.monotonic() - start, 1)
    return outcome


def suite(seeds: list[int], names: list[str] | None = None) -> list[Outcome]:
    """Every conversation over every seed."""
    return [run_conversation(n, s) for s in seeds for n in (names or list(CONVERSATIONS))]


#: Seeds the sim conversations were developed on; every other seed is held out.
TUNED_SEEDS: frozenset[int] = frozenset({0})


def parse_seeds(text: str) -> list[int]:
    """ "0-4" / "0,3,7" / "0-2,9" to a sorted list of seeds.

    Raises
    ------
    ValueError
        For anything else, saying what is accepted.
    """
    seeds: set[int] = set()
    try:
        for part in text.split(","):
            part = part.strip()
            if "-" in part:
                lo, hi = (int(v) for v in part.split("-", 1))
                if hi < lo:
                    raise ValueError
                seeds.update(range(lo, hi + 1))
            else:
                seeds.add(int(part))
    except ValueError:
        raise ValueError(
            f"--seeds must be like '0-4', '0,3,7' or '0-2,9' (non-negative integers); got {text!r}"
        ) from None
    if not seeds or min(seeds) < 0:
        raise ValueError(f"--seeds must name non-negative integers; got {text!r}")
    return sorted(seeds)


def summarise(outcomes: list[Outcome]) -> dict[str, Any]:
    """Share of conversations that went right per set (tuned / held out) and language,
    with and without the displacement judge, and the failures."""
    table: dict[str, dict[str, dict[str, Any]]] = {}
    for o in outcomes:
        part = "tuned" if o.seed in TUNED_SEEDS else "held_out"
        row = table.setdefault(part, {}).setdefault(
            o.language, {"conversations": 0, "right": 0, "right_dialogue": 0}
        )
        row["conversations"] += 1
        row["right"] += int(o.ok)
        row["right_dialogue"] += int(not o.failures)
    for part in table.values():
        for row in part.values():
            row["share"] = round(row["right"] / row["conversations"], 3)
            row["share_dialogue"] = round(row["right_dialogue"] / row["conversations"], 3)
    return {
        "sets": table,
        "seconds": round(sum(o.seconds for o in outcomes), 1),
        "failures": [
            {"seed": o.seed, "name": o.name, "failures": o.failures, "displaced": o.displaced}
            for o in outcomes
            if not o.ok
        ],
    }
