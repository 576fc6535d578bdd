"""The find-approach-grip skill (seed 001 §IV.C-D, seed 000 §2D).

Given a task such as "put the red cube on the table", the skill

1. **finds** the target by colour (and, as a preference, shape) in the head
   camera with the vision pipeline (:func:`teachbot.vision.segment.extract_regions`,
   :func:`teachbot.vision.shape.label_shapes`), searching by turning the base
   when it is not in view;
2. **estimates** its position and size from the depth image (back-projection)
   and its ground distance also by seed 001 eq. 24-25
   (:func:`teachbot.vision.geometry.distance_from_height`, reported alongside);
3. **approaches**: if the object is outside the arm's grasp range
   (:func:`teachbot.control.kinematics.within_reach`), drives the base until it
   is, then looks again;
4. **centres** it in the arm camera with the learned Q-policy (seed 000 §2D:
   states from the offset against a threshold, actions left/right/up/down/catch),
   then refines the grasp point by back-projecting the centred region;
5. turns the wrist to the object's narrow side, **opens** the gripper to the
   measured size plus a margin, **descends**, **closes**, **lifts**;
6. **carries** it to a placement point and **releases** it (tasks "bring" and
   "put"), or holds it up (task "grip").

Only the :class:`~teachbot.robot.base.Robot` interface is used: camera frames
with depth, odometry, joint targets, gripper, wheels. Ground truth never
enters; the outcome's ``success`` is the robot's own belief, which the
simulator's evaluation checks separately.
"""

from __future__ import annotations

import functools
import math
import re
import time
from collections.abc import Callable, Mapping
from dataclasses import asdict, dataclass, field

import cv2
import numpy as np

from teachbot.control.kinematics import (
    TOP_DOWN,
    ArmGeometry,
    forward_kinematics,
    inverse_kinematics,
    nudge,
    within_reach,
)
from teachbot.control.qlearning import (
    Action,
    QLearner,
    SeedStateModel,
    SimulatedTeacher,
    train_until_optimal,
)
from teachbot.control.tracking_env import TrackingEnv
from teachbot.robot.base import Frame, Robot
from teachbot.types import Command, Intent, Region
from teachbot.vision.colour import COLOUR_NAMES
from teachbot.vision.geometry import distance_from_height, metric_size, pixel_ray
from teachbot.vision.segment import extract_regions
from teachbot.vision.shape import label_shapes

#: Task words for object kinds -> the kinds they name and the 2-D shape labels
#: the head camera may see them as (a soft preference only: colours are unique
#: in the simulated scenes, and an oblique view distorts shapes).
KIND_WORDS: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {
    "cube": (("cube",), ("square", "rectangle")),
    "block": (("cube", "box"), ("square", "rectangle")),
    "box": (("box",), ("rectangle", "square")),
    "cylinder": (("cylinder",), ("rectangle", "square", "circle")),
    "disc": (("disc",), ("circle", "rectangle")),
    "disk": (("disc",), ("circle", "rectangle")),
    "prism": (("prism",), ("triangle",)),
    "triangle": (("prism",), ("triangle",)),
    "sphere": (("sphere", "ball"), ("circle",)),
    "ball": (("ball", "sphere"), ("circle",)),
    "can": (("can",), ("rectangle",)),
    "mug": (("mug",), ("rectangle", "square")),
    "cup": (("mug",), ("rectangle", "square")),
    "banana": (("banana",), ("rectangle",)),
}

VERBS: dict[str, str] = {
    "grip": "grip", "grab": "grip", "pick": "grip", "take": "grip", "grasp": "grip",
    "bring": "bring", "fetch": "bring", "put": "put", "place": "put", "move": "put",
}


