"""The find-approach-grip skill (seed 001 §IV.C-D, seed 000 §2D) as phases.

For a target such as "put the red cube on the table" the skill

1. **find**: looks for it in the head camera (colour, and kind when vision
   tells one), turning the base to search; nothing that fits -> "not_found"
   or, if an object of that colour is there but of another kind,
   "wrong_kind" with what it sees instead; several that fit -> "ambiguous"
   with the candidates (left / right);
2. **approach**: drives until the object is in the arm's grasp range;
3. **centre**: centres it in the arm camera with the learned Q-policy;
4. **verify**: names its kind from straight above (arm camera and depth,
   :func:`teachbot.agent.skills.sensing.kind_from_above`); an object of
   another kind is never gripped ("wrong_kind", with what it is);
5. **grasp**, **lift**, and for bring / put **carry** and **place**.

Only the :class:`~teachbot.robot.base.Robot` interface is used; ``success`` is
the robot's own belief, which the simulator's evaluation checks separately.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

from teachbot.agent.skills.drives import CARRY_BACK_OFFS, plan_drive
from teachbot.agent.skills.motion import (
    BaseParams,
    Footprint,
    arm_over,
    drive_by,
    drive_to,
    in_grasp_range,
    line_to,
    rest_arm,
    segment_distance,
    to_base,
    to_world,
)
from teachbot.agent.skills.policy import default_centring_policy
from teachbot.agent.skills.run import SkillFailure, SkillRun, run_phases
from teachbot.agent.skills.sensing import (
    ArmView,
    KindParams,
    Look,
    SenseParams,
    Sighting,
    arm_view,
    kind_from_above,
    look_for,
    narrow_side,
    search,
)
from teachbot.agent.skills.target import Target
from teachbot.agent.skills.views import (
    ROLLING_KINDS,
    ClearanceParams,
    Neighbour,
    execute,
)
from teachbot.control.kinematics import forward_kinematics, nudge, within_reach
from teachbot.control.qlearning import Action, QLearner, SeedStateModel
from teachbot.robot.base import Robot


@dataclass(frozen=True)
class GripParams:
    """Tunable numbers of the skill (metres, seconds, normalised image units)."""

    stand_off: float = 0.20  # horizontal distance yaw axis -> object after driving
    reach_margin: float = 0.02
    hover_clearance: float = 0.10  # grasp point above the object's top while centring
    centre_threshold: float = 0.1  # dead band of the seed's state 5 (normalised)
    centre_step: float = 0.008  # arm move of one Q action
    max_centre_steps: int = 40
    open_margin: float = 0.03  # opening beyond the measured width
    lift: float = 0.12
    search_turn: float = math.radians(40)
    max_search_turns: int = 9
    min_region_pixels: int = 12
    min_area_fraction: float = 0.0002  # head camera: far objects are small
    head_depth: bool = True  # False: locate by seed 001 eq. 24-25 from RGB alone
    drive_speed: float = 0.25
    turn_speed: float = 1.2
    drive_timeout: float = 25.0
    verify_kind: bool = True  # name the kind from above before gripping
    clearance: float = 0.03  # least gap kept between the base and another object's footprint
    slow_radius: float = 0.35  # a sphere (it rolls) this near the way slows the base ...
    slow_speed: float = 0.10  # ... to this, m/s

    @property
    def sense(self) -> SenseParams:
        return SenseParams(min_region_pixels=self.min_region_pixels,
                           min_area_fraction=self.min_area_fraction, head_depth=self.head_depth,
                           search_turn=self.search_turn, max_search_turns=self.max_search_turns)

    @property
    def base(self) -> BaseParams:
        return BaseParams(drive_speed=self.drive_speed, turn_speed=self.turn_speed,
                          drive_timeout=self.drive_timeout)

    @property
    def slow_base(self) -> BaseParams:
        """The base moves near a rolling object."""
        return BaseParams(drive_speed=min(self.slow_speed, self.drive_speed),
                          turn_speed=self.turn_speed, drive_timeout=self.drive_timeout * 2)

    @property
    def footprint(self) -> Footprint:
        return Footprint(margin=self.clearance)

    @property
    def clearance_params(self) -> ClearanceParams:
        """The view planner's clearance numbers for the approach and the carry
        (:func:`teachbot.agent.skills.views.plan_views`)."""
        return ClearanceParams(clearance=self.clearance, slow_radius=self.slow_radius,
                               slow_speed=min(self.slow_speed, self.drive_speed))


@dataclass
class GripOutcome:
    """What happened. ``final_object_position`` is the robot's own estimate
    (world frame), ``success`` its own belief. ``alternatives`` are the objects
    it saw instead of an absent target ("red cylinder"); ``candidates`` the
    objects that all fitted an ambiguous one."""

    task: str
    success: bool
    target: str
    final_object_position: list[float] | None
    sim_seconds: float
    wall_seconds: float
    failure_cause: str | None = None
    estimated_width: float | None = None
    estimated_height: float | None = None
    distance_depth: float | None = None
    distance_eq24: float | None = None
    centring_steps: int = 0
    seen_kind: str | None = None
    kind_features: dict[str, float] = field(default_factory=dict)
    alternatives: list[str] = field(default_factory=list)
    candidates: list[dict] = field(default_factory=list)
    search_turns: int = 0
    obstacles: list[list[float]] = field(default_factory=list)
    drives: list[dict] = field(default_factory=list)  # the planned drives: goal, heading, gap
    phases: list[tuple[str, float]] = field(default_factory=list)

    def to_dict(self) -> dict:
        return asdict(self)


@dataclass
class GripContext:
    """What the phases of one grip share."""

    robot: Robot
    target: Target
    params: GripParams
    places: Mapping[str, tuple[float, float, float]]
    policy: QLearner
    outcome: Any
    run: SkillRun
    kind_params: KindParams = field(default_factory=KindParams)
    seen: Sighting | None = None
    doubt: bool = False  # the head camera saw another kind: only the view from above may clear it
    obstacles: list = field(default_factory=list)  # other objects seen, world (x, y)
    neighbours: list = field(default_factory=list)  # the same as views.Neighbour (size, kind)
    rolling: list = field(default_factory=list)  # those of them that roll (spheres), world (x, y)
    target_world: np.ndarray | None = None
    hover: np.ndarray | None = None
    view: ArmView | None = None
    roll: float = 0.0
    height: float = 0.0
    grasp: np.ndarray | None = None
    carry_z: float = 0.0


def _name(colour: str | None, kind: str | None) -> str:
    return " ".join(w for w in (colour, kind or "object") if w)


# ---------------------------------------------------------------------------
# Phases shared by the skills that find and inspect an object


def find(ctx) -> None:
    """Search the head camera for the target; fail honestly when nothing or
    several fit (see the module docstring)."""
    look: Look
    look, ctx.outcome.search_turns = search(ctx.robot, ctx.target, ctx.params.sense,
                                            ctx.params.base)
    others = [_name(s.region.colour, s.kind) for s in look.others]
    if not look.fits:
        ctx.outcome.alternatives = others
    if not look.fits and others and wants_verify(ctx):
        # the head camera says another kind: the arm camera from above (which
        # tells kinds better) has the last word, on the likeliest one
        ctx.seen, ctx.doubt = look.others[0], True
        ctx.target_world = ctx.seen.centre
        _note_obstacles(ctx, look)
        return
    if not look.fits:
        cause = "wrong_kind" if others else "not_found"
        raise SkillFailure(cause, f"no {ctx.target.target} in view after "
                           f"{ctx.outcome.search_turns} turns")
    if len(look.fits) > 1:
        ctx.outcome.candidates = [s.describe() for s in look.fits]
        raise SkillFailure("ambiguous", f"{len(look.fits)} objects fit {ctx.target.target}")
    ctx.seen = look.fits[0]
    ctx.target_world = ctx.seen.centre
    _note_obstacles(ctx, look)


def _note_obstacles(ctx, look: Look) -> None:
    """The other objects seen, world (x, y): what the drives go round."""
    centre = ctx.seen.centre[:2]
    others = [s for s in look.everything if float(np.linalg.norm(s.centre[:2] - centre)) > 0.05]
    ctx.obstacles = [s.centre[:2].copy() for s in others]
    min_radius = ctx.params.clearance_params.min_radius
    ctx.neighbours = [Neighbour(s.centre[:2].astype(float).copy(),
                                max(float(s.width) / 2, min_radius), float(s.height),
                                s.kind or s.region.kind) for s in others]
    ctx.rolling = [s.centre[:2].copy() for s in others
                   if (s.kind or s.region.kind) in ROLLING_KINDS]
    ctx.outcome.obstacles = [[round(float(v), 3) for v in o] for o in ctx.obstacles]


def _base_for(ctx, goal_xy: np.ndarray) -> BaseParams:
    """Slow base moves when a rolling object lies near the way to ``goal_xy``."""
    here = np.array(ctx.robot.base_pose()[:2])
    goal = np.asarray(goal_xy, dtype=float)[:2]
    near = any(segment_distance(np.asarray(o)[:2], here, goal) < ctx.params.slow_radius
               for o in ctx.rolling)
    return ctx.params.slow_base if near else ctx.params.base


def in_range(ctx) -> bool:
    p = ctx.params
    return in_grasp_range(ctx.robot, ctx.target_world, stand_off=p.stand_off,
                          reach_margin=p.reach_margin, hover_clearance=p.hover_clearance)


def _relook(ctx) -> Sighting | None:
    """The fitting sighting nearest to the last estimate (after a drive)."""
    look = look_for(ctx.robot, ctx.target, ctx.params.sense)
    pool = look.fits + (look.others if ctx.doubt else [])
    if not pool:
        return None
    return min(pool, key=lambda s: float(np.linalg.norm(s.centre[:2] - ctx.target_world[:2])))


def planned_drive(ctx, goal_xy: np.ndarray, back_offs: tuple[float, ...] = (0.0,)) -> None:
    """Bring the base ``stand_off`` from ``goal_xy`` (world x, y) facing it,
    keeping clear of the other objects seen (:func:`plan_drive`: a straight
    back-off, then the view planner's stand point and way there -- bearings
    round the goal, stand-offs a little nearer or further, a point beside an
    object in the way; base box, corridor, the arc of each turn and the arm's
    plane checked against each neighbour's footprint), carried out on
    odometry, then the last centimetres on the goal's bearing. Without
    neighbours the drive is straight."""
    robot, p = ctx.robot, ctx.params
    goal = np.asarray(goal_xy, dtype=float)[:2]
    change = 0.0
    base = _base_for(ctx, goal)
    if ctx.neighbours:
        back, plan = plan_drive(robot, goal, p.stand_off, ctx.neighbours, p.clearance_params,
                                back_offs)
        base = p.slow_base if plan.slow else p.base
        ctx.outcome.drives.append({
            "goal": [round(float(v), 3) for v in goal], "back_off": back,
            "heading_offset_deg": plan.heading_offset_deg,
            "stand_off_change": plan.stand_off_change,
            "clearance": None if math.isinf(plan.clearance) else round(float(plan.clearance), 3),
            "slow": plan.slow})
        if back > 0:
            drive_by(robot, -back, base)
        execute(robot, plan.moves, base)
        change = plan.stand_off_change
    drive_to(robot, goal, p.stand_off + change, base)


def _close_in(ctx, drive: Callable[[Any], None]) -> None:
    """``drive`` the base towards the target, then look again from close by and
    finish the last centimetres straight if it is not yet in grasp range."""
    p = ctx.params
    drive(ctx)
    if p.head_depth:
        # look again from close by; without depth the base hides the object's
        # foot at this range, so the far estimate (in the world frame, through
        # odometry) is kept for the arm camera to refine
        seen = _relook(ctx)
        if seen is None:
            raise SkillFailure("lost_after_approach", "target left the head camera's view")
        ctx.seen, ctx.target_world = seen, seen.centre
    if not in_range(ctx):
        drive_to(ctx.robot, ctx.target_world[:2], p.stand_off, _base_for(ctx, ctx.target_world))
        if p.head_depth:
            seen = _relook(ctx) or ctx.seen
            ctx.seen, ctx.target_world = seen, seen.centre


def approach(ctx) -> None:
    """Drive until the object is in the arm's grasp range (a planned drive,
    :func:`planned_drive`), looking again on the way: the grip's approach."""
    _close_in(ctx, lambda c: planned_drive(c, c.target_world[:2]))


