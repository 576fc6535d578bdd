"""Planned base drives among other objects: a straight back-off, then the view
planner's stand point and way there (:func:`teachbot.agent.skills.views.plan_views`).

The grip's approach and carry use it (:func:`teachbot.agent.skills.grip.planned_drive`);
a carry starts where the base gripped, among objects, so it may first need to
back out straight before it has room to turn.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from teachbot.agent.skills.motion import segment_distance
from teachbot.agent.skills.views import ClearanceParams, Neighbour, ViewPlan, plan_views
from teachbot.robot.base import Robot

__all__ = ["CARRY_BACK_OFFS", "plan_drive"]


class _Posed:
    """A robot as the planner sees it from another pose (``base_pose`` and
    ``geometry`` are all :func:`~teachbot.agent.skills.views.plan_views` reads)."""

    def __init__(self, robot: Robot, pose: tuple[float, float, float]) -> None:
        self.geometry = robot.geometry
        self._pose = pose

    def base_pose(self) -> tuple[float, float, float]:
        return self._pose


def plan_drive(robot: Robot, goal_xy: np.ndarray, stand_off: float,
               neighbours: Sequence[Neighbour],
               params: ClearanceParams, back_offs: tuple[float, ...] = (0.0,)
               ) -> tuple[float, ViewPlan]:
    """The drive that stands the base ``stand_off`` from ``goal_xy`` with the
    most clearance from ``neighbours``: first straight back by one of
    ``back_offs`` metres (in order of preference; a base standing among
    objects, as after a grasp, may have no room to turn where it is), then the
    view planner's way (:func:`~teachbot.agent.skills.views.plan_views`).
    Returns ``(back-off, plan)`` with ``plan.clearance`` the least gap of both."""
    x, y, yaw = robot.base_pose()
    here = np.array([x, y])
    u = np.array([math.cos(yaw), math.sin(yaw)])
    best: tuple[float, float, ViewPlan] | None = None
    for back in back_offs:
        behind = here - back * u
        reverse = min((segment_distance(n.xy, here, behind) - params.base_half_width - n.radius
                       for n in neighbours), default=math.inf) if back > 0 else math.inf
        plan = plan_views(_Posed(robot, (float(behind[0]), float(behind[1]), yaw)), goal_xy,
                          stand_off, neighbours, params)
        plan.clearance = min(plan.clearance, reverse)
        if plan.clearance >= params.clearance:
            return back, plan
        if best is None or plan.clearance > best[1] + 1e-9:
            best = (back, plan.clearance, plan)
    assert best is not None
    return best[0], best[2]


#: Straight back-offs tried before a carry turns (metres, in order of preference).
CARRY_BACK_OFFS = (0.0, 0.05, 0.10, 0.15, 0.20, 0.25)
