"""The skills' parameters from the one :class:`~teachbot.config.Settings`."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field, replace

from teachbot.agent.skills.drive import DriveParams
from teachbot.agent.skills.grip import GripParams
from teachbot.agent.skills.point import PointParams
from teachbot.agent.skills.policy import default_centring_policy
from teachbot.agent.skills.track import TrackParams
from teachbot.agent.skills.views import ClearanceParams
from teachbot.config import Settings
from teachbot.control.qlearning import QLearner


@dataclass(frozen=True)
class SkillParams:
    """Every skill's parameters, as the settings set them."""

    grip: GripParams = field(default_factory=GripParams)
    point: PointParams = field(default_factory=PointParams)
    track: TrackParams = field(default_factory=TrackParams)
    drive: DriveParams = field(default_factory=DriveParams)
    views: ClearanceParams = field(default_factory=ClearanceParams)
    alpha: float = 0.1
    gamma: float = 0.8
    seed: int = 0

    @classmethod
    def from_settings(cls, settings: Settings | None) -> SkillParams:
        """The parameters of ``settings`` (defaults when None)."""
        if settings is None:
            return cls()
        point = asdict(settings.point)
        point["success_angle"] = math.radians(point.pop("success_angle_deg"))
        q = settings.qlearning
        return cls(grip=replace(GripParams(), **asdict(settings.grip)),
                   point=replace(PointParams(), **point),
                   track=replace(TrackParams(), **asdict(settings.track)),
                   drive=replace(DriveParams(), **asdict(settings.drive)),
                   views=replace(ClearanceParams(), **asdict(settings.views)),
                   alpha=q.alpha, gamma=q.gamma, seed=q.seed)

    def grip_policy(self) -> QLearner:
        """The centring policy for the grip's dead band."""
        return default_centring_policy(self.seed, self.grip.centre_threshold, self.alpha,
                                       self.gamma)

    def track_policy(self) -> QLearner:
        """The centring policy for the tracking dead band."""
        return default_centring_policy(self.seed, self.track.threshold, self.alpha, self.gamma)


__all__ = ["SkillParams"]
