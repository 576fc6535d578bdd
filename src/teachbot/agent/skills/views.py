"""Taking views of an object with the arm camera without pushing its neighbours.

Seed 002's way of getting training data: the robot drives within reach of
the object and circles the wrist camera round it at several elevations and
distances. On a crowded table the straight approach and the arm's sweeps
push the objects beside it (a sphere rolls away for metres), so here

* the other objects are found first in the head camera's depth
  (:func:`neighbours_seen`: every object on the floor, with its footprint
  radius, height and kind; never ground truth);
* the base's stand point is chosen among several approach bearings round the
  object: the one with the most clearance to every neighbour (the base's box
  at the stand point, the straight drive's corridor, the turns in place, and
  the vertical plane the arm works in), preferring the straight one;
* the arm swings between its rest pose and the object only upright
  (:func:`teachbot.agent.skills.motion.transfer`), so every low move lies in
  the vertical plane through the arm's yaw axis and the object;
* a viewpoint whose move would bring a link or a finger within the clearance
  radius of a neighbour's footprint (below its top) is dropped;
* the base drives slowly while a sphere is near (spheres roll), and comes
  back by the very path it went (in reverse), which was clear.

Only the :class:`~teachbot.robot.base.Robot` interface is used.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from teachbot.agent.skills.motion import (
    TUCKED,
    BaseParams,
    drive_by,
    joints_to,
    to_base,
    transfer,
    turn_by,
)
from teachbot.agent.skills.run import SkillFailure
from teachbot.agent.skills.sensing import SenseParams, head_regions, lit_frame, sight_depth
from teachbot.control.kinematics import forward_kinematics
from teachbot.robot.base import Robot

#: Kinds that roll when touched (the base slows down near them).
ROLLING_KINDS = frozenset({"sphere", "ball"})


@dataclass(frozen=True)
class ClearanceParams:
    """How far the robot keeps from the objects it is not working on (metres, radians).

    Set by the settings' ``[views]`` section (:class:`teachbot.config.ViewsSettings`,
    ``TEACHBOT_VIEWS_*``) through :class:`teachbot.agent.skills.config.SkillParams`.

    Attributes
    ----------
    clearance : float
        Least gap between any part of the robot (base box, arm link, finger)
        and a neighbour's footprint (a disc of its measured radius).
    min_radius : float
        Least footprint radius of a neighbour (the head camera's width of a
        far object can be small).
    headings_deg : tuple of float
        Approach bearings tried, relative to the straight line from the base
        to the object, in order of preference.
    stand_off_steps : tuple of float
        Changes of the stand-off tried (metres), in order of preference: a
        little nearer or further may clear a neighbour.
    base_half_length, base_half_width : float
        The base's box about its origin.
    turn_half_length : float
        Half length of the box a turn in place sweeps (the rested arm's hand
        sticks out behind the base); a turn is checked over the arc it turns.
    link_radius, hand_radius : float
        Half widths of the arm's links and of the hand with its fingers.
    slow_radius : float
        A rolling neighbour within this of the base's path slows the drive ...
    slow_speed : float
        ... to this speed, m/s.
    """

    clearance: float = 0.04
    min_radius: float = 0.025
    headings_deg: tuple[float, ...] = (0.0, 15.0, -15.0, 30.0, -30.0, 45.0, -45.0, 60.0, -60.0,
                                       75.0, -75.0, 90.0, -90.0)
    stand_off_steps: tuple[float, ...] = (0.0, -0.03, 0.03)
    base_half_length: float = 0.15
    base_half_width: float = 0.11
    turn_half_length: float = 0.18
    link_radius: float = 0.02
    hand_radius: float = 0.06
    slow_radius: float = 0.35
    slow_speed: float = 0.08

    def __post_init__(self) -> None:
        if not 0.0 <= self.clearance <= 0.3:
            raise ValueError(f"clearance must be in [0, 0.3] m, got {self.clearance}")
        if not self.headings_deg or not all(abs(h) <= 120.0 for h in self.headings_deg):
            raise ValueError(f"headings_deg must be non-empty, each within +-120, "
                             f"got {self.headings_deg}")
        if not 0.0 < self.slow_speed <= 1.0:
            raise ValueError(f"slow_speed must be in (0, 1] m/s, got {self.slow_speed}")


@dataclass(frozen=True)
class Neighbour:
    """Another object on the floor, as the head camera saw it (world frame)."""

    xy: np.ndarray
    radius: float
    height: float
    kind: str | None = None

    @property
    def rolls(self) -> bool:
        return self.kind in ROLLING_KINDS


@dataclass
class ViewPlan:
    """Where the base stands to take the views, and the moves that get it there."""

    moves: list[tuple[str, float]] = field(default_factory=list)  # ("turn" | "drive", amount)
    heading_offset_deg: float = 0.0
    clearance: float = math.inf  # least gap to a neighbour along the plan (inf: none)
    stand_off_change: float = 0.0  # metres nearer (-) or further (+) than asked
    slow: bool = False


# ---------------------------------------------------------------------------
# The neighbours


def neighbours_seen(robot: Robot, exclude: np.ndarray | None = None, *,
                    params: ClearanceParams | None = None, sense: SenseParams | None = None,
                    exclude_radius: float = 0.06) -> list[Neighbour]:
    """The objects the head camera's depth shows, but the one at ``exclude`` (world x, y)."""
    params, sense = params or ClearanceParams(), sense or SenseParams()
    frame = lit_frame(robot, "scene", depth=True, params=sense)
    found: list[Neighbour] = []
    for region in head_regions(frame, None, sense):
        s = sight_depth(frame, region, sense.min_region_pixels)
        if s is None:
            continue
        xy = np.asarray(s.centre[:2], dtype=float)
        if exclude is not None and float(np.linalg.norm(xy - np.asarray(exclude)[:2])) \
                < exclude_radius:
            continue
        kind = s.kind or region.kind
        found.append(Neighbour(xy, max(float(s.width) / 2, params.min_radius), float(s.height),
                               kind))
    return found


