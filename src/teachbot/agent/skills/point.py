"""The pointing skill (seed 002's find dialogue): find the target in the head
camera (searching by turning), and when a kind was named and the head camera
cannot tell it, drive up and name it from above with the arm camera first
(an object of another kind is not pointed at: "wrong_kind"); then raise the
arm, extended, so that its gripper axis points at the object, without
gripping. Success is the robot's own estimate: the angle between the gripper
axis (forward kinematics of the measured joint angles) and the line to the
object's estimated centre is within ``PointParams.success_angle``.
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
    centre,
    find,
    in_range,
    verify,
)
from teachbot.agent.skills.motion import rest_arm, to_base, transfer
from teachbot.agent.skills.policy import default_centring_policy
from teachbot.agent.skills.run import SkillRun, run_phases
from teachbot.agent.skills.sensing import KindParams
from teachbot.agent.skills.target import Target
from teachbot.control.kinematics import ArmGeometry, forward_kinematics, inverse_kinematics
from teachbot.robot.base import Robot


@dataclass(frozen=True)
class PointParams:
    """Tunable numbers of :func:`point_at` (metres, radians, seconds)."""

    clearance: float = 0.12  # the gripper stops this far short of the object
    max_extension: float = 0.38  # furthest grasp point from the shoulder
    min_extension: float = 0.18  # nearer than this: point from above instead
    from_above: float = math.radians(55)  # tool elevation (down) when pointing from above
    move_seconds: float = 1.4
    settle_seconds: float = 0.4
    success_angle: float = math.radians(10)
    rest_after: bool = False  # lower the arm to its rest pose after holding the pointing
    hold_seconds: float = 1.0  # how long the pointing is held before that


@dataclass
class PointOutcome:
    """What :func:`point_at` did. Positions are world frame, angles degrees;
    ``success`` and the errors are the robot's own estimates."""

    target: str
    success: bool
    failure_cause: str | None = None
    skill: str = "point"
    object_position: list[float] | None = None
    pointing_error_deg: float | None = None
    bearing_error_deg: float | None = None
    pointing_from_above: bool = False
    search_turns: int = 0
    obstacles: list[list[float]] = field(default_factory=list)
    seen_kind: str | None = None
    kind_features: dict[str, float] = field(default_factory=dict)
    alternatives: list[str] = field(default_factory=list)
    candidates: list[dict] = field(default_factory=list)
    centring_steps: int = 0
    joints: dict[str, float] = field(default_factory=dict)
    sim_seconds: float = 0.0
    wall_seconds: float = 0.0
    phases: list[tuple[str, float]] = field(default_factory=list)

    def to_dict(self) -> dict:
        return asdict(self)


def pointing_pose(target_base: np.ndarray, geometry: ArmGeometry,
                  params: PointParams | None = None) -> tuple[dict[str, float], bool]:
    """Joint angles that aim the gripper axis at ``target_base`` (base frame).

    The grasp point is put on the line from the shoulder to the target,
    ``clearance`` short of it (at most ``max_extension`` out), with the tool
    along that line, so the arm is extended towards the target. A target
    nearer than ``min_extension + clearance`` is pointed at from above and
    behind instead (tool ``from_above`` below the horizontal).

    Returns
    -------
    (joints, from_above)

    Raises
    ------
    ValueError
        If no pose within the joint limits points at the target.
    """
    params = params or PointParams()
    p = np.asarray(target_base, dtype=float)
    if p.shape != (3,) or not np.all(np.isfinite(p)):
        raise ValueError(f"target must be 3 finite numbers, got {target_base!r}")
    shoulder = geometry.shoulder
    v = p - shoulder
    distance = float(np.linalg.norm(v))
    horizontal = math.hypot(v[0], v[1])
    if horizontal < 1e-3:
        raise ValueError(f"target {p.round(3).tolist()} is above the arm's yaw axis")
    u = v / distance
    extension = min(distance - params.clearance, params.max_extension)
    last_error: ValueError | None = None
    if extension >= params.min_extension:
        pitch = math.atan2(v[2], horizontal)
        # a shorter extension bends the elbow more; try a few until the limits allow
        for s in np.linspace(extension, params.min_extension, 6):
            try:
                return inverse_kinematics(shoulder + s * u, geometry, tool_pitch=pitch), False
            except ValueError as exc:
                last_error = exc
    h = np.array([v[0], v[1], 0.0]) / horizontal
    for clearance in (params.clearance, params.clearance * 1.5, params.clearance * 0.75):
        back = -h * math.cos(params.from_above) + np.array([0.0, 0.0, math.sin(params.from_above)])
        try:
            return inverse_kinematics(p + clearance * back, geometry,
                                      tool_pitch=-params.from_above), True
        except ValueError as exc:
            last_error = exc
    raise ValueError(f"no pointing pose for target {p.round(3).tolist()}: {last_error}")