@dataclass(frozen=True)
class GripTask:
    """What to do: ``verb`` in grip/bring/put, the target's colour and kind
    word, and for "put" the placement point's name."""

    verb: str
    colour: str
    kind: str
    place: str | None = None

    @property
    def target(self) -> str:
        return f"{self.colour} {self.kind}"

    @property
    def text(self) -> str:
        """The task as a sentence, e.g. "put the red cube on the table"."""
        if self.place is None:
            return f"{self.verb} the {self.target}"
        preposition = {"table": "on", "tray": "in"}.get(self.place, "to")
        return f"{self.verb} the {self.target} {preposition} the {self.place}"

    @classmethod
    def from_text(cls, text: str, *, places: tuple[str, ...] = ("table", "tray", "user")
                  ) -> GripTask:
        """Parse "grip/bring/put the <colour> <shape> [on/in/to the <place>]".

        Raises
        ------
        ValueError
            Saying which part was missing or unknown and what is accepted.
        """
        words = re.findall(r"[a-z]+", text.lower())
        verb = next((VERBS[w] for w in words if w in VERBS), None)
        colour = next((w for w in words if w in COLOUR_NAMES and w != "grey"), None)
        kind = next((w for w in words if w in KIND_WORDS), None)
        place = next((w for w in words if w in places), None)
        problems = []
        if verb is None:
            problems.append(f"no verb (one of {', '.join(sorted(VERBS))})")
        if colour is None:
            problems.append(f"no colour (one of {', '.join(COLOUR_NAMES[1:])})")
        if kind is None:
            problems.append(f"no object (one of {', '.join(sorted(KIND_WORDS))})")
        if problems:
            raise ValueError(f"cannot read task {text!r}: " + "; ".join(problems))
        if verb == "bring":
            place = place or "user"
        if verb == "put" and place is None:
            raise ValueError(f"task {text!r} says put but not where (one of {', '.join(places)})")
        if verb == "grip":
            place = None
        return cls(verb=verb, colour=colour, kind=kind, place=place)


#: 2-D shape words (seed 000's shape classes) -> the object kind they stand for.
SHAPE_TO_KIND: dict[str, str] = {"square": "cube", "rectangle": "box", "circle": "disc",
                                 "triangle": "prism", "round": "ball", "sphere": "sphere"}
_INTENT_VERBS = {Intent.GRIP: "grip", Intent.BRING: "bring", Intent.PUT: "put"}


def task_from_command(command: Command, *, places: tuple[str, ...] = ("table", "tray", "user")
                      ) -> GripTask:
    """A :class:`GripTask` from a parsed :class:`~teachbot.types.Command` (English or
    Arabic, from :mod:`teachbot.language`).

    Raises
    ------
    ValueError
        If the intent is not grip / bring / put, or the colour, the object or
        (for put) a known place is missing; the message says which.
    """
    verb = _INTENT_VERBS.get(command.intent)
    if verb is None:
        raise ValueError(f"command {command.text!r} is a {command.intent.value!r}, not "
                         "grip / bring / put")
    obj = command.object
    kind = obj.type if obj.type in KIND_WORDS else SHAPE_TO_KIND.get(obj.shape or "")
    problems = []
    if obj.colour is None:
        problems.append("no colour")
    if kind is None:
        problems.append(f"no object the gripper knows (type {obj.type!r}, shape {obj.shape!r}; "
                        f"known: {', '.join(sorted(KIND_WORDS))})")
    place = command.target_place or obj.place
    if verb == "bring":
        place = "user"
    elif verb == "grip":
        place = None
    elif place not in places:
        problems.append(f"no known place (got {place!r}; known: {', '.join(places)})")
    if problems:
        raise ValueError(f"cannot run {command.text!r}: " + "; ".join(problems))
    return GripTask(verb=verb, colour=obj.colour, kind=kind, place=place)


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


@dataclass
class GripOutcome:
    """What happened. ``final_object_position`` is the robot's own estimate
    (world frame), ``success`` its own belief."""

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
    phases: list[tuple[str, float]] = field(default_factory=list)

    def to_dict(self) -> dict:
        return asdict(self)


class GripFailure(RuntimeError):
    """A step of the skill could not be done; ``cause`` is a short code."""

    def __init__(self, cause: str, detail: str = "") -> None:
        super().__init__(f"{cause}: {detail}" if detail else cause)
        self.cause = cause


class SkillRun:
    """What every skill does around its steps: the phase log, the two clocks, and
    how a failed step ends it (:meth:`fail`: stop the robot, record the cause,
    phase "failed"). ``outcome`` needs ``phases``, ``failure_cause``,
    ``sim_seconds`` and ``wall_seconds``."""

    def __init__(self, robot: Robot, outcome, on_phase: Callable | None = None) -> None:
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


