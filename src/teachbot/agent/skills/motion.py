"""Movement primitives every skill is made of: frames, joint-space and
straight-line arm moves, base drives on odometry, and the home pose.

Only the :class:`~teachbot.robot.base.Robot` interface is used.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from teachbot.agent.skills.run import SkillFailure
from teachbot.control.kinematics import (
    TOP_DOWN,
    forward_kinematics,
    inverse_kinematics,
    within_reach,
)
from teachbot.robot.base import Robot


@dataclass(frozen=True)
class BaseParams:
    """Numbers of the base moves (metres, radians, seconds)."""

    drive_speed: float = 0.25
    turn_speed: float = 1.2
    drive_timeout: float = 25.0
    position_tolerance: float = 0.01
    yaw_tolerance: float = math.radians(1.5)
    range_stop: float = 0.04  # the range finder reading this little ahead stops a forward drive
    range_gain: float = 1.2  # forward speed <= range_gain * (range - range_stop), m/s per m
    blocked_seconds: float = 1.5  # held up by the range this long: "blocked"


def range_limited(robot: Robot, forward: float, params: BaseParams) -> float:
    """``forward`` slowed by the base's range reading (seed 001's HC-SR04):
    proportional to the free range left before ``range_stop``, 0 at it.
    Backwards and a robot without a range sensor are not limited."""
    if forward <= 0:
        return forward
    r = robot.range_m()
    if r is None:
        return forward
    return min(forward, max(0.0, params.range_gain * (r - params.range_stop)))


def to_base(robot: Robot, p_world: np.ndarray) -> np.ndarray:
    """A world point in the robot's base frame."""
    return (robot.base_from_world() @ np.r_[np.asarray(p_world, dtype=float)[:3], 1.0])[:3]


def to_world(robot: Robot, p_base: np.ndarray) -> np.ndarray:
    """A base-frame point in the world frame."""
    return (np.linalg.inv(robot.base_from_world()) @ np.r_[np.asarray(p_base, dtype=float)[:3],
                                                            1.0])[:3]


def joints_to(robot: Robot, target: Mapping[str, float], duration: float, tick: float = 0.02
              ) -> None:
    """Interpolate the servo set points in joint space (servos have speed limits)."""
    start = robot.joint_targets()
    n = max(1, round(duration / tick))
    for i in range(1, n + 1):
        s = 0.5 - 0.5 * math.cos(math.pi * i / n)
        robot.set_joint_targets({j: start[j] + s * (target[j] - start[j]) for j in target})
        robot.wait(tick)


#: The arm folded upright (grasp point 0.43 m high, 0.13 m from the yaw axis):
#: a large turn of the arm's yaw is made in this pose, above every object,
#: so the swinging arm does not sweep objects beside the base.
TUCKED: dict[str, float] = {"shoulder": 1.8, "elbow": -0.7, "wrist": -1.1}


def transfer(robot: Robot, target: Mapping[str, float], duration: float,
             *, swing_above: float = 0.35, yaw_rate: float = 2.5) -> None:
    """Joint-space move to ``target``; when the yaw turns by more than
    ``swing_above`` radians, by way of :data:`TUCKED` (raise, turn, lower)."""
    start = robot.joint_targets()
    turn = abs(target.get("yaw", start["yaw"]) - start["yaw"])
    if turn <= swing_above:
        joints_to(robot, target, duration)
        return
    # the shoulder first: turning the whole arm up about it lifts every point in
    # front of it, so the fingers do not brush what they just let go of
    joints_to(robot, {**start, "shoulder": TUCKED["shoulder"]}, 0.5)
    up = {**start, **TUCKED}
    joints_to(robot, up, 0.4)
    joints_to(robot, {**up, "yaw": target["yaw"], "roll": target.get("roll", up["roll"])},
              max(0.4, turn / yaw_rate))
    joints_to(robot, target, duration)


