"""The tracking skill (seed 000 §2D): find the target, approach it if it is
out of the arm's range, bring the arm camera over it (looking down the
gripper), name its kind from above when one was asked for, and then keep it
centred in the ARM camera for a given simulated time with the seed's learned
Q-policy and :func:`teachbot.control.kinematics.nudge`, while the object may
move. It reports the mean and largest pixel offset of the object from the
image centre.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import asdict, dataclass, field

import numpy as np

from teachbot.agent.skills.grip import (
    GripContext,
    GripParams,
    approach_straight,
    find,
    in_range,
    verify,
)
from teachbot.agent.skills.motion import arm_over, line_to, rest_arm, to_base
from teachbot.agent.skills.policy import default_centring_policy
from teachbot.agent.skills.run import SkillFailure, SkillRun, run_phases
from teachbot.agent.skills.sensing import KindParams, arm_view
from teachbot.agent.skills.target import Target
from teachbot.control.kinematics import nudge, within_reach
from teachbot.control.qlearning import Action, QLearner, SeedStateModel
from teachbot.robot.base import Robot

#: How long the dialogue's "track the ..." follows the object (robot seconds).
DEFAULT_TRACK_SECONDS = 3.0


@dataclass(frozen=True)
class TrackParams:
    """Tunable numbers of :func:`track` (metres, normalised image units, seconds)."""

    threshold: float = 0.05  # dead band of the seed's state 5 (grip uses 0.1; tracking is finer)
    step: float = 0.008  # arm move of one Q action
    move_seconds: float = 0.1  # time given to one step's arm motion
    acquire_steps: int = 40  # centring steps allowed before the timed tracking
    max_lost_frames: int = 6  # consecutive frames without the object: lost
    min_region_pixels: int = 12
    rest_after: bool = True  # stow the arm afterwards (clears the head camera's view)
    follow_with_base: bool = True  # reach out / in beyond the arm's range by driving
    seconds: float = DEFAULT_TRACK_SECONDS  # how long the dialogue's "track" follows


@dataclass
class TrackOutcome:
    """What :func:`track` did. Offsets are the object's region centroid from the
    arm camera's principal point, in pixels, over the timed tracking only."""

    target: str
    success: bool
    failure_cause: str | None = None
    skill: str = "track"
    seconds: float = 0.0
    frames: int = 0
    lost_frames: int = 0
    acquire_steps: int = 0
    moves: int = 0
    base_moves: int = 0
    out_of_reach_moves: int = 0
    mean_offset_px: float | None = None
    max_offset_px: float | None = None
    final_offset_px: float | None = None
    mean_offset_norm: float | None = None
    image_size: tuple[int, int] | None = None
    offsets_px: list[float] = field(default_factory=list)
    seen_kind: str | None = None
    kind_features: dict[str, float] = field(default_factory=dict)
    alternatives: list[str] = field(default_factory=list)
    candidates: list[dict] = field(default_factory=list)
    search_turns: int = 0
    obstacles: list[list[float]] = field(default_factory=list)
    sim_seconds: float = 0.0
    wall_seconds: float = 0.0
    phases: list[tuple[str, float]] = field(default_factory=list)

    def to_dict(self) -> dict:
        return asdict(self)


@dataclass
class TrackContext(GripContext):
    track: TrackParams = field(default_factory=TrackParams)
    seconds: float = 0.0
    on_step: Callable | None = None
    model: SeedStateModel | None = None
    track_policy: QLearner | None = None


def _colour(ctx: TrackContext) -> str | None:
    return ctx.target.colour or ctx.seen.region.colour


def _look(ctx: TrackContext, depth: bool = False):
    frame = ctx.robot.frame("arm", depth=depth)
    k = frame.intrinsics
    ctx.outcome.image_size = (k.width, k.height)
    return arm_view(frame, _colour(ctx), min_pixels=ctx.track.min_region_pixels)


def _step(ctx: TrackContext, view) -> bool:
    """One Q action; moves ``ctx.hover`` and returns whether it said CATCH."""
    robot, tp, g, outcome = ctx.robot, ctx.track, ctx.robot.geometry, ctx.outcome
    w, h = outcome.image_size
    state = ctx.model((view.dx_px / (w / 2), view.dy_px / (h / 2)))
    action = ctx.track_policy.greedy(state)
    if action is Action.CATCH:
        robot.wait(tp.move_seconds)
        return True
    moved = nudge(ctx.hover, int(action), step=tp.step, geometry=g)
    if not within_reach(moved, g, margin=0.005):
        if tp.follow_with_base and action in (Action.UP, Action.DOWN):
            # the arm cannot reach further out (in): the base carries it there
            sign = 1.0 if action is Action.UP else -1.0
            robot.drive(sign * tp.step / tp.move_seconds, 0.0)
            robot.wait(tp.move_seconds)
            robot.drive(0.0, 0.0)
            outcome.base_moves += 1
            return False
        outcome.out_of_reach_moves += 1
        robot.wait(tp.move_seconds)
        return False
    outcome.moves += 1
    line_to(robot, moved, 0.0, tp.move_seconds)
    ctx.hover = moved
    return False


