"""The looking skill: find the target in the head camera (turning to search)
and say where it is, without moving the arm."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import asdict, dataclass, field

from teachbot.agent.skills.grip import GripContext, GripParams, find
from teachbot.agent.skills.policy import default_centring_policy
from teachbot.agent.skills.run import SkillRun, run_phases
from teachbot.agent.skills.target import Target
from teachbot.robot.base import Robot


@dataclass
class LookOutcome:
    """Where the target was seen (world frame, the robot's estimate)."""

    target: str
    success: bool
    failure_cause: str | None = None
    skill: str = "look"
    object_position: list[float] | None = None
    seen_kind: str | None = None
    side: str | None = None
    search_turns: int = 0
    obstacles: list[list[float]] = field(default_factory=list)
    alternatives: list[str] = field(default_factory=list)
    candidates: list[dict] = field(default_factory=list)
    sim_seconds: float = 0.0
    wall_seconds: float = 0.0
    phases: list[tuple[str, float]] = field(default_factory=list)

    def to_dict(self) -> dict:
        return asdict(self)


def _report(ctx: GripContext) -> None:
    d = ctx.seen.describe()
    ctx.outcome.object_position, ctx.outcome.side = d["position"], d["side"]
    ctx.outcome.seen_kind = ctx.seen.kind
    ctx.outcome.success = True


def look(robot: Robot, target: Target, *, grip_params: GripParams | None = None,
         on_phase: Callable[[str, Robot], None] | None = None) -> LookOutcome:
    """Search the head camera for ``target``; never raises for a failed look."""
    if not isinstance(target, Target):
        raise ValueError(f"target must be a Target, got {type(target).__name__}")
    gp = grip_params or GripParams()
    outcome = LookOutcome(target=target.target, success=False)
    ctx = GripContext(robot, target, gp, {}, default_centring_policy(), outcome,
                      SkillRun(robot, outcome, on_phase))
    return run_phases(ctx, (("find", find, None), ("report", _report, None)))


__all__ = ["LookOutcome", "look"]
