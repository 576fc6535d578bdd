"""The base-motion skill by command (seed 001 §IV.B): "turn left", "move
forward 20 cm", "go back" drive the wheels on odometry."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import asdict, dataclass, field

from teachbot.agent.skills.motion import BaseParams, drive_by, turn_by
from teachbot.agent.skills.run import SkillFailure, SkillRun, run_phases
from teachbot.robot.base import Robot
from teachbot.types import BaseMotion

DIRECTIONS = ("forward", "back", "left", "right")


@dataclass(frozen=True)
class DriveParams:
    """Numbers of :func:`drive` (metres, degrees)."""

    default_distance: float = 0.20  # "move forward" without an amount
    default_turn_deg: float = 90.0  # "turn left" without an amount
    max_distance: float = 2.0
    max_turn_deg: float = 180.0
    base: BaseParams = field(default_factory=BaseParams)


@dataclass
class DriveOutcome:
    """What :func:`drive` did: the asked and the done amount (metres or degrees, by odometry)."""

    direction: str
    amount: float
    success: bool
    failure_cause: str | None = None
    skill: str = "drive"
    done: float | None = None
    sim_seconds: float = 0.0
    wall_seconds: float = 0.0
    phases: list[tuple[str, float]] = field(default_factory=list)

    def to_dict(self) -> dict:
        return asdict(self)


def check_motion(motion: BaseMotion, params: DriveParams | None = None) -> float:
    """The amount a base motion asks for (its own or the default), checked.

    Raises
    ------
    ValueError
        For an unknown direction or an amount that is not finite, not positive
        or over the limits; the message says what is accepted.
    """
    params = params or DriveParams()
    if motion.direction not in DIRECTIONS:
        raise ValueError(f"unknown direction {motion.direction!r}; one of {', '.join(DIRECTIONS)}")
    turning = motion.direction in ("left", "right")
    amount = motion.amount
    if amount is None:
        amount = params.default_turn_deg if turning else params.default_distance
    amount = float(amount)
    limit = params.max_turn_deg if turning else params.max_distance
    unit = "degrees" if turning else "metres"
    if not (math.isfinite(amount) and 0 < amount <= limit):
        raise ValueError(f"amount for {motion.direction} must be in (0, {limit}] {unit}, "
                         f"got {motion.amount!r}")
    return amount


@dataclass
class _DriveContext:
    robot: Robot
    motion: BaseMotion
    amount: float
    params: DriveParams
    outcome: DriveOutcome
    run: SkillRun


def _move(ctx: _DriveContext) -> None:
    d, a, base = ctx.motion.direction, ctx.amount, ctx.params.base
    if d in ("left", "right"):
        turned = turn_by(ctx.robot, math.radians(a if d == "left" else -a), base)
        ctx.outcome.done = round(abs(math.degrees(turned)), 2)
        ok = abs(ctx.outcome.done - a) <= max(3.0, 0.05 * a)
    else:
        moved = drive_by(ctx.robot, a if d == "forward" else -a, base)
        ctx.outcome.done = round(abs(moved), 4)
        ok = abs(ctx.outcome.done - a) <= max(0.02, 0.05 * a)
    if not ok:
        raise SkillFailure("off_target", f"asked {a}, did {ctx.outcome.done}")
    ctx.outcome.success = True


def drive(robot: Robot, motion: BaseMotion, *, params: DriveParams | None = None,
          on_phase: Callable[[str, Robot], None] | None = None) -> DriveOutcome:
    """Turn in place or drive straight as ``motion`` says, on odometry.

    Returns
    -------
    DriveOutcome
        ``success`` when odometry says the asked amount was done (within 5 %,
        3 degrees or 2 cm). A bad motion raises ValueError (:func:`check_motion`).
    """
    params = params or DriveParams()
    amount = check_motion(motion, params)
    outcome = DriveOutcome(direction=motion.direction, amount=amount, success=False)
    ctx = _DriveContext(robot, motion, amount, params, outcome, SkillRun(robot, outcome, on_phase))
    return run_phases(ctx, (("drive", _move, None),))


__all__ = ["DIRECTIONS", "DriveOutcome", "DriveParams", "check_motion", "drive"]