def approach_straight(ctx) -> None:
    """The approach of the skills that carry nothing (point, track): the base
    drives straight, heading chosen round the obstacles seen
    (:func:`~teachbot.agent.skills.motion.drive_to`). The planned drive was
    measured for gripping only; in the demo's tracking (seed 21) its stand
    point left the arm following a slid mug into a sphere, which the straight
    approach does not."""
    p = ctx.params
    _close_in(ctx, lambda c: drive_to(c.robot, c.target_world[:2], p.stand_off,
                                      _base_for(c, c.target_world), obstacles=c.obstacles,
                                      footprint=p.footprint))


def centre(ctx) -> None:
    """Arm over the object, then centre it in the arm camera with the Q-policy."""
    robot, p, g = ctx.robot, ctx.params, ctx.robot.geometry
    base_p = to_base(robot, ctx.target_world)
    if not within_reach(base_p, g, margin=p.reach_margin / 2):
        raise SkillFailure("unreachable", f"target at {np.round(base_p, 3).tolist()} (base frame)")
    model = SeedStateModel(threshold=p.centre_threshold)
    hover = np.array([base_p[0], base_p[1], ctx.seen.height + p.hover_clearance])
    arm_over(robot, hover, 0.0, 1.2)
    robot.set_gripper(g.max_opening)
    raised = False
    colour = ctx.seen.region.colour if ctx.target.colour is None else ctx.target.colour
    for step in range(p.max_centre_steps + 1):
        view = arm_view(robot.frame("arm", depth=True), colour, min_pixels=p.min_region_pixels)
        if view is not None and ctx.target.colour is None:
            colour = view.region.colour
        if view is None and not raised:
            # not in view: look once from higher up, where the view is wider
            raised = True
            hover = hover + np.array([0.0, 0.0, 0.06])
            if within_reach(hover, g):
                line_to(robot, hover, 0.0, 0.4)
                robot.wait(0.1)
                view = arm_view(robot.frame("arm", depth=True), colour,
                                min_pixels=p.min_region_pixels)
        if view is None:
            raise SkillFailure("lost_in_arm_camera", f"after {step} centring steps")
        action = ctx.policy.greedy(model((view.ex, view.ey, min(view.d_top, 1.0))))
        if action is Action.CATCH:
            break
        ctx.outcome.centring_steps += 1
        hover = nudge(hover, int(action), step=p.centre_step, geometry=g)
        line_to(robot, hover, 0.0, 0.12)
        robot.wait(0.05)
    else:
        raise SkillFailure("not_centred", f"{p.max_centre_steps} steps")
    ctx.view, ctx.hover = view, hover


