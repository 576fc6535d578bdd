"""Arm kinematics: seed 001's 3D coordinate modelling (eq. 1-6) as forward
kinematics of each servo joint, inverse kinematics and a reach test.

The arm is a rotating table (yaw ``delta``) carrying three pitch servos
(shoulder, elbow, wrist) whose links all lie in the vertical plane the table
turns, then a wrist roll and a parallel gripper. Seed 001 (§III.A.1) models one
link ``L`` leaving servo ``O`` at table angle ``delta`` and servo elevation
``zeta`` by its direction cosines:

* eq. 1: ``gamma = 90 deg - zeta``, so ``cos(gamma) = sin(zeta)``;
* eq. 2: ``cos(beta) = cos(zeta) sin(delta)``;
* eq. 3-6 give ``alpha``. The printed eq. 6 does not satisfy
  ``cos^2 alpha + cos^2 beta + cos^2 gamma = 1`` (at ``delta = 0`` it gives
  ``alpha = 90 deg - zeta`` where the link lies in the xz-plane at ``zeta`` from
  the x-axis), so ``cos(alpha) = cos(zeta) cos(delta)`` is taken from that unit
  norm, which is what eq. 3-5 intend; :func:`seed_eq6_tan_alpha` keeps the
  printed form for comparison.

The next servo is the previous one plus ``L (cos alpha, cos beta, cos gamma)``
(the seed writes the transformation with a minus sign, which only holds for its
acute-angle reduction; signed direction cosines make the plain sum valid in all
quadrants). Each link's elevation ``zeta`` is the sum of the pitch angles before
it. Everything here is pure: link lengths come in an :class:`ArmGeometry`.

Frames: positions are in the robot *base* frame (x forward, y left, z up);
pitch angles are positive upwards; yaw is positive to the left (counter-clockwise
seen from above).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

#: The arm's joints in chain order (the gripper is separate).
ARM_JOINTS: tuple[str, ...] = ("yaw", "shoulder", "elbow", "wrist", "roll")

#: Tool pitch of a top-down grasp: the gripper points straight down.
TOP_DOWN = -math.pi / 2

#: Arm joint angles: by name, or ``yaw, shoulder, elbow, wrist`` in order.
JointAngles = dict[str, float] | np.ndarray | tuple[float, ...] | list[float]


@dataclass(frozen=True)
class ArmGeometry:
    """Link lengths and joint limits of the arm (metres, radians).

    The defaults match ``teachbot/robot/sim/assets/robot.xml``.

    Attributes
    ----------
    mount : (x, y, z)
        Where the yaw axis meets the top of the base, in the base frame.
    shoulder_height : float
        Shoulder pitch axis above ``mount``.
    upper_arm, forearm : float
        Shoulder-to-elbow and elbow-to-wrist lengths.
    wrist_to_roll : float
        Wrist pitch axis to the roll joint (the hand).
    roll_to_grasp : float
        Roll joint to the grasp point between the finger pads.
    limits : dict
        ``joint -> (low, high)`` for yaw, shoulder, elbow, wrist and roll.
    max_opening : float
        Widest gap between the fingers.
    """

    mount: tuple[float, float, float] = (0.10, 0.0, 0.10)
    shoulder_height: float = 0.05
    upper_arm: float = 0.16
    forearm: float = 0.14
    wrist_to_roll: float = 0.05
    roll_to_grasp: float = 0.055
    limits: tuple[tuple[str, float, float], ...] = (
        ("yaw", -3.3, 3.3),
        ("shoulder", -0.6, 2.8),
        ("elbow", -2.9, 2.9),
        ("wrist", -2.9, 2.9),
        ("roll", -1.8, 1.8),
    )
    max_opening: float = 0.09

    @property
    def tool_length(self) -> float:
        """Wrist pitch axis to the grasp point."""
        return self.wrist_to_roll + self.roll_to_grasp

    @property
    def shoulder(self) -> np.ndarray:
        """Shoulder pivot in the base frame (it does not move with yaw)."""
        x, y, z = self.mount
        return np.array([x, y, z + self.shoulder_height])

    def limit(self, joint: str) -> tuple[float, float]:
        """``(low, high)`` of one joint; ValueError names the known joints."""
        for name, low, high in self.limits:
            if name == joint:
                return low, high
        raise ValueError(f"unknown joint {joint!r}; known: {', '.join(ARM_JOINTS)}")


def direction_cosines(delta: float, zeta: float) -> np.ndarray:
    """``(cos alpha, cos beta, cos gamma)`` of a link (seed 001 eq. 1, 2 and unit norm).

    Parameters
    ----------
    delta : float
        Table (yaw) angle of the link's vertical plane from the x-axis, radians.
    zeta : float
        Elevation of the link above the horizontal plane, radians.
    """
    cos_gamma = math.sin(zeta)  # eq. 1: gamma = 90 deg - zeta
    cos_beta = math.cos(zeta) * math.sin(delta)  # eq. 2
    cos_alpha = math.cos(zeta) * math.cos(delta)  # unit norm (eq. 3-5)
    return np.array([cos_alpha, cos_beta, cos_gamma])


def seed_eq6_tan_alpha(delta: float, zeta: float) -> float:
    """Seed 001 eq. 6 as printed (kept for comparison; see the module notes)."""
    c2, s2 = math.cos(zeta) ** 2, math.sin(zeta) ** 2
    sd2 = math.sin(delta) ** 2
    return math.sqrt((c2 * sd2 + c2) / (s2 - c2 * sd2))


def _joint_vector(joints: JointAngles) -> np.ndarray:
    if isinstance(joints, dict):
        missing = [j for j in ARM_JOINTS[:4] if j not in joints]
        if missing:
            raise ValueError(f"joint angles lack {missing}; need {list(ARM_JOINTS[:4])}")
        values = [float(joints[j]) for j in ARM_JOINTS[:4]]
    else:
        values = [float(v) for v in np.asarray(joints, dtype=float).ravel()[:4]]
        if len(values) < 4:
            raise ValueError(
                f"need at least 4 joint angles (yaw, shoulder, elbow, wrist), got {len(values)}"
            )
    q = np.array(values)
    if not np.all(np.isfinite(q)):
        raise ValueError(f"joint angles must be finite, got {q.tolist()}")
    return q


def forward_kinematics(
    joints: JointAngles,
    geometry: ArmGeometry | None = None,
) -> dict[str, np.ndarray]:
    """Position of every servo joint and of the grasp point (base frame).

    Parameters
    ----------
    joints : mapping or sequence
        ``yaw, shoulder, elbow, wrist`` angles in radians (roll does not move
        any of these points: its axis runs through the grasp point).
    geometry : ArmGeometry, optional

    Returns
    -------
    dict of name -> ndarray (3,)
        ``"yaw"`` (table centre), ``"shoulder"``, ``"elbow"``, ``"wrist"``,
        ``"roll"`` (hand) and ``"grasp"``, each chained from the previous one
        by seed 001's direction cosines.
    """
    g = geometry or ArmGeometry()
    yaw, q1, q2, q3 = _joint_vector(joints)
    points = {"yaw": np.array(g.mount, dtype=float), "shoulder": g.shoulder}
    zeta = q1
    points["elbow"] = points["shoulder"] + g.upper_arm * direction_cosines(yaw, zeta)
    zeta += q2
    points["wrist"] = points["elbow"] + g.forearm * direction_cosines(yaw, zeta)
    zeta += q3
    tool = direction_cosines(yaw, zeta)
    points["roll"] = points["wrist"] + g.wrist_to_roll * tool
    points["grasp"] = points["roll"] + g.roll_to_grasp * tool
    return points


def grasp_point(joints: JointAngles, geometry: ArmGeometry | None = None) -> np.ndarray:
    """Only the grasp point of :func:`forward_kinematics`."""
    return forward_kinematics(joints, geometry)["grasp"]


def inverse_kinematics(
    target: np.ndarray | tuple[float, float, float],
    geometry: ArmGeometry | None = None,
    *,
    tool_pitch: float = TOP_DOWN,
    roll: float = 0.0,
) -> dict[str, float]:
    """Joint angles that put the grasp point at ``target`` with the given tool pitch.

    The elbow-up solution is returned (the forearm hangs below the upper arm,
    keeping the arm above the objects it reaches for).

    Parameters
    ----------
    target : (x, y, z)
        Grasp point in the base frame, metres.
    geometry : ArmGeometry, optional
    tool_pitch : float
        Elevation of the gripper axis; ``-pi/2`` (default) points it down.
    roll : float
        Wrist roll, passed through after a limit check.

    Returns
    -------
    dict of joint -> angle
        ``yaw, shoulder, elbow, wrist, roll``.

    Raises
    ------
    ValueError
        If the target is not three finite numbers, is out of the arm's reach or
        needs a joint beyond its limits.
    """
    g = geometry or ArmGeometry()
    p = np.asarray(target, dtype=float).ravel()
    if p.shape != (3,) or not np.all(np.isfinite(p)):
        raise ValueError(f"target must be 3 finite numbers (x, y, z), got {np.asarray(target)!r}")
    rel = p - g.shoulder
    radial = math.hypot(rel[0], rel[1])
    if radial < 1e-6:
        raise ValueError(f"target {p.tolist()} lies on the yaw axis; no unique yaw")
    yaw = math.atan2(rel[1], rel[0])
    # Wrist pivot in the arm's vertical plane (r outwards, z up).
    wx = radial - g.tool_length * math.cos(tool_pitch)
    wz = rel[2] - g.tool_length * math.sin(tool_pitch)
    d2 = wx * wx + wz * wz
    l1, l2 = g.upper_arm, g.forearm
    cos_elbow = (d2 - l1 * l1 - l2 * l2) / (2 * l1 * l2)
    if not -1.0 <= cos_elbow <= 1.0:
        raise ValueError(
            f"target {np.round(p, 4).tolist()} is out of reach: wrist would be "
            f"{math.sqrt(d2):.3f} m from the shoulder, reach is "
            f"{abs(l1 - l2):.3f}-{l1 + l2:.3f} m"
        )
    elbow = -math.acos(cos_elbow)  # elbow up: the forearm bends down
    shoulder = math.atan2(wz, wx) - math.atan2(l2 * math.sin(elbow), l1 + l2 * math.cos(elbow))
    wrist = tool_pitch - shoulder - elbow
    wrist = math.atan2(math.sin(wrist), math.cos(wrist))
    solution = {"yaw": yaw, "shoulder": shoulder, "elbow": elbow, "wrist": wrist, "roll": roll}
    for name, value in solution.items():
        low, high = g.limit(name)
        if not low <= value <= high:
            raise ValueError(
                f"target {np.round(p, 4).tolist()} needs {name} = {value:.3f} rad, "
                f"outside its limits [{low}, {high}]"
            )
    return solution


def within_reach(
    target: np.ndarray | tuple[float, float, float],
    geometry: ArmGeometry | None = None,
    *,
    tool_pitch: float = TOP_DOWN,
    margin: float = 0.0,
) -> bool:
    """Whether the grasp point can reach ``target`` (seed 001 §IV.D step 2).

    ``margin`` (metres) shrinks the reach on both sides so a target that is only
    just reachable counts as out of range.
    """
    g = geometry or ArmGeometry()
    try:
        inverse_kinematics(target, g, tool_pitch=tool_pitch)
    except ValueError:
        return False
    if margin <= 0:
        return True
    p = np.asarray(target, dtype=float)
    rel = p - g.shoulder
    radial = math.hypot(rel[0], rel[1])
    wx = radial - g.tool_length * math.cos(tool_pitch)
    wz = rel[2] - g.tool_length * math.sin(tool_pitch)
    d = math.hypot(wx, wz)
    return abs(g.upper_arm - g.forearm) + margin <= d <= g.upper_arm + g.forearm - margin


def radial_reach(
    height: float, geometry: ArmGeometry | None = None, *, tool_pitch: float = TOP_DOWN
) -> tuple[float, float]:
    """Range of horizontal distances from the yaw axis at which a grasp point at
    ``height`` (base frame z) is reachable, ignoring joint limits."""
    g = geometry or ArmGeometry()
    wz = height - g.shoulder[2] - g.tool_length * math.sin(tool_pitch)
    outer = g.upper_arm + g.forearm
    inner = abs(g.upper_arm - g.forearm)
    if abs(wz) > outer:
        return (math.nan, math.nan)
    r_out = math.sqrt(outer**2 - wz**2)
    r_in = math.sqrt(max(inner**2 - wz**2, 0.0))
    shift = g.tool_length * math.cos(tool_pitch) + (g.shoulder[0] - g.mount[0])
    return (r_in + shift, r_out + shift)


def nudge(
    point: np.ndarray | tuple[float, float, float],
    action: int,
    *,
    step: float,
    geometry: ArmGeometry | None = None,
) -> np.ndarray:
    """Move a top-down grasp point by one seed 000 §2D arm action (base frame).

    The arm camera looks down the gripper with its image x-axis to the arm's
    left and its image y-axis pointing away from the robot, so the seed's
    actions, as the Q-learning module defines them (LEFT reduces the object's
    image offset ``ex``, UP reduces ``ey``), are: 1 LEFT turns the table left
    (counter-clockwise) by an arc of ``step`` metres, 2 RIGHT turns it right,
    3 UP reaches ``step`` further out, 4 DOWN pulls ``step`` back in. Action 5
    (CATCH) and any other value leave the point where it is.
    """
    g = geometry or ArmGeometry()
    p = np.asarray(point, dtype=float).copy()
    if p.shape != (3,) or not np.all(np.isfinite(p)):
        raise ValueError(f"point must be 3 finite numbers, got {point!r}")
    if not step > 0:
        raise ValueError(f"step must be positive, got {step!r}")
    dx, dy = p[0] - g.mount[0], p[1] - g.mount[1]
    radial = math.hypot(dx, dy)
    if radial < 1e-6:
        raise ValueError("point lies on the yaw axis; no left/right/out direction")
    angle = math.atan2(dy, dx)
    if action in (1, 2):
        angle += (step if action == 1 else -step) / radial
    elif action in (3, 4):
        radial += step if action == 3 else -step
    else:
        return p
    p[0] = g.mount[0] + radial * math.cos(angle)
    p[1] = g.mount[1] + radial * math.sin(angle)
    return p