def pointing_error(joints: dict[str, float], target_base: np.ndarray,
                   geometry: ArmGeometry) -> tuple[float, float]:
    """Angle (radians) between the gripper axis of ``joints`` and the line from the
    grasp point to ``target_base``, and the same in the horizontal plane only
    (the bearing error)."""
    points = forward_kinematics(joints, geometry)
    axis = points["grasp"] - points["roll"]
    to_target = np.asarray(target_base, dtype=float) - points["grasp"]
    return _angle(axis, to_target), _angle(axis[:2], to_target[:2])


def _angle(a: np.ndarray, b: np.ndarray) -> float:
    na, nb = float(np.linalg.norm(a)), float(np.linalg.norm(b))
    if na < 1e-12 or nb < 1e-12:
        return math.pi
    return math.acos(float(np.clip(np.dot(a, b) / (na * nb), -1.0, 1.0)))


@dataclass
class PointContext(GripContext):
    point: PointParams = field(default_factory=PointParams)
    centre_world: np.ndarray | None = None


def _needs_inspection(ctx: PointContext) -> bool:
    """A kind was named and the head camera could not tell it (or saw another
    kind): look from above before pointing."""
    return bool(ctx.params.verify_kind and ctx.target.kind
                and (ctx.seen.kind is None or ctx.doubt))


def _inspect(ctx: PointContext) -> None:
    centre(ctx)
    verify(ctx)
    view = ctx.view
    cx, cy = view.region.centroid
    top = view.frame.point_in_world(cx, cy, view.d_top)
    height = max(float(view.frame.pose[2, 3]) - view.d_top, 0.01)
    # the arm camera's estimate, from close by, replaces the head camera's
    ctx.seen.centre = np.array([top[0], top[1], height])
    ctx.seen.height = height
    ctx.target_world = ctx.seen.centre
    rest_arm(ctx.robot, 1.0)


def _aim(ctx: PointContext) -> None:
    robot, params, g = ctx.robot, ctx.point, ctx.robot.geometry
    seen = ctx.seen
    centre_world = np.array([seen.centre[0], seen.centre[1], seen.height / 2])
    ctx.outcome.object_position = centre_world.round(4).tolist()
    p = to_base(robot, centre_world)
    q, ctx.outcome.pointing_from_above = pointing_pose(p, g, params)
    transfer(robot, q, params.move_seconds)
    robot.wait(params.settle_seconds)
    measured = robot.joint_states().positions
    ctx.outcome.joints = {j: round(float(measured[j]), 4) for j in robot.joint_names}
    error, bearing_error = pointing_error(measured, p, g)
    ctx.outcome.pointing_error_deg = round(math.degrees(error), 3)
    ctx.outcome.bearing_error_deg = round(math.degrees(bearing_error), 3)
    ctx.outcome.success = error <= params.success_angle
    if not ctx.outcome.success:
        ctx.outcome.failure_cause = "off_target"


def _rest(ctx: PointContext) -> None:
    ctx.robot.wait(ctx.point.hold_seconds)
    rest_arm(ctx.robot)


POINT_PHASES = (
    ("find", find, None),
    ("approach", approach_straight,
     lambda ctx: _needs_inspection(ctx) and not in_range(ctx)),
    ("inspect", _inspect, _needs_inspection),
    ("point", _aim, None),
    ("rest", _rest, lambda ctx: ctx.point.rest_after and bool(ctx.robot.rest_pose)),
)


def point_at(
    robot: Robot,
    target: Target,
    *,
    params: PointParams | None = None,
    grip_params: GripParams | None = None,
    kind_params: KindParams | None = None,
    on_phase: Callable[[str, Robot], None] | None = None,
) -> PointOutcome:
    """Find ``target`` and point the arm at it (no gripping).

    Parameters
    ----------
    robot : Robot
    target : Target
        What to point at (its verb is ignored).
    params : PointParams, optional
    grip_params : GripParams, optional
        The finding and inspecting numbers (search turns, head depth, region sizes).
    kind_params : KindParams, optional
    on_phase : callable, optional
        Called with ``(phase name, robot)`` as each phase starts.

    Returns
    -------
    PointOutcome
        Never raises for a failed pointing (``failure_cause`` says why); a
        target that is not a :class:`Target` raises ValueError.
    """
    if not isinstance(target, Target):
        raise ValueError(f"target must be a Target, got {type(target).__name__}")
    gp = grip_params or GripParams()
    outcome = PointOutcome(target=target.target, success=False)
    ctx = PointContext(robot, target, gp, {}, default_centring_policy(
        threshold=gp.centre_threshold), outcome, SkillRun(robot, outcome, on_phase),
        kind_params or KindParams(), point=params or PointParams())
    return run_phases(ctx, POINT_PHASES)


__all__ = ["POINT_PHASES", "PointOutcome", "PointParams", "point_at", "pointing_error",
           "pointing_pose"]