def verify(ctx) -> None:
    """Name the kind from above; an object the target does not accept is left
    alone. A view too coarse to tell leaves the kind unknown (``seen_kind``
    None) and the skill goes on: the head camera's choice stands."""
    kind, features = kind_from_above(ctx.view, ctx.kind_params)
    if kind is None and ctx.hover is not None:
        kind, features = _closer_look(ctx) or (kind, features)
    ctx.outcome.seen_kind, ctx.outcome.kind_features = kind, features
    fits = ctx.target.accepts(kind)
    if fits is False or (fits is None and ctx.doubt):
        ctx.outcome.alternatives = [_name(ctx.view.region.colour, kind or ctx.seen.kind)]
        raise SkillFailure("wrong_kind", f"that is a {kind or ctx.seen.kind}, not a "
                           f"{ctx.target.kind}")
    ctx.outcome.alternatives = []


def _closer_look(ctx) -> tuple[str | None, dict] | None:
    """Too few pixels to tell the kind: look again from nearer (the object's
    top ``hover_clearance`` / 2 below the camera's usual height), then go back."""
    robot, p = ctx.robot, ctx.params
    closer = ctx.hover - np.array([0.0, 0.0, p.hover_clearance / 2])
    if not within_reach(closer, robot.geometry):
        return None
    line_to(robot, closer, 0.0, 0.4)
    robot.wait(0.1)
    colour = ctx.target.colour or ctx.view.region.colour
    view = arm_view(robot.frame("arm", depth=True), colour, min_pixels=p.min_region_pixels)
    line_to(robot, ctx.hover, 0.0, 0.4)
    robot.wait(0.1)
    return None if view is None else kind_from_above(view, ctx.kind_params)