# ---------------------------------------------------------------------------
# The centring policy


@functools.lru_cache(maxsize=4)
def default_centring_policy(seed: int = 0, threshold: float = 0.1) -> QLearner:
    """A Q-policy for the seed's 5 states, learnt with a simulated teacher on the
    abstract tracking env (a few milliseconds); cached per ``(seed, threshold)``.

    Raises RuntimeError if the greedy policy did not become optimal.
    """
    env = TrackingEnv(threshold=threshold)
    model = SeedStateModel(threshold=threshold)
    learner = QLearner(seed=seed)
    teacher = SimulatedTeacher(threshold=threshold, budget=200, seed=seed)
    result = train_until_optimal(env, learner, model, teacher=teacher, seed=seed)
    if not result.optimal:
        raise RuntimeError(f"centring policy not optimal after {result.episodes} episodes")
    return learner


# ---------------------------------------------------------------------------
# Perception helpers


def _world_points(frame: Frame, mask: np.ndarray) -> np.ndarray:
    """World points (N, 3) of the mask's pixels that have finite depth."""
    if frame.depth is None:
        raise ValueError("the frame has no depth")
    ys, xs = np.nonzero(mask & np.isfinite(frame.depth))
    if xs.size == 0:
        return np.zeros((0, 3))
    d = frame.depth[ys, xs].astype(float)
    k = frame.intrinsics
    cam = np.stack([(xs - k.cx) * d / k.fx, (ys - k.cy) * d / k.fy, d, np.ones_like(d)])
    return (frame.pose @ cam)[:3].T


def _pick_region(regions: list[Region], shapes: tuple[str, ...], min_pixels: int,
                 height: int | None = None) -> Region | None:
    # The head camera sees the robot's own base along its bottom edge; nothing
    # the robot can reach reaches that edge, so regions touching it are its body.
    candidates = [r for r in regions if r.area >= min_pixels
                  and (height is None or r.bbox[1] + r.bbox[3] < height - 1)]
    if not candidates:
        return None
    try:
        label_shapes(candidates)
    except (OSError, ValueError):
        # no trained shape model available: colour alone decides (colours are
        # unique targets in the simulated scenes)
        pass
    # Shape agreement first, then size: colours are unique targets, shape breaks ties.
    return max(candidates, key=lambda r: (r.shape in shapes, r.area))


@dataclass
class _Sighting:
    region: Region
    frame: Frame
    centre: np.ndarray  # world (x, y, z_top)
    width: float
    height: float
    distance_depth: float
    distance_eq24: float | None


def _sight_mono(frame: Frame, region: Region) -> _Sighting | None:
    """Position and size from one RGB image and the camera pose alone (seed 001
    eq. 24-25): the object stands on the floor, so its silhouette's lowest row
    is at ground distance ``BC = H / tan(alpha_bottom)`` (eq. 24 with h = 0);
    its top row then gives the height ``h = H - (BC + depth) tan(alpha_top)``,
    taking the object's depth as its width."""
    k = frame.intrinsics
    rot, cam = frame.pose[:3, :3], frame.pose[:3, 3]
    camera_height = float(cam[2])
    _, y, w, h = region.bbox
    u = float(region.centroid[0])

    def ray(v: float) -> tuple[float, np.ndarray]:
        d = rot @ pixel_ray(u, v, k)
        return math.atan2(-d[2], math.hypot(d[0], d[1])), d

    alpha_bottom, d_bottom = ray(y + h - 0.5)
    alpha_top, _ = ray(y + 0.5)
    if not 0 < alpha_bottom < math.pi / 2:
        return None
    ground = distance_from_height(camera_height=camera_height, object_height=0.0,
                                  tilt_rad=alpha_bottom)
    width = metric_size(w, math.hypot(ground, camera_height), k.fx)
    height = camera_height - (ground + width) * math.tan(alpha_top)
    height = float(np.clip(height, 0.01, camera_height - 0.05))
    horizontal = d_bottom[:2] / max(np.linalg.norm(d_bottom[:2]), 1e-9)
    xy = cam[:2] + horizontal * (ground + width / 2)
    return _Sighting(region, frame, np.array([xy[0], xy[1], height]), width, height,
                     float("nan"), ground)


