"""The MuJoCo-backed tracking env: centre an object in the real (simulated) arm
camera and catch it (seed 000 §2D), with the spaces of
:mod:`teachbot.control.tracking_env` so learners and teachers work with either.

Each episode puts one object (random kind and colour) in the arm's reach and
the gripper above it at a random offset; the observation is what the vision
pipeline finds in the arm camera: ``[ex, ey, distance]`` (object centroid minus
image centre over half the image size, camera-to-top depth over
``max_distance``). Actions move the arm as :func:`teachbot.control.kinematics.nudge`
says (1 LEFT, 2 RIGHT, 3 UP, 4 DOWN, 5 CATCH). The reward is the seed's table
for the state of the object's *true* offset (its centre projected into the
camera: the teacher's judgement), so noisy vision cannot earn rewards.
Ends: CATCH in state 5 (``"caught"``), the object out of view (``"lost"``),
``max_steps`` (``"truncated"``).

Registered as ``"teachbot/SimTracking-v0"`` on import.
"""

from __future__ import annotations

import math
from typing import Any, ClassVar

import gymnasium as gym
import numpy as np

from teachbot.control.kinematics import TOP_DOWN, inverse_kinematics, nudge
from teachbot.control.qlearning import SEED_REWARD, Action, offset_state
from teachbot.control.tracking_env import action_space, observation_space
from teachbot.robot.sim.scenes import COLOUR_RGBA, PRIMITIVE_KINDS, Scene, make_object
from teachbot.robot.sim.world import SimWorld

ENV_ID = "teachbot/SimTracking-v0"