def wants_verify(ctx) -> bool:
    return bool(ctx.params.verify_kind and ctx.target.kind)


# ---------------------------------------------------------------------------
# Grip phases


def _measure(ctx) -> None:
    """Grasp point, roll and width from the centred arm-camera view."""
    robot, view = ctx.robot, ctx.view
    cx, cy = view.region.centroid
    top_world = view.frame.point_in_world(cx, cy, view.d_top)
    cam_z = float(view.frame.pose[2, 3])
    ctx.height = max(cam_z - view.d_top, 0.01)
    ctx.roll, width = narrow_side(view.region, view.d_top, view.frame)
    ctx.outcome.estimated_width, ctx.outcome.estimated_height = width, ctx.height
    p = to_base(robot, top_world)
    z_grasp = max(ctx.height / 2, ctx.height - 0.035, 0.017)
    ctx.grasp = np.array([p[0], p[1], z_grasp])
    if not within_reach(ctx.grasp, robot.geometry):
        raise SkillFailure("unreachable", f"grasp point {np.round(ctx.grasp, 3).tolist()}")


def grasp(ctx) -> None:
    """Open to the size, descend, close."""
    _measure(ctx)
    robot, g, roll = ctx.robot, ctx.robot.geometry, ctx.roll
    robot.set_gripper(min(ctx.outcome.estimated_width + ctx.params.open_margin, g.max_opening))
    line_to(robot, np.array([ctx.grasp[0], ctx.grasp[1], ctx.hover[2]]), roll, 0.4)
    robot.wait(0.2)
    line_to(robot, ctx.grasp, roll, 0.8)
    robot.wait(0.15)
    robot.set_gripper(0.0)
    robot.wait(0.6)
    if robot.gripper_opening() < 0.008:
        raise SkillFailure("missed_grasp", "the fingers closed on nothing")


