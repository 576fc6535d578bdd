"""What every skill does around its phases: the phase log, the two clocks, how
a failed phase ends the skill, and the loop that runs a sequence of phase
functions over a skill context."""

from __future__ import annotations

import contextlib
import time
from collections.abc import Callable, Sequence
from typing import Any

from teachbot.agent.cancel import CANCELLED, Cancelled, check_cancelled
from teachbot.robot.base import Robot


class SkillFailure(RuntimeError):
    """A phase of a skill could not be done; ``cause`` is a short code
    ("not_found", "wrong_kind", "ambiguous", "unreachable", "dropped" ...)."""

    def __init__(self, cause: str, detail: str = "") -> None:
        super().__init__(f"{cause}: {detail}" if detail else cause)
        self.cause = cause


#: The name the grip skill used.
GripFailure = SkillFailure


class SkillRun:
    """The phase log and clocks of one skill run. ``outcome`` needs ``phases``,
    ``failure_cause``, ``sim_seconds`` and ``wall_seconds``."""

    def __init__(self, robot: Robot, outcome: Any, on_phase: Callable | None = None) -> None:
        self.robot, self.outcome, self.on_phase = robot, outcome, on_phase
        self.wall0, self.sim0 = time.perf_counter(), robot.time

    def phase(self, name: str) -> None:
        self.outcome.phases.append((name, round(self.robot.time - self.sim0, 3)))
        if self.on_phase is not None:
            self.on_phase(name, self.robot)

    def fail(self, cause: str) -> None:
        self.outcome.failure_cause = cause
        self.robot.stop()
        self.phase("failed")

    def record_times(self) -> None:
        self.outcome.sim_seconds = round(self.robot.time - self.sim0, 3)
        self.outcome.wall_seconds = round(time.perf_counter() - self.wall0, 3)


#: One phase: its name, the function doing it, and an optional condition
#: (checked just before; a phase whose condition is false is skipped, unlogged).
Phase = tuple[str, Callable[[Any], None], Callable[[Any], bool] | None]


def run_phases(ctx: Any, phases: Sequence[Phase], *, finally_: Callable[[Any], None] | None = None
               ) -> Any:
    """Run ``phases`` in order over ``ctx`` (which has ``run`` and ``outcome``).

    A :class:`SkillFailure` ends the run with its cause; a ValueError of an IK
    or vision step ends it with ``"error: ..."``. A cancelled token
    (:mod:`teachbot.agent.cancel`, checked before each phase, or raised from the
    robot's clock) ends it with ``"cancelled"``; then ``finally_`` may not move
    the robot (its first tick raises again and is swallowed). ``finally_`` runs
    last in every case (stowing the arm, summarising). Returns ``ctx.outcome``.
    """
    run: SkillRun = ctx.run
    try:
        for name, do, when in phases:
            check_cancelled()
            if when is not None and not when(ctx):
                continue
            run.phase(name)
            do(ctx)
        if not ctx.outcome.phases or ctx.outcome.phases[-1][0] != "done":
            run.phase("done")
    except SkillFailure as failure:
        run.fail(failure.cause)
    except Cancelled:
        run.fail(CANCELLED)
    except ValueError as exc:
        run.fail(f"error: {exc}")
    finally:
        if finally_ is not None:
            with contextlib.suppress(Cancelled):
                finally_(ctx)
        run.record_times()
    return ctx.outcome


__all__ = ["GripFailure", "Phase", "SkillFailure", "SkillRun", "run_phases"]
