"""Pointing and tracking skills (seed 000 §2D, seed 002's find dialogue).

* :func:`point_at` finds the target in the head camera with the vision
  pipeline (as :func:`teachbot.agent.grip.find_approach_grip` does, turning
  the base to search when it is not in view, so it is then within the head
  camera's field of view), turns the arm's table towards it and raises the arm, extended,
  so that its gripper axis points at the object, without gripping. Success is
  the robot's own estimate: the angle between the gripper axis (forward
  kinematics of the measured joint angles) and the line from the gripper to
  the object's estimated centre is within ``PointParams.success_angle``.
* :func:`track` finds the target, approaches it if it is out of the arm's
  range, brings the arm camera over it (looking down the gripper) and then
  keeps it centred in the ARM camera for a given simulated time with the
  seed's learned Q-policy (:func:`teachbot.agent.grip.default_centring_policy`)
  and :func:`teachbot.control.kinematics.nudge`, while the object may move. It
  reports the mean and largest pixel offset of the object from the image
  centre.

Only the :class:`~teachbot.robot.base.Robot` interface is used; ground truth
never enters (tests and ``teachbot evaluate skills`` check against it).
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable
from dataclasses import asdict, dataclass, field

import numpy as np

from teachbot.agent.grip import (
    KIND_WORDS,
    SHAPE_TO_KIND,
    GripFailure,
    GripParams,
    GripTask,
    SkillRun,
    _arm_over,
    _drive_to,
    _in_range,
    _joints_to,
    _line_to,
    _sight,
    _Sighting,
    _to_base,
    default_centring_policy,
)
from teachbot.control.kinematics import (
    ArmGeometry,
    forward_kinematics,
    inverse_kinematics,
    nudge,
    within_reach,
)
from teachbot.control.qlearning import Action, QLearner, SeedStateModel
from teachbot.robot.base import Frame, Robot
from teachbot.types import ObjectDescription
from teachbot.vision.colour import COLOUR_NAMES
from teachbot.vision.segment import extract_regions

#: How long the dialogue's "track the ..." follows the object (robot seconds).
DEFAULT_TRACK_SECONDS = 3.0

#: What a pointing or tracking target may be given as.
Target = GripTask | ObjectDescription | str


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
    joints: dict[str, float] = field(default_factory=dict)
    sim_seconds: float = 0.0
    wall_seconds: float = 0.0
    phases: list[tuple[str, float]] = field(default_factory=list)

    def to_dict(self) -> dict:
        return asdict(self)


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
    sim_seconds: float = 0.0
    wall_seconds: float = 0.0
    phases: list[tuple[str, float]] = field(default_factory=list)

    def to_dict(self) -> dict:
        return asdict(self)


# ---------------------------------------------------------------------------
# Targets


def target_task(target: Target) -> GripTask:
    """The colour and object word to look for, as a :class:`GripTask` (verb "grip").

    Parameters
    ----------
    target : GripTask, ObjectDescription or str
        A task, a parsed object description (colour plus type or shape), or
        text naming a colour and an object, e.g. "point at the red cube".

    Raises
    ------
    ValueError
        If no colour or no known object word can be read; says what is accepted.
    """
    if isinstance(target, GripTask):
        return target
    if isinstance(target, ObjectDescription):
        colour = target.colour
        kind = target.type if target.type in KIND_WORDS else SHAPE_TO_KIND.get(target.shape or "")
        kind = kind if kind in KIND_WORDS else "block"
        text = f"{target!r}"
    elif isinstance(target, str):
        words = re.findall(r"[a-z]+", target.lower())
        colour = next((w for w in words if w in COLOUR_NAMES and w != "grey"), None)
        kind = next((w for w in words if w in KIND_WORDS), None)
        if kind is None:
            shape = next((w for w in words if w in SHAPE_TO_KIND), None)
            kind = SHAPE_TO_KIND.get(shape or "")
        if kind is None and ("object" in words or "thing" in words):
            kind = "block"
        text = repr(target)
        if kind is None:
            raise ValueError(f"cannot read target {text}: no object word (one of "
                             f"{', '.join(sorted(KIND_WORDS))})")
    else:
        raise ValueError(f"target must be a GripTask, an ObjectDescription or text, got "
                         f"{type(target).__name__}")
    if colour is None:
        raise ValueError(f"cannot read target {text}: no colour (one of "
                         f"{', '.join(COLOUR_NAMES[1:])})")
    return GripTask(verb="grip", colour=colour, kind=kind)


def _find(robot: Robot, task: GripTask, params: GripParams) -> tuple[_Sighting | None, int]:
    """Look with the head camera, turning the base in steps until the target is
    seen; returns the sighting (or None) and the number of turns."""
    seen = _sight(robot, task, params)
    turns = 0
    while seen is None and turns < params.max_search_turns:
        yaw0 = robot.base_pose()[2]
        robot.drive(0.0, params.turn_speed * 0.8)
        while abs(math.remainder(robot.base_pose()[2] - yaw0, 2 * math.pi)) < params.search_turn:
            robot.wait(0.02)
        robot.stop()
        robot.wait(0.1)
        turns += 1
        seen = _sight(robot, task, params)
    return seen, turns


# ---------------------------------------------------------------------------
# Pointing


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


def point_at(
    robot: Robot,
    target: Target,
    *,
    params: PointParams | None = None,
    grip_params: GripParams | None = None,
    on_phase: Callable[[str, Robot], None] | None = None,
) -> PointOutcome:
    """Find ``target`` in the head camera and point the arm at it (no gripping).

    Parameters
    ----------
    robot : Robot
    target : GripTask, ObjectDescription or str
        What to point at (see :func:`target_task`).
    params : PointParams, optional
    grip_params : GripParams, optional
        The finding part's numbers (search turns, head depth, region sizes).
    on_phase : callable, optional
        Called with ``(phase name, robot)`` as each phase starts.

    Returns
    -------
    PointOutcome
        Never raises for a failed pointing (``failure_cause`` says why); a
        target that cannot be read raises ValueError.
    """
    task = target_task(target)
    params = params or PointParams()
    gp = grip_params or GripParams()
    g = robot.geometry
    outcome = PointOutcome(target=task.target, success=False)
    run = SkillRun(robot, outcome, on_phase)
    phase = run.phase

    try:
        phase("find")
        seen, outcome.search_turns = _find(robot, task, gp)
        if seen is None:
            raise GripFailure("not_found", f"no {task.target} in view")
        centre = np.array([seen.centre[0], seen.centre[1], seen.height / 2])
        outcome.object_position = centre.round(4).tolist()
        p = _to_base(robot, centre)
        phase("point")
        q, outcome.pointing_from_above = pointing_pose(p, g, params)
        _joints_to(robot, q, params.move_seconds)
        robot.wait(params.settle_seconds)
        measured = robot.joint_states().positions
        outcome.joints = {j: round(float(measured[j]), 4) for j in robot.joint_names}
        error, bearing_error = pointing_error(measured, p, g)
        outcome.pointing_error_deg = round(math.degrees(error), 3)
        outcome.bearing_error_deg = round(math.degrees(bearing_error), 3)
        outcome.success = error <= params.success_angle
        if not outcome.success:
            outcome.failure_cause = "off_target"
        if params.rest_after and robot.rest_pose:
            robot.wait(params.hold_seconds)
            phase("rest")
            _joints_to(robot, robot.rest_pose, 1.2)
        phase("done")
    except GripFailure as failure:
        run.fail(failure.cause)
    except ValueError as exc:  # an IK or vision step refused its input
        run.fail(f"error: {exc}")
    finally:
        run.record_times()
    return outcome


# ---------------------------------------------------------------------------
# Tracking


def arm_offset(frame: Frame, colour: str, *, min_pixels: int = 12
               ) -> tuple[float, float, float] | None:
    """The largest ``colour`` region's centroid offset from the principal point:
    ``(dx, dy)`` in pixels and the pixel distance; None if nothing of that colour."""
    regions = [r for r in extract_regions(frame.rgb, colour=colour) if r.area >= min_pixels]
    if not regions:
        return None
    region = max(regions, key=lambda r: r.area)
    k = frame.intrinsics
    dx = float(region.centroid[0] - k.cx)
    dy = float(region.centroid[1] - k.cy)
    return dx, dy, math.hypot(dx, dy)


def track(
    robot: Robot,
    target: Target,
    *,
    seconds: float,
    policy: QLearner | None = None,
    params: TrackParams | None = None,
    grip_params: GripParams | None = None,
    on_step: Callable[[Robot, float | None], None] | None = None,
    on_phase: Callable[[str, Robot], None] | None = None,
) -> TrackOutcome:
    """Keep ``target`` centred in the arm camera for ``seconds`` of robot time.

    Parameters
    ----------
    robot : Robot
    target : GripTask, ObjectDescription or str
        What to track (see :func:`target_task`).
    seconds : float
        How long to track (robot clock), after the object has been centred once.
    policy : QLearner, optional
        Q-policy over the seed's five states (default:
        :func:`teachbot.agent.grip.default_centring_policy`).
    params : TrackParams, optional
    grip_params : GripParams, optional
        Finding and approaching numbers (hover height, stand-off, search).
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
    task = target_task(target)
    params = params or TrackParams()
    gp = grip_params or GripParams()
    policy = policy or default_centring_policy(threshold=params.threshold)
    model = SeedStateModel(threshold=params.threshold)
    g = robot.geometry
    outcome = TrackOutcome(target=task.target, success=False)
    run = SkillRun(robot, outcome, on_phase)
    phase = run.phase

    def look() -> tuple[float, float, float] | None:
        frame = robot.frame("arm", depth=False)
        k = frame.intrinsics
        outcome.image_size = (k.width, k.height)
        return arm_offset(frame, task.colour, min_pixels=params.min_region_pixels)

    def step(hover: np.ndarray, observed: tuple[float, float, float]) -> tuple[np.ndarray, bool]:
        """One Q action; returns the new hover point and whether it said CATCH."""
        w, h = outcome.image_size
        state = model((observed[0] / (w / 2), observed[1] / (h / 2)))
        action = policy.greedy(state)
        if action is Action.CATCH:
            robot.wait(params.move_seconds)
            return hover, True
        moved = nudge(hover, int(action), step=params.step, geometry=g)
        if not within_reach(moved, g, margin=0.005):
            if params.follow_with_base and action in (Action.UP, Action.DOWN):
                # the arm cannot reach further out (in): the base carries it there
                sign = 1.0 if action is Action.UP else -1.0
                robot.drive(sign * params.step / params.move_seconds, 0.0)
                robot.wait(params.move_seconds)
                robot.drive(0.0, 0.0)
                outcome.base_moves += 1
                return hover, False
            outcome.out_of_reach_moves += 1
            robot.wait(params.move_seconds)
            return hover, False
        outcome.moves += 1
        _line_to(robot, moved, 0.0, params.move_seconds)
        return moved, False

    try:
        phase("find")
        seen, _ = _find(robot, task, gp)
        if seen is None:
            raise GripFailure("not_found", f"no {task.target} in view")
        target_world = seen.centre
        if not _in_range(robot, target_world, gp):
            phase("approach")
            _drive_to(robot, target_world[:2], gp)
            seen = _sight(robot, task, gp) or seen
            target_world = seen.centre
        p = _to_base(robot, target_world)
        hover = np.array([p[0], p[1], seen.height + gp.hover_clearance])
        if not within_reach(hover, g, margin=0.005):
            raise GripFailure("unreachable", f"hover point {np.round(hover, 3).tolist()}")
        phase("acquire")
        _arm_over(robot, hover, 0.0, 1.2)
        for _ in range(params.acquire_steps):
            observed = look()
            if observed is None:
                raise GripFailure("lost_in_arm_camera", "not in the arm camera's view")
            hover, centred = step(hover, observed)
            if centred:
                break
            outcome.acquire_steps += 1
        else:
            raise GripFailure("not_centred", f"{params.acquire_steps} steps")

        phase("track")
        t_end = robot.time + seconds
        lost_run = 0
        while robot.time < t_end - 1e-9:
            observed = look()
            outcome.frames += 1
            if on_step is not None:
                on_step(robot, None if observed is None else observed[2])
            if observed is None:
                outcome.lost_frames += 1
                lost_run += 1
                if lost_run > params.max_lost_frames:
                    raise GripFailure("lost_in_arm_camera",
                                      f"{lost_run} frames in a row without the object")
                robot.wait(params.move_seconds)
                continue
            lost_run = 0
            outcome.offsets_px.append(round(observed[2], 2))
            hover, _ = step(hover, observed)
        outcome.success = True
        phase("done")
    except GripFailure as failure:
        run.fail(failure.cause)
    except ValueError as exc:  # an IK or vision step refused its input
        run.fail(f"error: {exc}")
    finally:
        offsets = outcome.offsets_px
        outcome.seconds = seconds
        if offsets:
            outcome.mean_offset_px = round(float(np.mean(offsets)), 2)
            outcome.max_offset_px = round(float(np.max(offsets)), 2)
            outcome.final_offset_px = offsets[-1]
            w, h = outcome.image_size
            outcome.mean_offset_norm = round(outcome.mean_offset_px / math.hypot(w / 2, h / 2), 4)
        if params.rest_after and robot.rest_pose:
            _joints_to(robot, robot.rest_pose, 1.2)
        run.record_times()
    return outcome


__all__ = [
    "DEFAULT_TRACK_SECONDS",
    "PointOutcome",
    "PointParams",
    "TrackOutcome",
    "TrackParams",
    "arm_offset",
    "point_at",
    "pointing_error",
    "pointing_pose",
    "target_task",
    "track",
]
