"""The cancel token: set from another thread, seen between a skill's phases
and at the robot's clock; the skill ends with the cause "cancelled"."""

from __future__ import annotations

import threading
from dataclasses import dataclass, field

import pytest

from teachbot.agent.cancel import Cancelled, CancelToken, active, check_cancelled, watching
from teachbot.agent.skills.run import SkillRun, run_phases


class Clock:
    """A robot seam: only ``time`` and ``stop`` (what SkillRun needs)."""

    def __init__(self) -> None:
        self.time = 0.0
        self.stops = 0

    def stop(self) -> None:
        self.stops += 1


@dataclass
class Outcome:
    phases: list = field(default_factory=list)
    failure_cause: str | None = None
    sim_seconds: float = 0.0
    wall_seconds: float = 0.0


@dataclass
class Ctx:
    run: SkillRun
    outcome: Outcome
    done: list = field(default_factory=list)


def _ctx() -> Ctx:
    outcome = Outcome()
    return Ctx(SkillRun(Clock(), outcome), outcome)


def test_a_token_set_on_another_thread_is_seen_and_cleared():
    token = CancelToken()
    assert not token.is_set()
    threading.Thread(target=token.cancel, args=("page",)).start()
    assert token.wait(5.0)
    with pytest.raises(Cancelled, match="page"):
        token.check()
    token.clear()
    token.check()  # no longer raises
    assert token.reason is None


def test_the_active_token_is_per_block_and_per_thread():
    token = CancelToken()
    token.cancel()
    check_cancelled()  # no active token: nothing happens
    seen = []
    with watching(token):
        assert active() is token
        worker = threading.Thread(target=lambda: seen.append(active()))
        worker.start()
        worker.join()
        with pytest.raises(Cancelled):
            check_cancelled()
    assert active() is None and seen == [None]


def test_run_phases_stops_between_phases_with_cause_cancelled():
    token = CancelToken()
    ctx = _ctx()
    phases = (("one", lambda c: (c.done.append(1), token.cancel()), None),
              ("two", lambda c: c.done.append(2), None))
    with watching(token):
        outcome = run_phases(ctx, phases)
    assert ctx.done == [1]
    assert outcome.failure_cause == "cancelled"
    assert [p for p, _ in outcome.phases] == ["one", "failed"]
    assert ctx.run.robot.stops == 1


def test_a_cancel_raised_inside_a_phase_and_in_finally_ends_the_skill_quietly():
    token = CancelToken()
    ctx = _ctx()

    def moving(c):  # the robot's clock raises at its next tick
        token.cancel()
        token.check()
        c.done.append("never")

    def stow(c):
        c.done.append("summary")
        token.check()  # the stow's first tick: swallowed, the robot does not move on
        c.done.append("stowed")

    with watching(token):
        outcome = run_phases(ctx, (("move", moving, None),), finally_=stow)
    assert ctx.done == ["summary"]
    assert outcome.failure_cause == "cancelled"


def test_without_a_cancel_all_phases_run():
    ctx = _ctx()
    with watching(CancelToken()):
        outcome = run_phases(ctx, (("a", lambda c: c.done.append("a"), None),
                                   ("b", lambda c: c.done.append("b"), None)))
    assert ctx.done == ["a", "b"] and outcome.failure_cause is None
    assert [p for p, _ in outcome.phases] == ["a", "b", "done"]


def test_a_stop_pressed_while_a_turn_waits_in_a_queue_stops_that_turn():
    """A stop between asking and the turn's start (the web's queue) is not wiped by the
    new turn; a stop from before the asking is (it was for an earlier command)."""
    import time

    from teachbot.agent.cancel import CancelToken

    token = CancelToken()
    token.cancel("stop")
    asked = time.monotonic()
    token.clear(before=asked)
    assert not token.is_set()  # pressed before this turn was asked for
    asked = time.monotonic()
    token.cancel("stop")
    token.clear(before=asked)
    assert token.is_set() and token.reason == "stop"  # pressed while it waited
    token.clear()
    assert not token.is_set()
