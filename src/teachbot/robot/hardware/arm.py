"""A servo arm on an LSC board: joint angles <-> servo pulses, joint limits and
a speed limit enforced before anything is sent, and the control package's PID
closing the loop on the positions the servos report.
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping
from dataclasses import dataclass, field

from teachbot.control.kinematics import ArmGeometry
from teachbot.control.pid import PositionalPID
from teachbot.robot.hardware.lsc import PULSE_MAX, PULSE_MIN, TIME_MAX_MS, LscBoard
from teachbot.robot.hardware.settings import ArmSettings


@dataclass(frozen=True)
class JointMap:
    """How one joint's angle maps to its servo's pulse: ``pulse = centre + k * angle``."""

    name: str
    servo_id: int
    centre: int
    per_rad: float
    low: float
    high: float

    def pulse(self, angle: float) -> int:
        return round(self.centre + self.per_rad * angle)

    def angle(self, pulse: float) -> float:
        return (float(pulse) - self.centre) / self.per_rad


def joint_maps(settings: ArmSettings) -> tuple[JointMap, ...]:
    """The joints of ``settings``, checked for consistency.

    Raises
    ------
    ValueError
        When the per-joint lists differ in length, ids repeat, a gain is 0, a
        joint has no limits, or a limit maps outside the pulse range 500..2500.
    """
    n = len(settings.joints)
    lists = {"servo_ids": settings.servo_ids, "centre_pulse": settings.centre_pulse,
             "pulse_per_rad": settings.pulse_per_rad}
    bad = [k for k, v in lists.items() if len(v) != n]
    if bad:
        raise ValueError(f"[arm] {', '.join(bad)} must have one entry per joint ({n}: "
                         f"{', '.join(settings.joints)})")
    if len(set(settings.servo_ids)) != n:
        raise ValueError(f"[arm] servo_ids repeat: {list(settings.servo_ids)}")
    limits = {name: (lo, hi) for name, lo, hi in settings.limits}
    out = []
    for name, sid, centre, k in zip(settings.joints, settings.servo_ids, settings.centre_pulse,
                                    settings.pulse_per_rad, strict=True):
        if k == 0:
            raise ValueError(f"[arm] pulse_per_rad of {name} is 0")
        if name not in limits:
            raise ValueError(f"[arm] joint {name} has no limits; add ({name!r}, low, high)")
        lo, hi = limits[name]
        joint = JointMap(name, int(sid), int(centre), float(k), float(lo), float(hi))
        ends = sorted((joint.pulse(lo), joint.pulse(hi)))
        if lo >= hi or ends[0] < PULSE_MIN or ends[1] > PULSE_MAX:
            raise ValueError(f"[arm] limits of {name} ({lo}, {hi}) rad map to pulses {ends}, "
                             f"outside {PULSE_MIN}..{PULSE_MAX} (or low >= high)")
        out.append(joint)
    return tuple(out)


@dataclass(frozen=True)
class MovePlan:
    """What will be sent: pulses per servo, the move time, and which joints were
    held at a limit (asked beyond it)."""

    pulses: dict[int, int]
    time_ms: int
    angles: dict[str, float]
    clamped: tuple[str, ...] = field(default=())


def plan_move(
    joints: tuple[JointMap, ...],
    targets: Mapping[str, float],
    current: Mapping[str, float],
    *,
    max_speed: float,
    time_ms: int = 0,
) -> MovePlan:
    """Angles clamped to the limits, then a move time long enough that no joint
    exceeds ``max_speed`` (rad/s).

    Raises
    ------
    ValueError
        For an unknown joint or a target that is not a finite number.
    """
    by_name = {j.name: j for j in joints}
    unknown = sorted(set(targets) - set(by_name))
    if unknown:
        raise ValueError(f"unknown arm joint(s) {unknown}; known: {', '.join(by_name)}")
    if max_speed <= 0:
        raise ValueError(f"max_speed must be > 0 rad/s, got {max_speed}")
    angles, clamped, slowest = {}, [], float(time_ms) / 1000.0
    for name, value in targets.items():
        value = float(value)
        if not math.isfinite(value):
            raise ValueError(f"joint {name}: target must be a finite angle, got {value}")
        j = by_name[name]
        held = min(max(value, j.low), j.high)
        if held != value:
            clamped.append(name)
        angles[name] = held
        slowest = max(slowest, abs(held - float(current.get(name, held))) / max_speed)
    ms = min(TIME_MAX_MS, math.ceil(slowest * 1000.0))
    pulses = {by_name[n].servo_id: by_name[n].pulse(a) for n, a in angles.items()}
    return MovePlan(pulses, ms, angles, tuple(clamped))


class ServoArm:
    """Joint-space control of an arm on an :class:`LscBoard`.

    Parameters
    ----------
    board : LscBoard
    settings : ArmSettings
    """

    def __init__(self, board: LscBoard, settings: ArmSettings) -> None:
        self.board = board
        self.settings = settings
        self.joints = joint_maps(settings)
        self._targets: dict[str, float] = {}
        self.last_plan: MovePlan | None = None

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(j.name for j in self.joints)

    def geometry(self) -> ArmGeometry:
        """Link lengths and limits for the kinematics (the tool as wrist-to-grasp)."""
        s = self.settings
        return ArmGeometry(mount=(0.0, 0.0, 0.0), shoulder_height=s.shoulder_height,
                           upper_arm=s.upper_arm, forearm=s.forearm, wrist_to_roll=0.0,
                           roll_to_grasp=s.tool, limits=tuple(s.limits),
                           max_opening=s.max_opening)

    def read(self) -> dict[str, float]:
        """Joint angles from the positions the servos report."""
        pulses = self.board.positions([j.servo_id for j in self.joints])
        return {j.name: j.angle(pulses[j.servo_id]) for j in self.joints}

    def move(self, targets: Mapping[str, float], *, time_ms: int = 0,
             current: Mapping[str, float] | None = None) -> MovePlan:
        """Move joints to ``targets`` within the limits and the speed limit."""
        now = dict(self._targets) if current is None else dict(current)
        plan = plan_move(self.joints, targets, now, max_speed=self.settings.max_speed,
                         time_ms=time_ms)
        self.board.move(plan.pulses, plan.time_ms)
        self._targets.update(plan.angles)
        self.last_plan = plan
        return plan

    def targets(self) -> dict[str, float]:
        return dict(self._targets)

    def settle(self, targets: Mapping[str, float], *, cycles: int = 10, dt: float = 0.1,
               gains: tuple[float, float, float] = (0.2, 6.0, 0.0),
               tolerance: float = 0.01) -> dict[str, float]:
        """Close the loop on the read-back positions: each cycle the PID adds a
        correction to the command (a servo sagging under load, a dead band),
        until every joint is within ``tolerance`` rad. Returns the last errors."""
        pids = {n: PositionalPID(*gains, dt=dt, output_limits=(-0.2, 0.2)) for n in targets}
        errors: dict[str, float] = {}
        for _ in range(max(1, cycles)):
            measured = self.read()
            errors = {n: float(t) - measured[n] for n, t in targets.items()}
            if all(abs(e) <= tolerance for e in errors.values()):
                break
            command = {n: float(t) + pids[n].update(float(t), measured[n])
                       for n, t in targets.items()}
            self.board.move(plan_move(self.joints, command, measured,
                                      max_speed=self.settings.max_speed).pulses,
                            int(dt * 1000))
            time.sleep(dt)
        return errors

    def set_gripper(self, opening: float) -> int:
        """Servo the gripper to ``opening`` metres (clamped to 0..max_opening); the pulse sent."""
        s = self.settings
        if s.gripper_id < 0:
            raise ValueError("this arm has no gripper ([arm] gripper_id = -1)")
        share = min(max(float(opening) / s.max_opening, 0.0), 1.0)
        pulse = round(s.gripper_pulse_closed
                          + share * (s.gripper_pulse_open - s.gripper_pulse_closed))
        self.board.move({s.gripper_id: pulse}, 300)
        return pulse

    def gripper_opening(self) -> float:
        s = self.settings
        pulse = self.board.positions([s.gripper_id])[s.gripper_id]
        share = (pulse - s.gripper_pulse_closed) / (s.gripper_pulse_open - s.gripper_pulse_closed)
        return min(max(share, 0.0), 1.0) * s.max_opening