# ---------------------------------------------------------------------------
# Geometry of the checks (all in the world's x, y)


def _segment_distance(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    ab = b - a
    t = float(np.clip(np.dot(p - a, ab) / max(float(np.dot(ab, ab)), 1e-12), 0.0, 1.0))
    return float(np.linalg.norm(p - (a + t * ab)))


def _box_gap(n: Neighbour, centre: np.ndarray, u: np.ndarray, half_length: float,
             half_width: float) -> float:
    """Gap between a neighbour's footprint disc and the base's box at ``centre``, heading ``u``."""
    rel = n.xy - centre
    along, across = float(rel @ u), float(rel @ np.array([-u[1], u[0]]))
    dx, dy = max(abs(along) - half_length, 0.0), max(abs(across) - half_width, 0.0)
    return math.hypot(dx, dy) - n.radius


def _turn_gap(n: Neighbour, p: np.ndarray, start: float, turn: float,
              params: ClearanceParams) -> float:
    """Gap between a neighbour and the box the base sweeps turning by ``turn``
    from heading ``start`` in place at ``p`` (sampled every 10 degrees)."""
    steps = max(1, math.ceil(abs(turn) / math.radians(10)))
    gap = math.inf
    for i in range(steps + 1):
        a = start + turn * i / steps
        gap = min(gap, _box_gap(n, p, np.array([math.cos(a), math.sin(a)]),
                                params.turn_half_length, params.base_half_width))
    return gap


def _turns(path: Sequence[np.ndarray], yaw: float, heading: float) -> list[tuple[float, float]]:
    """(heading before, turn) at each point of ``path``: from ``yaw`` at the
    start, along each leg, to ``heading`` at the end."""
    out, facing = [], yaw
    for a, b in itertools.pairwise(path):
        d = b - a
        if float(np.linalg.norm(d)) <= 0.01:
            out.append((facing, 0.0))
            continue
        direction = math.atan2(d[1], d[0])
        out.append((facing, math.remainder(direction - facing, 2 * math.pi)))
        facing = direction
    out.append((facing, math.remainder(heading - facing, 2 * math.pi)))
    return out


def plan_gap(path: Sequence[np.ndarray], u: np.ndarray, target: np.ndarray,
             neighbours: Sequence[Neighbour], params: ClearanceParams, mount_x: float,
             yaw: float | None = None) -> float:
    """Least gap to a neighbour of driving the polyline ``path`` (turning in
    place at each of its points, from heading ``yaw`` at the start -- by
    default the first leg's -- straight in between), standing at its last
    point with heading ``u`` and working the arm towards ``target``."""
    gap = math.inf
    stand = path[-1]
    mount = stand + mount_x * u
    if yaw is None:
        d = path[1] - path[0] if len(path) > 1 else u
        yaw = math.atan2(d[1], d[0])
    turns = _turns(path, yaw, math.atan2(u[1], u[0]))
    for n in neighbours:
        for p, (facing, turn) in zip(path, turns, strict=True):
            gap = min(gap, _turn_gap(n, p, facing, turn, params))
        for a, b in itertools.pairwise(path):
            gap = min(gap, _segment_distance(n.xy, a, b) - params.base_half_width - n.radius)
        gap = min(gap, _box_gap(n, stand, u, params.base_half_length, params.base_half_width),
                  _segment_distance(n.xy, mount, target) - params.hand_radius - n.radius)
    return gap


def _vias(start: np.ndarray, stand: np.ndarray, neighbours: Sequence[Neighbour],
          params: ClearanceParams) -> list[np.ndarray]:
    """Points beside each neighbour in the way of ``start`` -> ``stand``."""
    d = stand - start
    length = float(np.linalg.norm(d))
    if length < 1e-6:
        return []
    nrm = np.array([-d[1], d[0]]) / length
    reach = params.base_half_width + params.clearance + 0.02
    out = []
    for n in neighbours:
        if _segment_distance(n.xy, start, stand) < params.base_half_width + n.radius + \
                params.clearance:
            for side in (1.0, -1.0):
                for extra in (0.0, 0.08):
                    out.append(n.xy + side * nrm * (n.radius + reach + extra))
    return out


def plan_views(robot: Robot, target_xy: np.ndarray, stand_off: float,
               neighbours: Sequence[Neighbour], params: ClearanceParams | None = None
               ) -> ViewPlan:
    """The stand point ``stand_off`` from the arm's yaw axis to the object, and
    the way there (straight, or by a point beside an object in the way), with
    the most clearance (see the module notes): of the plans that keep
    ``clearance`` the shortest, with the bearings in ``headings_deg`` order
    breaking ties; if none does, the one with the largest gap."""
    params = params or ClearanceParams()
    x, y, yaw = robot.base_pose()
    start = np.array([x, y])
    target = np.asarray(target_xy, dtype=float)[:2]
    mount_x = robot.geometry.mount[0]
    reach = mount_x + stand_off
    straight = math.atan2(target[1] - y, target[0] - x)
    feasible: list[tuple[float, int, list[np.ndarray], float, float, float, float]] = []
    best: tuple[float, list[np.ndarray], float, float, float] | None = None
    for step_rank, step in enumerate(params.stand_off_steps):
        for rank, offset in enumerate(params.headings_deg):
            heading = straight + math.radians(offset)
            u = np.array([math.cos(heading), math.sin(heading)])
            stand = target - (reach + step) * u
            for via in [None, *_vias(start, stand, neighbours, params)]:
                path = [start, stand] if via is None else [start, via, stand]
                gap = plan_gap(path, u, target, neighbours, params, mount_x, yaw)
                length = sum(float(np.linalg.norm(b - a)) for a, b in itertools.pairwise(path))
                cost = length + 0.05 * rank + 0.1 * step_rank
                if gap >= params.clearance:
                    feasible.append((cost, rank, path, heading, offset, gap, step))
                if best is None or gap > best[0] + 1e-9:
                    best = (gap, path, heading, offset, step)
    if feasible:
        _, _, path, heading, offset, gap, step = min(feasible, key=lambda f: (f[0], f[1]))
    else:
        gap, path, heading, offset, step = best
    plan = ViewPlan(heading_offset_deg=offset, clearance=gap, stand_off_change=step)
    facing = yaw
    for a, b in itertools.pairwise(path):
        d = b - a
        distance = float(np.linalg.norm(d))
        if distance <= 0.01:
            continue
        direction = math.atan2(d[1], d[0])
        plan.moves.append(("turn", math.remainder(direction - facing, 2 * math.pi)))
        plan.moves.append(("drive", distance))
        facing = direction
    plan.moves.append(("turn", math.remainder(heading - facing, 2 * math.pi)))
    plan.slow = any(n.rolls and min(_segment_distance(n.xy, a, b) for a, b in
                                    itertools.pairwise(path)) < params.slow_radius
                    for n in neighbours)
    return plan


def execute(robot: Robot, moves: Sequence[tuple[str, float]], base: BaseParams,
            *, reverse: bool = False) -> None:
    """Carry out ``moves`` (or undo them: in reverse order, each negated)."""
    seq = [(kind, -amount) for kind, amount in reversed(moves)] if reverse else list(moves)
    for kind, amount in seq:
        if kind == "turn" and abs(amount) > 1e-3:
            turn_by(robot, amount, base)
        elif kind == "drive" and abs(amount) > 1e-3:
            drive_by(robot, amount, base)


def arm_points(robot: Robot, q: Mapping[str, float], fingers: float = 0.015
               ) -> list[tuple[np.ndarray, float]]:
    """World points along the arm in pose ``q`` with the radius of the part
    there: forearm and wrist (links), hand and fingers (past the grasp point)."""
    pts = forward_kinematics(q, robot.geometry)
    inv = np.linalg.inv(robot.base_from_world())
    tool = pts["grasp"] - pts["roll"]
    tool /= max(float(np.linalg.norm(tool)), 1e-9)
    tip = pts["grasp"] + fingers * tool
    out: list[tuple[np.ndarray, float]] = []
    for a, b, r in ((pts["elbow"], pts["wrist"], None), (pts["wrist"], pts["roll"], None),
                    (pts["roll"], tip, "hand")):
        for s in np.linspace(0.0, 1.0, 5):
            p = (inv @ np.r_[a + s * (b - a), 1.0])[:3]
            out.append((p, -1.0 if r is None else 1.0))
    return out


def sweep_gap(robot: Robot, path: Sequence[Mapping[str, float]],
              neighbours: Sequence[Neighbour], params: ClearanceParams) -> float:
    """Least horizontal gap between the arm along ``path`` (joint poses) and a
    neighbour's footprint, counting only arm points lower than the neighbour's
    top plus ``clearance``."""
    gap = math.inf
    for q in path:
        for p, kind in arm_points(robot, q):
            radius = params.hand_radius if kind > 0 else params.link_radius
            for n in neighbours:
                if p[2] > n.height + params.clearance:
                    continue
                gap = min(gap, float(np.linalg.norm(p[:2] - n.xy)) - n.radius - radius)
    return gap


def interpolated(start: Mapping[str, float], goal: Mapping[str, float], n: int = 8
                 ) -> list[dict[str, float]]:
    """Poses along the cosine-profile joint move ``start`` -> ``goal``."""
    out = []
    for i in range(1, n + 1):
        s = 0.5 - 0.5 * math.cos(math.pi * i / n)
        out.append({j: start[j] + s * (goal[j] - start[j]) for j in goal})
    return out


# ---------------------------------------------------------------------------
# The skill


def take_views(robot: Robot, centre_world: np.ndarray, *, params=None, recognise: bool = False,
               clearance: ClearanceParams | None = None,
               neighbours: Sequence[Neighbour] | None = None):
    """Look at the object at ``centre_world`` with the arm camera from several
    viewpoints, keeping clear of the other objects (module notes).

    Parameters
    ----------
    robot : Robot
    centre_world : ndarray (3,)
        The object's centre estimate (head camera), world frame.
    params : ViewParams, optional
        Viewpoints, stand-off, speeds, cut-out (see
        :class:`teachbot.agent.recognition.ViewParams`).
    recognise : bool
        Take the recognition viewpoints (fewer, other than the teaching ones).
    clearance : ClearanceParams, optional
    neighbours : sequence of Neighbour, optional
        The other objects; by default found in the head camera's depth now.

    Returns
    -------
    ViewSet
        The views; ``cause`` ``"unreachable"`` when no viewpoint could be
        reached, ``"no_views"`` when none showed the whole object, and
        ``"crowded"`` when every viewpoint would have touched a neighbour.
    """
    from teachbot.agent.recognition import (
        ViewParams,
        ViewSet,
        crop,
        object_centre,
        object_mask,
        view_pose,
    )

    params = params or ViewParams()
    clearance = clearance or ClearanceParams()
    if recognise:
        elevations, distances, wanted = (params.recognise_elevations_deg,
                                         params.recognise_distances, params.n_recognise)
    else:
        elevations, distances, wanted = params.elevations_deg, params.distances, params.n_views
    points = [(math.radians(e), d) for d in distances for e in elevations]
    out = ViewSet(centre=np.asarray(centre_world, dtype=float))
    if neighbours is None:
        neighbours = neighbours_seen(robot, out.centre[:2], params=clearance)
    base = BaseParams(drive_speed=params.drive_speed, turn_speed=params.turn_speed)
    plan = ViewPlan()
    p = to_base(robot, out.centre)
    g = robot.geometry
    radial = math.hypot(p[0] - g.mount[0], p[1] - g.mount[1])
    bearing = math.atan2(p[1] - g.mount[1], p[0] - g.mount[0])
    if abs(bearing) > math.radians(25) or abs(radial - params.stand_off) > params.reach_slack:
        plan = plan_views(robot, out.centre[:2], params.stand_off, neighbours, clearance)
    drive_params = base if not plan.slow else BaseParams(
        drive_speed=min(clearance.slow_speed, base.drive_speed), turn_speed=base.turn_speed)
    dropped = 0
    try:
        execute(robot, plan.moves, drive_params)
        robot.wait(0.1)
        first = True
        for elevation, distance in points:
            if len(out.rois) >= wanted:
                break
            try:
                q = view_pose(robot, to_base(robot, out.centre), elevation, distance)
            except ValueError:
                continue
            now = robot.joint_targets()
            # from the rest pose the arm swings upright and is lowered in the object's plane
            start = {**now, **TUCKED, "yaw": q["yaw"]} if first else now
            path = interpolated(start, q)
            if sweep_gap(robot, path, neighbours, clearance) < clearance.clearance:
                dropped += 1
                continue
            if first:
                transfer(robot, q, params.move_seconds)
                first = False
            else:
                joints_to(robot, q, params.move_seconds)
            robot.wait(params.settle_seconds)
            frame = robot.frame("arm", depth=True)
            out.frames += 1
            mask = object_mask(frame, near=out.centre, params=params)
            if mask is None or _touches_border(mask):
                continue  # nothing there, or the object is not whole in the view
            if not out.rois:  # the first close look corrects the head camera's estimate
                out.centre = object_centre(frame, mask)
            out.rois.append(crop(frame, mask, params.margin, params.metres_per_pixel))
    except SkillFailure:
        pass  # a drive that timed out: whatever views were taken stand
    finally:
        rest = robot.rest_pose
        if rest:
            transfer(robot, rest, params.move_seconds * 1.5)
        try:
            execute(robot, plan.moves, drive_params, reverse=True)
        except SkillFailure:
            pass
        robot.wait(0.1)
    out.ok = bool(out.rois)
    if not out.ok:
        out.cause = ("crowded" if dropped and out.frames == 0 else
                     "unreachable" if out.frames == 0 else "no_views")
    return out


def _touches_border(mask: np.ndarray) -> bool:
    return bool(mask[0].any() or mask[-1].any() or mask[:, 0].any() or mask[:, -1].any())


__all__ = ["ROLLING_KINDS", "ClearanceParams", "Neighbour", "ViewPlan", "arm_points",
           "execute", "interpolated", "neighbours_seen", "plan_gap", "plan_views",
           "sweep_gap", "take_views"]
