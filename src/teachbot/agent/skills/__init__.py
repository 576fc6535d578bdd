"""The robot's skills: find-approach-grip, point, track, look and drive, each
a sequence of phase functions over a skill context (:mod:`.run`), made of the
movement primitives of :mod:`.motion` and the sensing of :mod:`.sensing`,
acting on one :class:`~teachbot.agent.skills.target.Target`.

Only the :class:`~teachbot.robot.base.Robot` interface is used; ground truth
never enters (tests and the evaluations check against it).
"""

from teachbot.agent.skills.drive import DriveOutcome, DriveParams, drive
from teachbot.agent.skills.grip import GripOutcome, GripParams, find_approach_grip
from teachbot.agent.skills.look import LookOutcome, look
from teachbot.agent.skills.motion import BaseParams, go_home
from teachbot.agent.skills.point import (
    PointOutcome,
    PointParams,
    point_at,
    pointing_error,
    pointing_pose,
)
from teachbot.agent.skills.policy import default_centring_policy
from teachbot.agent.skills.run import GripFailure, SkillFailure, SkillRun
from teachbot.agent.skills.sensing import KindParams, SenseParams, arm_offset, kind_from_above
from teachbot.agent.skills.target import (
    KIND_WORDS,
    SEEN_TO_KIND,
    GripTask,
    Target,
    task_from_command,
)
from teachbot.agent.skills.track import DEFAULT_TRACK_SECONDS, TrackOutcome, TrackParams, track

__all__ = [
    "DEFAULT_TRACK_SECONDS", "KIND_WORDS", "SEEN_TO_KIND", "BaseParams", "DriveOutcome",
    "DriveParams", "GripFailure", "GripOutcome", "GripParams", "GripTask", "KindParams",
    "LookOutcome", "PointOutcome", "PointParams", "SenseParams", "SkillFailure", "SkillRun",
    "Target", "TrackOutcome", "TrackParams", "arm_offset", "default_centring_policy", "drive",
    "find_approach_grip", "go_home", "kind_from_above", "look", "point_at", "pointing_error",
    "pointing_pose", "task_from_command", "track",
]
