"""Direct motion of the robot's body, for remote controls (the seed 001 app's buttons).

A :class:`Body` is the Controller's robot seen joint by joint: a base velocity
that runs while time passes (:meth:`Body.advance`), arm joint targets, the
gripper, and a halt. On the simulator (or hardware) it drives the real robot
through the :class:`~teachbot.robot.base.Robot` interface; in an imagined scene
it moves the Controller's :class:`~teachbot.agent.views.ImaginedBody`, from
which the imagined camera view is drawn, and every result is ``imagined``.

Every action returns an :class:`~teachbot.types.ActionResult`; a value out of
range is a ValueError that names it and the accepted range.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from teachbot.types import ActionResult

__all__ = ["Body", "BodyLimits"]


@dataclass(frozen=True)
class BodyLimits:
    """What a remote control may ask: base speeds (m/s, rad/s), joint angles (rad),
    and how long an arm or gripper move is given to settle (s)."""

    max_linear: float = 0.5
    max_angular: float = 1.5
    max_joint: float = 2 * math.pi
    settle_s: float = 0.5


class Body:
    """The robot's base, arm and gripper, moved directly.

    Parameters
    ----------
    controller : Controller
        Its ``world`` (None when imagined), ``imagined_body`` and ``motion`` are used.
    limits : BodyLimits, optional
    """

    def __init__(self, controller: Any, limits: BodyLimits | None = None) -> None:
        self.controller = controller
        self.limits = limits or BodyLimits()
        self._velocity = (0.0, 0.0)

    @property
    def world(self) -> Any:
        return self.controller.world

    @property
    def imagined(self) -> bool:
        return self.world is None

    def joint_names(self) -> tuple[str, ...]:
        """The arm's joints (fingers excluded)."""
        if self.world is None:
            return tuple(self.controller.imagined_body.joints)
        return tuple(k for k in self.world.joint_states().positions if not k.startswith("finger"))

    def _result(self, name: str, target: str | None = None, cause: str | None = None
                ) -> ActionResult:
        return ActionResult(name, True, cause, target, imagined=self.imagined)

    def set_velocity(self, linear: float, angular: float) -> ActionResult:
        """Drive the base at ``linear`` m/s and ``angular`` rad/s (left positive)
        while time passes (:meth:`advance`); (0, 0) halts."""
        lim = self.limits
        for name, value, top in (("linear", linear, lim.max_linear),
                                 ("angular", angular, lim.max_angular)):
            if not isinstance(value, int | float) or not math.isfinite(value) or abs(value) > top:
                raise ValueError(f"{name} must be a number within ±{top}, got {value!r}")
        if linear == 0 and angular == 0:
            return self.halt("zero velocity")
        self._velocity = (float(linear), float(angular))
        world = self.world
        if world is not None:
            r, track = world.wheel_radius, world.wheel_track
            world.set_wheel_velocities((linear - angular * track / 2) / r,
                                       (linear + angular * track / 2) / r)
        return self._result("drive", f"{linear:+.2f} m/s {angular:+.2f} rad/s")

    def advance(self, dt: float) -> None:
        """Let ``dt`` seconds pass with the base velocity set (the simulator steps)."""
        if not (math.isfinite(dt) and dt >= 0):
            raise ValueError(f"dt must be finite seconds >= 0, got {dt!r}")
        if self.world is not None:
            self.world.wait(dt)
        else:
            self.controller.imagined_body.advance(*self._velocity, dt)

    def halt(self, cause: str = "stop") -> ActionResult:
        """Stop the wheels and hold the arm where it is."""
        self._velocity = (0.0, 0.0)
        return self.controller.stop(cause)

    def set_arm(self, joints: Mapping[str, float]) -> ActionResult:
        """Arm joint targets in radians (the simulator clamps them to the joint
        limits), given :attr:`BodyLimits.settle_s` to get there."""
        known = self.joint_names()
        bad = sorted(set(joints) - set(known))
        if bad or not joints:
            raise ValueError(f"unknown arm joint(s) {bad}; known: {', '.join(known)}")
        top = self.limits.max_joint
        for name, value in joints.items():
            if not isinstance(value, int | float) or not math.isfinite(value) or abs(value) > top:
                raise ValueError(f"joint {name} must be finite radians within ±{top:.4g}, "
                                 f"got {value!r}")
        if self.world is not None:
            self.world.set_joint_targets(dict(joints))
            self.world.wait(self.limits.settle_s)
        else:
            self.controller.imagined_body.joints.update({k: float(v) for k, v in joints.items()})
        return self._result("arm", ",".join(sorted(joints)))

    def grip(self) -> ActionResult:
        """Close the gripper on whatever is between the fingers."""
        if self.world is not None:
            self.world.set_gripper(0.0)
            self.world.wait(self.limits.settle_s)
        else:
            self.controller.imagined_body.gripper_closed = True
        return self._result("grip")

    def release(self) -> ActionResult:
        """Open the gripper (the motion port's own release where it has one)."""
        self.controller.imagined_body.gripper_closed = False
        result = self.controller.motion.release()
        if result.name == "release" and not result.ok and self.world is None:
            return ActionResult("release", True, None, None, imagined=True)
        return result

    def pose(self) -> dict[str, Any]:
        """Base pose ``[x, y, yaw]``, arm joints, gripper opening, simulated time."""
        world = self.world
        if world is not None:
            x, y, yaw = world.base_pose()
            positions = world.joint_states().positions
            joints = {k: round(v, 4) for k, v in positions.items() if not k.startswith("finger")}
            gripper = round(float(world.gripper_opening()), 4)
            sim_time: float | None = round(float(world.time), 3)
        else:
            body = self.controller.imagined_body
            x, y, yaw = body.x, body.y, body.yaw
            joints = {k: round(v, 4) for k, v in body.joints.items()}
            gripper = 0.0 if body.gripper_closed else 1.0
            sim_time = None
        return {"base_pose": [round(x, 4), round(y, 4), round(yaw, 4)], "joints": joints,
                "gripper_opening": gripper, "sim_time": sim_time}
