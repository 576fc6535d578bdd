"""Ground-truth judges of the skills, shared by the episode runners and ``evaluate
skills``: the true pointing error, an object pushed by its free joint, and the
pointing goal. In a module of their own so that :mod:`teachbot.evaluation.episodes`
and :mod:`teachbot.evaluation.skills` need not import each other.
"""

from __future__ import annotations

import math

import numpy as np

#: Pointing success: the gripper axis within this many degrees of the object (3-D).
GOAL_POINT_DEG = 10.0


def true_pointing_errors(world, name: str) -> tuple[float, float]:
    """Degrees between the simulated gripper axis and the line from the grasp
    site to object ``name``'s true centre: in 3-D and in the horizontal plane."""
    hand, grasp = world.body_position("hand"), world.grasp_site_position()
    axis = grasp - hand
    to_object = world.truth.object_position(name) - grasp

    def angle(a: np.ndarray, b: np.ndarray) -> float:
        cos = float(np.dot(a, b) / (np.linalg.norm(a) * np.linalg.norm(b)))
        return math.degrees(math.acos(float(np.clip(cos, -1.0, 1.0))))

    return angle(axis, to_object), angle(axis[:2], to_object[:2])


class Pusher:
    """A world listener that slides object ``name`` at ``velocity`` (m/s, world
    x/y) while ``on`` is True, by its free joint (ground truth: evaluation only)."""

    def __init__(self, world, name: str, velocity: tuple[float, float]) -> None:
        mj = world._mj
        joint = mj.mj_name2id(world.model, mj.mjtObj.mjOBJ_JOINT, f"{name}_free")
        if joint < 0:
            raise ValueError(f"no free joint for object {name!r}")
        self.qadr = int(world.model.jnt_qposadr[joint])
        self.dadr = int(world.model.jnt_dofadr[joint])
        self.velocity = np.asarray(velocity, dtype=float)
        self.on = False

    def __call__(self, world) -> None:
        if self.on:
            world.data.qpos[self.qadr:self.qadr + 2] += self.velocity * world.control_dt
            world.data.qvel[self.dadr:self.dadr + 6] = 0.0