def lift(ctx) -> None:
    robot, grasp_point = ctx.robot, ctx.grasp
    ctx.carry_z = grasp_point[2] + ctx.params.lift
    if ctx.target.place is not None:
        ctx.carry_z = max(ctx.carry_z, ctx.places[ctx.target.place][2] + grasp_point[2] + 0.08)
    line_to(robot, np.array([grasp_point[0], grasp_point[1], ctx.carry_z]), ctx.roll, 0.8)
    robot.wait(0.3)
    if robot.gripper_opening() < 0.008:
        raise SkillFailure("dropped", "the object slipped out while lifting")
    if ctx.target.place is None:
        held = forward_kinematics(robot.joint_states().positions, robot.geometry)["grasp"]
        ctx.outcome.final_object_position = to_world(robot, held).round(4).tolist()
        ctx.outcome.success = True


def carry(ctx) -> None:
    px, py, _ = ctx.places[ctx.target.place]
    planned_drive(ctx, np.array([px, py]), CARRY_BACK_OFFS)
    if ctx.robot.gripper_opening() < 0.008:
        raise SkillFailure("dropped", "the object fell while carrying")


def place(ctx) -> None:
    robot, g, roll = ctx.robot, ctx.robot.geometry, ctx.roll
    px, py, pz = ctx.places[ctx.target.place]
    goal = to_base(robot, np.array([px, py, pz]))
    line_to(robot, np.array([goal[0], goal[1], ctx.carry_z]), roll, 0.8)
    release = np.array([goal[0], goal[1], pz + ctx.grasp[2] + 0.004])
    if not within_reach(release, g):
        raise SkillFailure("place_unreachable", f"{np.round(release, 3).tolist()}")
    line_to(robot, release, roll, 0.8)
    robot.wait(0.2)
    if robot.gripper_opening() < 0.008:
        raise SkillFailure("dropped", "the object fell before it was put down")
    robot.set_gripper(g.max_opening)
    robot.wait(0.5)
    released = to_world(robot, forward_kinematics(robot.joint_states().positions, g)["grasp"])
    line_to(robot, np.array([release[0], release[1], ctx.carry_z]), roll, 0.6)
    rest_arm(robot)  # clear the head camera's view for the next task
    released[2] = pz + ctx.height / 2
    ctx.outcome.final_object_position = released.round(4).tolist()
    ctx.outcome.success = True


def _places_something(ctx) -> bool:
    return ctx.target.place is not None


#: The grip skill's phases, in order (name, function, condition).
GRIP_PHASES = (
    ("find", find, None),
    ("approach", approach, lambda ctx: not in_range(ctx)),
    ("centre", centre, None),
    ("verify", verify, wants_verify),
    ("grasp", grasp, None),
    ("lift", lift, None),
    ("carry", carry, _places_something),
    ("place", place, _places_something),
)