def _sight(robot: Robot, task: GripTask, params: GripParams) -> _Sighting | None:
    frame = robot.frame("scene", depth=params.head_depth)
    regions = extract_regions(frame.rgb, colour=task.colour,
                              min_area_fraction=params.min_area_fraction)
    region = _pick_region(regions, KIND_WORDS[task.kind][1], params.min_region_pixels,
                          frame.rgb.shape[0])
    if region is None:
        return None
    if not params.head_depth:
        return _sight_mono(frame, region)
    mask = region.mask_in_frame(frame.rgb.shape)
    pts = _world_points(frame, mask)
    if len(pts) < params.min_region_pixels:
        return None
    top = float(np.percentile(pts[:, 2], 95))
    height = max(top, 0.01)
    upper = pts[pts[:, 2] >= 0.6 * top]
    xy = upper[:, :2].mean(axis=0) if len(upper) else pts[:, :2].mean(axis=0)
    cam = frame.pose[:3, 3]
    view = xy - cam[:2]
    view /= max(np.linalg.norm(view), 1e-9)
    lateral = pts[:, :2] @ np.array([-view[1], view[0]])
    width = float(np.percentile(lateral, 98) - np.percentile(lateral, 2))
    distance_depth = float(np.linalg.norm(xy - cam[:2]))
    # Seed 001 eq. 24-25: ground distance from the camera height H, the object's
    # height h and the depression angle alpha of the ray to the object's top.
    k = frame.intrinsics
    v_top = float(region.bbox[1])
    ray = frame.pose[:3, :3] @ np.array([0.0, (v_top - k.cy) / k.fy, 1.0])
    alpha = math.atan2(-ray[2], math.hypot(ray[0], ray[1]))
    try:
        eq24 = distance_from_height(camera_height=float(cam[2]), object_height=height,
                                    tilt_rad=alpha)
    except ValueError:
        eq24 = None
    return _Sighting(region, frame, np.array([xy[0], xy[1], height]), width, height,
                     distance_depth, eq24)


# ---------------------------------------------------------------------------
# Motion helpers


def _to_base(robot: Robot, p_world: np.ndarray) -> np.ndarray:
    return (robot.base_from_world() @ np.r_[p_world[:3], 1.0])[:3]


def _to_world(robot: Robot, p_base: np.ndarray) -> np.ndarray:
    return (np.linalg.inv(robot.base_from_world()) @ np.r_[p_base[:3], 1.0])[:3]


def _joints_to(robot: Robot, target: Mapping[str, float], duration: float, tick: float = 0.02
               ) -> None:
    """Interpolate the servo set points in joint space (servos have speed limits)."""
    start = robot.joint_targets()
    n = max(1, round(duration / tick))
    for i in range(1, n + 1):
        s = 0.5 - 0.5 * math.cos(math.pi * i / n)
        robot.set_joint_targets({j: start[j] + s * (target[j] - start[j]) for j in target})
        robot.wait(tick)


def _line_to(robot: Robot, goal: np.ndarray, roll: float, duration: float, tick: float = 0.02
             ) -> None:
    """Move the grasp point on a straight line (base frame), top-down, by IK per tick."""
    g = robot.geometry
    start_q = robot.joint_targets()
    start = forward_kinematics(start_q, g)["grasp"]
    roll0 = start_q.get("roll", 0.0)
    n = max(1, round(duration / tick))
    for i in range(1, n + 1):
        s = 0.5 - 0.5 * math.cos(math.pi * i / n)
        q = inverse_kinematics(start + s * (goal - start), g, tool_pitch=TOP_DOWN,
                               roll=roll0 + s * (roll - roll0))
        robot.set_joint_targets(q)
        robot.wait(tick)