def line_to(robot: Robot, goal: np.ndarray, roll: float, duration: float, tick: float = 0.02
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


def is_top_down(q: Mapping[str, float]) -> bool:
    """Whether joint angles ``q`` hold the tool pointing straight down."""
    pitch = q["shoulder"] + q["elbow"] + q["wrist"]
    return abs(math.remainder(pitch - TOP_DOWN, 2 * math.pi)) < 1e-3


def arm_over(robot: Robot, point_base: np.ndarray, roll: float, duration: float) -> None:
    """Bring the arm from any pose to a top-down pose at ``point_base``."""
    q = inverse_kinematics(point_base, robot.geometry, tool_pitch=TOP_DOWN, roll=roll)
    now = robot.joint_targets()
    # a straight line only from a top-down pose on the same side: from the rest
    # pose (top-down too, but behind) a line would pass over the yaw axis and
    # whip the arm round
    if is_top_down(now) and abs(math.remainder(q["yaw"] - now["yaw"], 2 * math.pi)) < 0.35:
        line_to(robot, point_base, roll, duration)
    else:
        transfer(robot, q, duration)
    robot.wait(0.15)


def rest_arm(robot: Robot, duration: float = 1.2) -> None:
    """The arm to its rest pose (out of the head camera's view), if the robot has one."""
    if robot.rest_pose:
        transfer(robot, robot.rest_pose, duration)


def in_grasp_range(robot: Robot, p_world: np.ndarray, *, stand_off: float, reach_margin: float,
                   hover_clearance: float) -> bool:
    """Whether a world point is where the arm grasps from without driving:
    ahead (within 50 degrees), about ``stand_off`` from the yaw axis, reachable
    with a hover point ``hover_clearance`` above it."""
    p = to_base(robot, p_world)
    g = robot.geometry
    dx, dy = p[0] - g.mount[0], p[1] - g.mount[1]
    radial = math.hypot(dx, dy)
    bearing = math.atan2(dy, dx)
    hover = np.array([p[0], p[1], p[2] + hover_clearance])
    return (
        abs(bearing) < math.radians(50)
        and stand_off - 0.06 <= radial <= stand_off + 0.05
        and within_reach(p, g, margin=reach_margin)
        and within_reach(hover, g, margin=0.005)
    )


@dataclass(frozen=True)
class Footprint:
    """The base as the planner sees it: a box of half sizes ``half_length`` x
    ``half_width`` about the base origin, kept ``margin`` clear of objects
    taken as discs of ``object_radius`` (metres)."""

    half_length: float = 0.15
    half_width: float = 0.11
    object_radius: float = 0.035
    margin: float = 0.02
    turn_radius: float = 0.30  # the rested arm reaches this far behind the base's centre

    @property
    def corridor(self) -> float:
        """Least distance of an object's centre from a straight drive's line."""
        return self.half_width + self.object_radius + self.margin

    @property
    def sweep(self) -> float:
        """Least distance of an object's centre from where the base turns in place
        (the base's corners and the arm resting behind it sweep a circle)."""
        return max(math.hypot(self.half_length, self.half_width), self.turn_radius) + \
            self.object_radius + self.margin


def _segment_distance(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    ab = b - a
    t = float(np.clip(np.dot(p - a, ab) / max(float(np.dot(ab, ab)), 1e-12), 0.0, 1.0))
    return float(np.linalg.norm(p - (a + t * ab)))


def segment_distance(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    """Distance of the point ``p`` from the segment ``a`` - ``b`` (any dimension)."""
    return _segment_distance(np.asarray(p, dtype=float), np.asarray(a, dtype=float),
                             np.asarray(b, dtype=float))


def path_blocker(a: np.ndarray, b: np.ndarray, obstacles, footprint: Footprint
                 ) -> np.ndarray | None:
    """The first obstacle (world x, y) within the corridor of the drive a -> b, or None."""
    a, b = np.asarray(a, dtype=float)[:2], np.asarray(b, dtype=float)[:2]
    hits = [np.asarray(o, dtype=float)[:2] for o in obstacles
            if _segment_distance(np.asarray(o, dtype=float)[:2], a, b) < footprint.corridor]
    if not hits:
        return None
    return min(hits, key=lambda o: float(np.linalg.norm(o - a)))


def via_point(a: np.ndarray, b: np.ndarray, obstacles, footprint: Footprint
              ) -> np.ndarray | None:
    """A point beside the first obstacle on a -> b from which both legs are
    clear (the shorter detour of the two sides), or None if neither is."""
    a, b = np.asarray(a, dtype=float)[:2], np.asarray(b, dtype=float)[:2]
    o = path_blocker(a, b, obstacles, footprint)
    if o is None:
        return None
    d = (b - a) / max(float(np.linalg.norm(b - a)), 1e-9)
    n = np.array([-d[1], d[0]])
    best = None
    for step in (1.0, 1.5, 2.0):
        for side in (1.0, -1.0):
            v = o + side * n * footprint.sweep * step
            if not turn_clear(v, obstacles, footprint):
                continue
            if path_blocker(a, v, obstacles, footprint) is None and \
                    path_blocker(v, b, obstacles, footprint) is None:
                length = float(np.linalg.norm(v - a) + np.linalg.norm(b - v))
                if best is None or length < best[0]:
                    best = (length, v)
        if best is not None:
            return best[1]
    return None


def turn_clear(xy: np.ndarray, obstacles, footprint: Footprint) -> bool:
    """Whether the base may turn in place at ``xy`` without sweeping an object."""
    return all(float(np.linalg.norm(np.asarray(o, dtype=float)[:2] - np.asarray(xy)[:2]))
               >= footprint.sweep for o in obstacles)


def drive_point(robot: Robot, xy: np.ndarray, params: BaseParams | None = None) -> None:
    """Face the world point ``xy`` and drive straight to it (odometry)."""
    x, y, yaw = robot.base_pose()
    dx, dy = xy[0] - x, xy[1] - y
    distance = math.hypot(dx, dy)
    if distance < 0.01:
        return
    turn_by(robot, math.remainder(math.atan2(dy, dx) - yaw, 2 * math.pi), params)
    drive_by(robot, distance, params)


def approach_pose(robot: Robot, goal_xy: np.ndarray, stand_off: float, obstacles,
                  footprint: Footprint) -> tuple[np.ndarray, np.ndarray] | None:
    """Where to stand so that ``goal_xy`` is ``stand_off`` ahead of the arm's yaw
    axis with no other object under the base: ``(base xy, heading unit)``,
    trying headings from the straight line outwards; None if the straight
    one is clear (nothing to plan)."""
    g = robot.geometry
    x, y, _ = robot.base_pose()
    goal = np.asarray(goal_xy, dtype=float)[:2]
    straight = math.atan2(goal[1] - y, goal[0] - x)
    reach = g.mount[0] + stand_off
    others = [np.asarray(o, dtype=float)[:2] for o in obstacles]

    def clear(heading: float) -> tuple[np.ndarray, np.ndarray] | None:
        u = np.array([math.cos(heading), math.sin(heading)])
        base = goal - reach * u
        if not turn_clear(base - 0.12 * u, others, footprint):  # it turns there
            return None
        for o in others:
            rel = o - base
            along, across = float(rel @ u), float(rel @ np.array([-u[1], u[0]]))
            r = footprint.object_radius + footprint.margin
            if abs(along) < footprint.half_length + r and abs(across) < footprint.half_width + r:
                return None
        return base, u

    u0 = np.array([math.cos(straight), math.sin(straight)])
    if clear(straight) is not None and path_blocker((x, y), goal - reach * u0, others,
                                                    footprint) is None:
        return None
    for k in range(1, 7):
        for sign in (1.0, -1.0):
            found = clear(straight + sign * math.radians(20) * k)
            if found is not None:
                return found
    return None


def drive_to(robot: Robot, goal_xy: np.ndarray, stand_off: float,
             params: BaseParams | None = None, *, obstacles=(),
             footprint: Footprint | None = None, choose_heading: bool = True) -> None:
    """Drive until ``goal_xy`` (world) is ``stand_off`` ahead of the arm's yaw
    axis, by proportional control on odometry. With ``obstacles`` (world x, y
    of the other objects seen) it first plans around them: a heading from
    which no object is under the base, and a point beside an object in the
    way. ``choose_heading=False`` keeps the straight heading and only goes
    beside an object in the way (a carry to a placement point, which is kept
    clear: fewer turns with a load in the fingers).

    Raises
    ------
    SkillFailure
        ``"drive_timeout"`` if it did not get there in ``drive_timeout`` seconds.
    """
    params = params or BaseParams()
    footprint = footprint or Footprint()
    if len(obstacles):
        here = np.array(robot.base_pose()[:2])
        if choose_heading:
            planned = approach_pose(robot, goal_xy, stand_off, obstacles, footprint)
        else:
            u = np.asarray(goal_xy, dtype=float)[:2] - here
            u /= max(float(np.linalg.norm(u)), 1e-9)
            base = np.asarray(goal_xy, dtype=float)[:2] - (robot.geometry.mount[0] + stand_off) * u
            blocked = path_blocker(here, base, obstacles, footprint) is not None
            planned = (base, u) if blocked else None
        if planned is not None:
            base, u = planned
            start = base - 0.12 * u  # come in straight along the chosen heading
            via = via_point(here, start, obstacles, footprint)
            if via is not None:
                drive_point(robot, via, params)
            drive_point(robot, start, params)
    g = robot.geometry
    t_end = robot.time + params.drive_timeout
    tick = 0.05
    held = 0.0
    while robot.time < t_end:
        p = to_base(robot, np.array([goal_xy[0], goal_xy[1], 0.0]))
        bearing = math.atan2(p[1], p[0])
        along = math.hypot(p[0], p[1]) - g.mount[0] - stand_off
        if abs(bearing) < 0.02 and abs(along) < 0.008:
            robot.stop()
            robot.wait(0.1)
            return
        turn = float(np.clip(3.0 * bearing, -params.turn_speed, params.turn_speed))
        forward = 0.0
        if abs(bearing) < 0.2:
            wanted = float(np.clip(2.0 * along, -params.drive_speed, params.drive_speed))
            forward = range_limited(robot, wanted, params)
            held = held + tick if wanted > 0.01 and forward < 0.005 else 0.0
            if held >= params.blocked_seconds:
                robot.stop()
                raise SkillFailure("blocked", f"something {robot.range_m():.2f} m ahead")
        robot.drive(forward, turn)
        robot.wait(tick)
    robot.stop()
    raise SkillFailure("drive_timeout", f"could not reach {np.round(goal_xy, 3).tolist()}")


def turn_by(robot: Robot, angle: float, params: BaseParams | None = None) -> float:
    """Turn the base in place by ``angle`` radians (left positive) on odometry;
    returns the angle turned. Raises SkillFailure ``"drive_timeout"``."""
    params = params or BaseParams()
    yaw_goal = robot.base_pose()[2] + angle
    t_end = robot.time + params.drive_timeout
    while robot.time < t_end:
        error = math.remainder(yaw_goal - robot.base_pose()[2], 2 * math.pi)
        if abs(error) < params.yaw_tolerance:
            robot.stop()
            robot.wait(0.1)
            return angle - math.remainder(yaw_goal - robot.base_pose()[2], 2 * math.pi)
        rate = float(np.clip(3.0 * error, -params.turn_speed, params.turn_speed))
        if abs(rate) < 0.15:
            rate = math.copysign(0.15, rate)
        robot.drive(0.0, rate)
        robot.wait(0.02)
    robot.stop()
    raise SkillFailure("drive_timeout", f"turn by {math.degrees(angle):.0f} degrees")


def drive_by(robot: Robot, distance: float, params: BaseParams | None = None) -> float:
    """Drive straight ``distance`` metres (negative: backwards) on odometry,
    holding the heading; returns the distance driven. Raises SkillFailure."""
    params = params or BaseParams()
    x0, y0, yaw0 = robot.base_pose()
    heading = np.array([math.cos(yaw0), math.sin(yaw0)])
    t_end = robot.time + params.drive_timeout
    held = 0.0
    while robot.time < t_end:
        x, y, yaw = robot.base_pose()
        done = float(np.dot([x - x0, y - y0], heading))
        error = distance - done
        if abs(error) < params.position_tolerance / 2:
            robot.stop()
            robot.wait(0.1)
            x, y, _ = robot.base_pose()
            return float(np.dot([x - x0, y - y0], heading))
        forward = float(np.clip(2.5 * error, -params.drive_speed, params.drive_speed))
        if abs(forward) < 0.03:
            forward = math.copysign(0.03, forward)
        wanted, forward = forward, range_limited(robot, forward, params)
        held = held + 0.02 if wanted > 0 and forward < 0.005 else 0.0
        if held >= params.blocked_seconds:
            robot.stop()
            raise SkillFailure("blocked", f"something {robot.range_m():.2f} m ahead")
        turn = float(np.clip(3.0 * math.remainder(yaw0 - yaw, 2 * math.pi), -0.5, 0.5))
        robot.drive(forward, turn)
        robot.wait(0.02)
    robot.stop()
    raise SkillFailure("drive_timeout", f"drive {distance:.2f} m")


def drive_to_pose(robot: Robot, pose: tuple[float, float, float],
                  params: BaseParams | None = None, *, obstacles=(),
                  footprint: Footprint | None = None) -> None:
    """Bring the base to ``pose`` = (x, y, yaw) in the world (odometry): face
    the point, drive there (beside the first object in the way, if any of
    ``obstacles`` is), then turn to the heading. Raises SkillFailure."""
    params = params or BaseParams()
    x, y, _ = robot.base_pose()
    if len(obstacles):
        via = via_point((x, y), pose[:2], obstacles, footprint or Footprint())
        if via is not None:
            drive_point(robot, via, params)
            x, y, _ = robot.base_pose()
    dx, dy = pose[0] - x, pose[1] - y
    distance = math.hypot(dx, dy)
    if distance > params.position_tolerance:
        heading = math.atan2(dy, dx)
        turn_by(robot, math.remainder(heading - robot.base_pose()[2], 2 * math.pi), params)
        drive_by(robot, distance, params)
    turn_by(robot, math.remainder(pose[2] - robot.base_pose()[2], 2 * math.pi), params)


def go_home(robot: Robot, home: tuple[float, float, float], params: BaseParams | None = None,
            *, obstacles=()) -> None:
    """The home pose: arm at rest, base back where it faces the table (around
    ``obstacles``, world x, y)."""
    rest_arm(robot)
    x, y, yaw = robot.base_pose()
    params = params or BaseParams()
    if math.hypot(home[0] - x, home[1] - y) > params.position_tolerance or \
            abs(math.remainder(home[2] - yaw, 2 * math.pi)) > params.yaw_tolerance:
        drive_to_pose(robot, home, params, obstacles=obstacles)


__all__ = [
    "BaseParams",
    "Footprint",
    "approach_pose",
    "arm_over",
    "drive_by",
    "drive_point",
    "drive_to",
    "drive_to_pose",
    "go_home",
    "in_grasp_range",
    "is_top_down",
    "joints_to",
    "line_to",
    "path_blocker",
    "range_limited",
    "rest_arm",
    "segment_distance",
    "to_base",
    "to_world",
    "turn_by",
    "via_point",
]