def find_approach_grip(
    robot: Robot,
    task: Target,
    *,
    places: Mapping[str, tuple[float, float, float]] | None = None,
    policy: QLearner | None = None,
    params: GripParams | None = None,
    kind_params: KindParams | None = None,
    on_phase: Callable[[str, Robot], None] | None = None,
) -> GripOutcome:
    """Run the whole skill for ``task`` on ``robot`` and report the outcome.

    Parameters
    ----------
    robot : Robot
    task : Target
        Verb grip / bring / put (any other verb grips).
    places : mapping, optional
        Placement points ``name -> (x, y, surface z)`` in the world frame
        (needed for "bring" and "put").
    policy : QLearner, optional
        Centring policy over the seed's five states (default:
        :func:`~teachbot.agent.skills.policy.default_centring_policy`).
    params : GripParams, optional
    kind_params : KindParams, optional
    on_phase : callable, optional
        Called with ``(phase name, robot)`` as each phase starts (key images).

    Returns
    -------
    GripOutcome
        Never raises for a failed grip: the cause is in ``failure_cause``.
        Bad arguments (an unknown place) raise ValueError.
    """
    params = params or GripParams()
    if not isinstance(task, Target):
        raise ValueError(f"task must be a Target, got {type(task).__name__}")
    if task.place is not None and (places is None or task.place not in places):
        known = ", ".join(places or {})
        raise ValueError(f"unknown place {task.place!r}; this robot knows: {known or 'none'}")
    policy = policy or default_centring_policy(threshold=params.centre_threshold)
    outcome = GripOutcome(task=task.text, success=False, target=task.target,
                          final_object_position=None, sim_seconds=0.0, wall_seconds=0.0)
    ctx = GripContext(robot, task, params, places or {}, policy, outcome,
                      SkillRun(robot, outcome, on_phase), kind_params or KindParams())

    def record(ctx: GripContext) -> None:
        if ctx.seen is not None:
            d = ctx.seen.distance_depth
            outcome.distance_depth = None if math.isnan(d) else d
            outcome.distance_eq24 = ctx.seen.distance_eq24
            if outcome.estimated_width is None:
                outcome.estimated_width, outcome.estimated_height = ctx.seen.width, \
                    ctx.seen.height

    return run_phases(ctx, GRIP_PHASES, finally_=record)


def _hold_measures(ctx) -> None:
    """The carry's numbers for an object already held (from the grip's estimate)."""
    robot = ctx.robot
    if robot.gripper_opening() < 0.008:
        raise SkillFailure("not_holding", "the fingers hold nothing")
    h = ctx.height
    z_grasp = max(h / 2, h - 0.035, 0.017)
    q = robot.joint_states().positions
    held = forward_kinematics(q, robot.geometry)["grasp"]
    ctx.grasp = np.array([held[0], held[1], z_grasp])
    ctx.roll = float(q.get("roll", 0.0))
    ctx.carry_z = max(float(held[2]), ctx.places[ctx.target.place][2] + z_grasp + 0.08)
    line_to(robot, np.array([held[0], held[1], ctx.carry_z]), ctx.roll, 0.5)


def put_held(
    robot: Robot,
    task: Target,
    *,
    height: float,
    places: Mapping[str, tuple[float, float, float]],
    params: GripParams | None = None,
    obstacles=(),
    on_phase: Callable[[str, Robot], None] | None = None,
) -> GripOutcome:
    """Carry the object the fingers already hold (``height`` tall, as the grip
    measured it) to ``task.place`` and put it down: the carry and place
    phases of :func:`find_approach_grip` alone. Fails ``not_holding`` when the
    fingers are empty and ``dropped`` when the object falls on the way."""
    params = params or GripParams()
    if task.place is None or task.place not in places:
        raise ValueError(f"unknown place {task.place!r}; this robot knows: {', '.join(places)}")
    outcome = GripOutcome(task=task.text, success=False, target=task.target,
                          final_object_position=None, sim_seconds=0.0, wall_seconds=0.0,
                          estimated_height=height)
    xy = [np.asarray(o, dtype=float)[:2] for o in obstacles]
    radius = max(Footprint().object_radius, params.clearance_params.min_radius)
    ctx = GripContext(robot, task, params, places, default_centring_policy(), outcome,
                      SkillRun(robot, outcome, on_phase), height=float(height),
                      obstacles=xy, neighbours=[Neighbour(o, radius, 0.1) for o in xy])
    return run_phases(ctx, (("hold", _hold_measures, None), ("carry", carry, None),
                            ("place", place, None)))


__all__ = ["GRIP_PHASES", "GripContext", "GripOutcome", "GripParams", "approach", "centre",
           "find", "find_approach_grip", "grasp", "in_range", "lift", "put_held", "verify"]