def _arm_over(robot: Robot, point_base: np.ndarray, roll: float, duration: float) -> None:
    """Bring the arm from any pose to a top-down pose at ``point_base``."""
    q = inverse_kinematics(point_base, robot.geometry, tool_pitch=TOP_DOWN, roll=roll)
    if _is_top_down(robot.joint_targets()):
        _line_to(robot, point_base, roll, duration)
    else:
        _joints_to(robot, q, duration)
    robot.wait(0.15)


def _is_top_down(q: Mapping[str, float]) -> bool:
    pitch = q["shoulder"] + q["elbow"] + q["wrist"]
    return abs(math.remainder(pitch - TOP_DOWN, 2 * math.pi)) < 1e-3


def _in_range(robot: Robot, p_world: np.ndarray, params: GripParams) -> bool:
    p = _to_base(robot, p_world)
    g = robot.geometry
    dx, dy = p[0] - g.mount[0], p[1] - g.mount[1]
    radial = math.hypot(dx, dy)
    bearing = math.atan2(dy, dx)
    hover = np.array([p[0], p[1], p[2] + params.hover_clearance])
    return (
        abs(bearing) < math.radians(50)
        and params.stand_off - 0.06 <= radial <= params.stand_off + 0.05
        and within_reach(p, g, margin=params.reach_margin)
        and within_reach(hover, g, margin=0.005)
    )


def _drive_to(robot: Robot, goal_xy: np.ndarray, params: GripParams) -> None:
    """Turn to face ``goal_xy`` (world) and drive until it is ``stand_off`` ahead
    of the arm's yaw axis, by proportional control on odometry."""
    g = robot.geometry
    t_end = robot.time + params.drive_timeout
    tick = 0.05
    while robot.time < t_end:
        p = _to_base(robot, np.array([goal_xy[0], goal_xy[1], 0.0]))
        bearing = math.atan2(p[1], p[0])
        along = math.hypot(p[0], p[1]) - g.mount[0] - params.stand_off
        if abs(bearing) < 0.02 and abs(along) < 0.008:
            robot.stop()
            robot.wait(0.1)
            return
        turn = float(np.clip(3.0 * bearing, -params.turn_speed, params.turn_speed))
        forward = 0.0
        if abs(bearing) < 0.2:
            forward = float(np.clip(2.0 * along, -params.drive_speed, params.drive_speed))
        robot.drive(forward, turn)
        robot.wait(tick)
    robot.stop()
    raise GripFailure("drive_timeout", f"could not reach {np.round(goal_xy, 3).tolist()}")


# ---------------------------------------------------------------------------
# The skill


def _arm_observation(frame: Frame, colour: str, min_pixels: int):
    regions = [r for r in extract_regions(frame.rgb, colour=colour) if r.area >= min_pixels]
    if not regions:
        return None
    region = max(regions, key=lambda r: r.area)
    k = frame.intrinsics
    ex = (region.centroid[0] - k.cx) / (k.width / 2)
    ey = (region.centroid[1] - k.cy) / (k.height / 2)
    mask = region.mask_in_frame(frame.rgb.shape)
    d = frame.depth[mask & np.isfinite(frame.depth)]
    if d.size == 0:
        return None
    d_top = float(np.percentile(d, 10))
    return region, float(ex), float(ey), d_top


def _narrow_side(region: Region, d_top: float, frame: Frame) -> tuple[float, float]:
    """Roll angle that closes the fingers across the region's narrow side, and
    that side's length in metres (seen at depth ``d_top``)."""
    corners = cv2.boxPoints(cv2.minAreaRect(region.contour.astype(np.float32)))
    e1, e2 = corners[1] - corners[0], corners[2] - corners[1]
    short = e1 if np.linalg.norm(e1) <= np.linalg.norm(e2) else e2
    # the fingers close along the image x-axis at roll 0; roll turns that
    # direction by the same angle in the image (x right, y down)
    angle = math.atan2(float(short[1]), float(short[0]))
    angle = (angle + math.pi / 2) % math.pi - math.pi / 2
    width = metric_size(float(np.linalg.norm(short)), d_top, frame.intrinsics.fx)
    return angle, width