def _acquire(ctx: TrackContext) -> None:
    p = to_base(ctx.robot, ctx.target_world)
    ctx.hover = np.array([p[0], p[1], ctx.seen.height + ctx.params.hover_clearance])
    if not within_reach(ctx.hover, ctx.robot.geometry, margin=0.005):
        raise SkillFailure("unreachable", f"hover point {np.round(ctx.hover, 3).tolist()}")
    arm_over(ctx.robot, ctx.hover, 0.0, 1.2)
    for _ in range(ctx.track.acquire_steps):
        view = _look(ctx, depth=True)
        if view is None:
            raise SkillFailure("lost_in_arm_camera", "not in the arm camera's view")
        ctx.view = view
        if _step(ctx, view):
            return
        ctx.outcome.acquire_steps += 1
    raise SkillFailure("not_centred", f"{ctx.track.acquire_steps} steps")


def _follow(ctx: TrackContext) -> None:
    robot, outcome = ctx.robot, ctx.outcome
    t_end = robot.time + ctx.seconds
    lost_run = 0
    while robot.time < t_end - 1e-9:
        view = _look(ctx)
        outcome.frames += 1
        if ctx.on_step is not None:
            ctx.on_step(robot, None if view is None else view.offset_px)
        if view is None:
            outcome.lost_frames += 1
            lost_run += 1
            if lost_run > ctx.track.max_lost_frames:
                raise SkillFailure("lost_in_arm_camera",
                                   f"{lost_run} frames in a row without the object")
            robot.wait(ctx.track.move_seconds)
            continue
        lost_run = 0
        outcome.offsets_px.append(round(view.offset_px, 2))
        _step(ctx, view)
    outcome.success = True


def _summary(ctx: TrackContext) -> None:
    outcome = ctx.outcome
    offsets = outcome.offsets_px
    outcome.seconds = ctx.seconds
    if offsets:
        outcome.mean_offset_px = round(float(np.mean(offsets)), 2)
        outcome.max_offset_px = round(float(np.max(offsets)), 2)
        outcome.final_offset_px = offsets[-1]
        w, h = outcome.image_size
        outcome.mean_offset_norm = round(outcome.mean_offset_px / math.hypot(w / 2, h / 2), 4)
    if ctx.track.rest_after:
        rest_arm(ctx.robot)


TRACK_PHASES = (
    ("find", find, None),
    ("approach", approach_straight, lambda ctx: not in_range(ctx)),
    ("acquire", _acquire, None),
    ("verify", verify, lambda ctx: bool(ctx.params.verify_kind and ctx.target.kind)),
    ("track", _follow, None),
)


def track(
    robot: Robot,
    target: Target,
    *,
    seconds: float,
    policy: QLearner | None = None,
    params: TrackParams | None = None,
    grip_params: GripParams | None = None,
    kind_params: KindParams | None = None,
    on_step: Callable[[Robot, float | None], None] | None = None,
    on_phase: Callable[[str, Robot], None] | None = None,
) -> TrackOutcome:
    """Keep ``target`` centred in the arm camera for ``seconds`` of robot time.

    Parameters
    ----------
    robot : Robot
    target : Target
        What to track (its verb is ignored).
    seconds : float
        How long to track (robot clock), after the object has been centred once.
    policy : QLearner, optional
        Q-policy over the seed's five states (default: one learnt for the
        tracking dead band, :func:`~teachbot.agent.skills.policy.default_centring_policy`).
    params : TrackParams, optional
    grip_params : GripParams, optional
        Finding and approaching numbers (hover height, stand-off, search).
    kind_params : KindParams, optional
    on_step : callable, optional
        Called with ``(robot, offset in pixels or None)`` after each frame.
    on_phase : callable, optional
        Called with ``(phase name, robot)`` as each phase starts.

    Returns
    -------
    TrackOutcome
        Never raises for a failed tracking (``failure_cause`` says why); bad
        arguments raise ValueError.
    """
    seconds = float(seconds)
    if not (math.isfinite(seconds) and seconds >= 0):
        raise ValueError(f"seconds must be a finite duration >= 0, got {seconds!r}")
    if not isinstance(target, Target):
        raise ValueError(f"target must be a Target, got {type(target).__name__}")
    tp = params or TrackParams()
    gp = grip_params or GripParams()
    q = policy or default_centring_policy(threshold=tp.threshold)
    outcome = TrackOutcome(target=target.target, success=False)
    ctx = TrackContext(robot, target, gp, {}, q, outcome, SkillRun(robot, outcome, on_phase),
                       kind_params or KindParams(), track=tp, seconds=seconds, on_step=on_step,
                       model=SeedStateModel(threshold=tp.threshold), track_policy=q)
    return run_phases(ctx, TRACK_PHASES, finally_=_summary)


__all__ = ["DEFAULT_TRACK_SECONDS", "TRACK_PHASES", "TrackOutcome", "TrackParams", "track"]