class SimTrackingEnv(gym.Env):
    """Centring in the MuJoCo arm camera.

    Parameters
    ----------
    threshold : float, keyword-only
        Dead band of state 5 (normalised image units).
    step : float, keyword-only
        Arm move of one action, metres.
    start_offset : float, keyword-only
        Largest start offset of the gripper from above the object, metres.
    hover : float, keyword-only
        Grasp point height above the object's top, metres.
    max_distance : float, keyword-only
        Depth that maps to observation 1.
    max_steps : int, keyword-only
    arm_size : (width, height), keyword-only
        Arm camera resolution.
    kinds : tuple of str, keyword-only
        Object kinds drawn from.
    settle : float, keyword-only
        Simulated seconds after each move before the next picture.
    """

    metadata: ClassVar[dict[str, Any]] = {"render_modes": ["rgb_array"], "render_fps": 5}

    def __init__(
        self,
        *,
        threshold: float = 0.1,
        step: float = 0.008,
        start_offset: float = 0.05,
        hover: float = 0.10,
        max_distance: float = 1.0,
        max_steps: int = 40,
        arm_size: tuple[int, int] = (160, 120),
        kinds: tuple[str, ...] = PRIMITIVE_KINDS,
        settle: float = 0.15,
        render_mode: str | None = None,
    ) -> None:
        super().__init__()
        if not 0 < threshold < 1:
            raise ValueError(f"threshold must be in (0, 1), got {threshold!r}")
        if step <= 0 or start_offset < 0 or hover <= 0 or max_distance <= 0:
            raise ValueError("step, hover and max_distance must be > 0 and start_offset >= 0")
        if max_steps < 1:
            raise ValueError(f"max_steps must be >= 1, got {max_steps!r}")
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        self.threshold, self.step_size = float(threshold), float(step)
        self.start_offset, self.hover = float(start_offset), float(hover)
        self.max_distance, self.max_steps = float(max_distance), int(max_steps)
        self.arm_size, self.kinds, self.settle = arm_size, tuple(kinds), float(settle)
        self.render_mode = render_mode
        self.observation_space = observation_space()
        self.action_space = action_space()
        self.world: SimWorld | None = None
        self._colour = "red"
        self._name = ""
        self._point = np.zeros(3)
        self._steps = 0
        self._last_obs = np.zeros(3, dtype=np.float32)

    # -- helpers -----------------------------------------------------------

    def _move(self) -> None:
        q = inverse_kinematics(self._point, self.world.geometry, tool_pitch=TOP_DOWN)
        self.world.set_joint_targets(q)
        self.world.wait(self.settle)

    def _observe(self) -> tuple[np.ndarray, bool]:
        from teachbot.vision.segment import extract_regions

        frame = self.world.frame("arm", depth=True)
        regions = [r for r in extract_regions(frame.rgb, colour=self._colour) if r.area >= 12]
        if not regions:
            return self._last_obs, False
        region = max(regions, key=lambda r: r.area)
        k = frame.intrinsics
        ex = (region.centroid[0] - k.cx) / (k.width / 2)
        ey = (region.centroid[1] - k.cy) / (k.height / 2)
        d = frame.depth[region.mask_in_frame(frame.rgb.shape) & np.isfinite(frame.depth)]
        dist = float(np.percentile(d, 10)) / self.max_distance if d.size else 1.0
        obs = np.clip(np.array([ex, ey, dist], dtype=np.float32), self.observation_space.low,
                      self.observation_space.high)
        self._last_obs = obs
        return obs, True

    def true_offset(self) -> tuple[float, float]:
        """The object's centre projected into the arm camera (ground truth)."""
        w = self.world
        pose = w.camera_pose("arm")
        p = w.truth.object_position(self._name)
        cam = np.linalg.inv(pose) @ np.r_[p, 1.0]
        k = w.intrinsics("arm")
        u = k.fx * cam[0] / cam[2] + k.cx
        v = k.fy * cam[1] / cam[2] + k.cy
        return (u - k.cx) / (k.width / 2), (v - k.cy) / (k.height / 2)

    def true_state(self) -> int:
        ex, ey = self.true_offset()
        return offset_state(ex, ey, threshold=self.threshold)

    def _info(self, outcome: str) -> dict[str, Any]:
        ex, ey = self.true_offset()
        return {"outcome": outcome, "state": offset_state(ex, ey, threshold=self.threshold),
                "offset": (float(ex), float(ey)), "object": self._name}

    # -- gymnasium API -----------------------------------------------------

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        rng = self.np_random
        if self.world is not None:
            self.world.close()
        kind = str(rng.choice(self.kinds))
        self._colour = str(rng.choice([c for c in COLOUR_RGBA if c not in ("black", "white")]))
        radial = rng.uniform(0.17, 0.23)
        bearing = rng.uniform(-0.4, 0.4)
        xy = (0.10 + radial * math.cos(bearing), radial * math.sin(bearing))
        obj = make_object(kind, self._colour, xy, yaw=float(rng.uniform(-math.pi, math.pi)),
                          rng=np.random.default_rng(int(rng.integers(2**31))))
        self._name = obj.name
        self.world = SimWorld(Scene(objects=[obj]), scene_size=(64, 48), arm_size=self.arm_size)
        angle = rng.uniform(0, 2 * math.pi)
        r = rng.uniform(0.3, 1.0) * self.start_offset
        self._point = np.array([xy[0] + r * math.cos(angle), xy[1] + r * math.sin(angle),
                                obj.height + self.hover])
        q = inverse_kinematics(self._point, self.world.geometry, tool_pitch=TOP_DOWN)
        self.world.set_arm_pose(q)  # start there (no swing from the stow pose)
        self.world.wait(0.2)
        self._steps = 0
        obs, _ = self._observe()
        return obs, self._info("running")

    def step(self, action: int):
        if self.world is None:
            raise RuntimeError("call reset() before step()")
        if not self.action_space.contains(action):
            raise ValueError(f"action must be one of 1..5 (Action values), got {action!r}")
        action = Action(int(action))
        state = self.true_state()
        reward = float(SEED_REWARD[state - 1, action - 1])
        self._steps += 1
        terminated, outcome = False, "running"
        if action is Action.CATCH:
            if state == 5:
                terminated, outcome = True, "caught"
        else:
            self._point = nudge(self._point, int(action), step=self.step_size,
                                geometry=self.world.geometry)
            try:
                self._move()
            except ValueError:  # the arm cannot go there: the object is lost to it
                terminated, outcome = True, "lost"
        obs, seen = self._observe()
        if not terminated and not seen:
            terminated, outcome = True, "lost"
        truncated = not terminated and self._steps >= self.max_steps
        if truncated:
            outcome = "truncated"
        return obs, reward, terminated, truncated, self._info(outcome)

    def render(self):
        if self.render_mode != "rgb_array" or self.world is None:
            return None
        return self.world.frame("arm", depth=False).rgb

    def close(self) -> None:
        if self.world is not None:
            self.world.close()
            self.world = None


if ENV_ID not in gym.registry:
    gym.register(id=ENV_ID, entry_point=SimTrackingEnv)