def find_approach_grip(
    robot: Robot,
    task: GripTask,
    *,
    places: Mapping[str, tuple[float, float, float]] | None = None,
    policy: QLearner | None = None,
    params: GripParams | None = None,
    on_phase: Callable[[str, Robot], None] | None = None,
) -> GripOutcome:
    """Run the whole skill for ``task`` on ``robot`` and report the outcome.

    Parameters
    ----------
    robot : Robot
    task : GripTask
    places : mapping, optional
        Placement points ``name -> (x, y, surface z)`` in the world frame
        (needed for "bring" and "put").
    policy : QLearner, optional
        Centring policy over the seed's five states (default:
        :func:`default_centring_policy`).
    params : GripParams, optional
    on_phase : callable, optional
        Called with ``(phase name, robot)`` as each phase starts (key images).

    Returns
    -------
    GripOutcome
        Never raises for a failed grip: the cause is in ``failure_cause``.
        Bad arguments (an unknown place) raise ValueError.
    """
    params = params or GripParams()
    if task.kind not in KIND_WORDS:
        raise ValueError(f"unknown object word {task.kind!r}; known: {', '.join(KIND_WORDS)}")
    if task.place is not None and (places is None or task.place not in places):
        known = ", ".join(places or {})
        raise ValueError(f"unknown place {task.place!r}; this robot knows: {known or 'none'}")
    policy = policy or default_centring_policy(threshold=params.centre_threshold)
    model = SeedStateModel(threshold=params.centre_threshold)
    outcome = GripOutcome(task=task.text,
                          success=False, target=task.target, final_object_position=None,
                          sim_seconds=0.0, wall_seconds=0.0)
    run = SkillRun(robot, outcome, on_phase)
    phase = run.phase

    g: ArmGeometry = robot.geometry
    try:
        # 1-2. find (turning to search) and estimate
        phase("find")
        seen = _sight(robot, task, params)
        turns = 0
        while seen is None and turns < params.max_search_turns:
            yaw0 = robot.base_pose()[2]
            robot.drive(0.0, params.turn_speed * 0.8)
            while abs(math.remainder(robot.base_pose()[2] - yaw0, 2 * math.pi)) < \
                    params.search_turn:
                robot.wait(0.02)
            robot.stop()
            robot.wait(0.1)
            turns += 1
            seen = _sight(robot, task, params)
        if seen is None:
            raise GripFailure("not_found", f"no {task.target} in view after {turns} turns")
        outcome.distance_depth = (None if math.isnan(seen.distance_depth)
                                  else seen.distance_depth)
        outcome.distance_eq24 = seen.distance_eq24
        outcome.estimated_height = seen.height
        outcome.estimated_width = seen.width
        target_world = seen.centre

        # 3. approach into grasp range
        if not _in_range(robot, target_world, params):
            phase("approach")
            _drive_to(robot, target_world[:2], params)
            if params.head_depth:
                # look again from close by; without depth the base hides the
                # object's foot at this range, so the far estimate (in the world
                # frame, through odometry) is kept for the arm camera to refine
                seen = _sight(robot, task, params)
                if seen is None:
                    raise GripFailure("lost_after_approach", "target left the head camera's view")
                target_world = seen.centre
            if not _in_range(robot, target_world, params):
                _drive_to(robot, target_world[:2], params)
                if params.head_depth:
                    seen = _sight(robot, task, params) or seen
                    target_world = seen.centre
        p = _to_base(robot, target_world)
        if not within_reach(p, g, margin=params.reach_margin / 2):
            raise GripFailure("unreachable", f"target at {np.round(p, 3).tolist()} (base frame)")

        # 4. centre in the arm camera with the Q-policy
        phase("centre")
        hover = np.array([p[0], p[1], seen.height + params.hover_clearance])
        _arm_over(robot, hover, 0.0, 1.2)
        robot.set_gripper(g.max_opening)
        observed = None
        raised = False
        for step in range(params.max_centre_steps + 1):
            frame = robot.frame("arm", depth=True)
            observed = _arm_observation(frame, task.colour, params.min_region_pixels)
            if observed is None and not raised:
                # not in view: look once from higher up, where the view is wider
                raised = True
                hover = hover + np.array([0.0, 0.0, 0.06])
                if within_reach(hover, g):
                    _line_to(robot, hover, 0.0, 0.4)
                    robot.wait(0.1)
                    frame = robot.frame("arm", depth=True)
                    observed = _arm_observation(frame, task.colour, params.min_region_pixels)
            if observed is None:
                raise GripFailure("lost_in_arm_camera", f"after {step} centring steps")
            _, ex, ey, d_top = observed
            state = model((ex, ey, min(d_top, 1.0)))
            action = policy.greedy(state)
            if action is Action.CATCH:
                break
            outcome.centring_steps += 1
            hover = nudge(hover, int(action), step=params.centre_step, geometry=g)
            _line_to(robot, hover, 0.0, 0.12)
            robot.wait(0.05)
        else:
            raise GripFailure("not_centred", f"{params.max_centre_steps} steps")
        region, ex, ey, d_top = observed
        # refine: back-project the centred region's centroid at the top surface
        cx, cy = region.centroid
        top_world = frame.point_in_world(cx, cy, d_top)
        cam_z = float(frame.pose[2, 3])
        height = max(cam_z - d_top, 0.01)
        roll, width = _narrow_side(region, d_top, frame)
        outcome.estimated_width, outcome.estimated_height = width, height
        p = _to_base(robot, top_world)
        z_grasp = max(height / 2, height - 0.035, 0.017)
        grasp = np.array([p[0], p[1], z_grasp])
        if not within_reach(grasp, g):
            raise GripFailure("unreachable", f"grasp point {np.round(grasp, 3).tolist()}")

        # 5. open to the size, descend, close, lift
        phase("grasp")
        robot.set_gripper(min(width + params.open_margin, g.max_opening))
        _line_to(robot, np.array([p[0], p[1], hover[2]]), roll, 0.4)
        robot.wait(0.2)
        _line_to(robot, grasp, roll, 0.8)
        robot.wait(0.15)
        robot.set_gripper(0.0)
        robot.wait(0.6)
        if robot.gripper_opening() < 0.008:
            raise GripFailure("missed_grasp", "the fingers closed on nothing")
        phase("lift")
        carry_z = z_grasp + params.lift
        if task.place is not None:
            carry_z = max(carry_z, places[task.place][2] + z_grasp + 0.08)
        _line_to(robot, np.array([grasp[0], grasp[1], carry_z]), roll, 0.8)
        robot.wait(0.3)
        if robot.gripper_opening() < 0.008:
            raise GripFailure("dropped", "the object slipped out while lifting")

        if task.place is None:
            held = forward_kinematics(robot.joint_states().positions, g)["grasp"]
            outcome.final_object_position = _to_world(robot, held).round(4).tolist()
            outcome.success = True
            phase("done")
            return outcome

        # 6. carry to the placement point and release
        phase("carry")
        px, py, pz = places[task.place]
        _drive_to(robot, np.array([px, py]), params)
        if robot.gripper_opening() < 0.008:
            raise GripFailure("dropped", "the object fell while carrying")
        target = _to_base(robot, np.array([px, py, pz]))
        above = np.array([target[0], target[1], carry_z])
        _line_to(robot, above, roll, 0.8)
        release = np.array([target[0], target[1], pz + z_grasp + 0.004])
        if not within_reach(release, g):
            raise GripFailure("place_unreachable", f"{np.round(release, 3).tolist()}")
        phase("place")
        _line_to(robot, release, roll, 0.8)
        robot.wait(0.2)
        robot.set_gripper(g.max_opening)
        robot.wait(0.5)
        released = _to_world(robot, forward_kinematics(robot.joint_states().positions, g)["grasp"])
        _line_to(robot, np.array([release[0], release[1], carry_z]), roll, 0.6)
        if robot.rest_pose:  # clear the head camera's view for the next task
            _joints_to(robot, robot.rest_pose, 1.2)
        released[2] = pz + height / 2
        outcome.final_object_position = released.round(4).tolist()
        outcome.success = True
        phase("done")
        return outcome
    except GripFailure as failure:
        run.fail(failure.cause)
        return outcome
    except ValueError as exc:  # an IK or vision step refused its input
        run.fail(f"error: {exc}")
        return outcome
    finally:
        run.record_times()
