"""The MuJoCo backend of the tracking env: centre an object in the real
(simulated) arm camera and catch it (seed 000 §2D), under the rules of
:class:`teachbot.control.tracking_env.TrackingEnv` (one env, two backends).

Each episode puts one object (random kind and colour) in the arm's reach and
the gripper above it at a random offset; the observation is what the vision
pipeline finds in the arm camera: ``[ex, ey, distance]`` (object centroid minus
image centre over half the image size, camera-to-top depth over
``max_distance``). Actions move the arm as :func:`teachbot.control.kinematics.nudge`
says (1 LEFT, 2 RIGHT, 3 UP, 4 DOWN, 5 CATCH), through the joint servo loop.
The reward is the seed's table for the state of the object's *true* offset
(its centre projected into the camera: the teacher's judgement), so noisy
vision cannot earn rewards. Ends, as for every backend: CATCH in state 5
(``"caught"``), CATCH elsewhere (``"missed"``, unless ``missed_catch_ends=False``),
the object out of view or out of the arm's reach (``"lost"``), ``max_steps``
(``"truncated"``).

Registered as ``"teachbot/SimTracking-v0"`` on import.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any, ClassVar

import gymnasium as gym
import numpy as np

from teachbot.control.kinematics import TOP_DOWN, inverse_kinematics, nudge
from teachbot.control.qlearning import Action
from teachbot.control.tracking_env import TrackingEnv, make_observation, offset_from_pixels
from teachbot.robot.sim.scenes import COLOUR_RGBA, PRIMITIVE_KINDS, Scene, make_object
from teachbot.robot.sim.world import SimWorld

ENV_ID = "teachbot/SimTracking-v0"


class MuJoCoTrackingBackend:
    """The simulated arm and its camera as a tracking backend.

    Implements :class:`~teachbot.control.tracking_env.TrackingBackend`.

    Parameters
    ----------
    step : float, keyword-only
        Arm move of one action, metres.
    start_offset : float, keyword-only
        Largest start offset of the gripper from above the object, metres.
    hover : float, keyword-only
        Grasp point height above the object's top, metres.
    max_distance : float, keyword-only
        Depth that maps to observation 1.
    arm_size : (width, height), keyword-only
        Arm camera resolution.
    kinds : tuple of str, keyword-only
        Object kinds drawn from.
    settle : float, keyword-only
        Simulated seconds after each move before the next picture.
    world_options : dict, optional, keyword-only
        More :class:`SimWorld` arguments (``mode``, ``servo``, ``gl_backend``).
    """

    render_modes = ("rgb_array",)

    def __init__(
        self,
        *,
        step: float = 0.008,
        start_offset: float = 0.05,
        hover: float = 0.10,
        max_distance: float = 1.0,
        arm_size: tuple[int, int] = (160, 120),
        kinds: tuple[str, ...] = PRIMITIVE_KINDS,
        settle: float = 0.15,
        world_options: dict[str, Any] | None = None,
    ) -> None:
        if step <= 0 or start_offset < 0 or hover <= 0 or max_distance <= 0:
            raise ValueError("step, hover and max_distance must be > 0 and start_offset >= 0")
        unknown = set(kinds) - set(PRIMITIVE_KINDS)
        if not kinds or unknown:
            raise ValueError(f"kinds must be among {', '.join(PRIMITIVE_KINDS)}, "
                             f"got {sorted(unknown) or 'none'}")
        self.step_size, self.start_offset, self.hover = float(step), float(start_offset), hover
        self.max_distance, self.arm_size = float(max_distance), arm_size
        self.kinds, self.settle = tuple(kinds), float(settle)
        self.world_options = dict(world_options or {})
        self.world: SimWorld | None = None
        self.colour = "red"
        self.object_name = ""
        self._point = np.zeros(3)
        self._effects = None
        self._last_obs = np.array([0.0, 0.0, 1.0], dtype=np.float32)

    def reset(self, rng: np.random.Generator, options: Mapping[str, Any], *,
              threshold: float) -> None:
        """A new world with one object in reach and the gripper above it, off-centre."""
        if self.world is not None:
            self.world.close()
        kind = str(rng.choice(self.kinds))
        self.colour = str(rng.choice([c for c in COLOUR_RGBA if c not in ("black", "white")]))
        radial = rng.uniform(0.17, 0.23)
        bearing = rng.uniform(-0.4, 0.4)
        xy = (0.10 + radial * math.cos(bearing), radial * math.sin(bearing))
        obj = make_object(kind, self.colour, xy, yaw=float(rng.uniform(-math.pi, math.pi)),
                          rng=np.random.default_rng(int(rng.integers(2**31))))
        self.object_name = obj.name
        self.world = SimWorld(Scene(objects=[obj]), scene_size=(64, 48), arm_size=self.arm_size,
                              **self.world_options)
        self._effects: dict[Action, tuple[float, float]] | None = None
        angle = rng.uniform(0, 2 * math.pi)
        r = rng.uniform(0.3, 1.0) * self.start_offset
        self._point = np.array([xy[0] + r * math.cos(angle), xy[1] + r * math.sin(angle),
                                obj.height + self.hover])
        q = inverse_kinematics(self._point, self.world.geometry, tool_pitch=TOP_DOWN)
        self.world.set_arm_pose(q)  # start there (no swing from the stow pose)
        self.world.wait(0.2)
        self._last_obs = np.array([0.0, 0.0, 1.0], dtype=np.float32)

    def act(self, action: Action) -> bool:
        if action is Action.CATCH:
            return True
        point = nudge(self._point, int(action), step=self.step_size,
                      geometry=self.world.geometry)
        try:
            q = inverse_kinematics(point, self.world.geometry, tool_pitch=TOP_DOWN)
        except ValueError:  # the arm cannot go there
            return False
        self._point = point
        self.world.set_joint_targets(q)
        self.world.wait(self.settle)
        return True

    def observe(self, rng: np.random.Generator) -> tuple[np.ndarray, bool]:
        """What the vision pipeline finds of the object's colour in the arm camera."""
        from teachbot.vision.segment import extract_regions

        frame = self.world.frame("arm", depth=True)
        regions = [r for r in extract_regions(frame.rgb, colour=self.colour) if r.area >= 12]
        if not regions:
            return self._last_obs, False
        region = max(regions, key=lambda r: r.area)
        k = frame.intrinsics
        ex, ey = offset_from_pixels(*region.centroid, width=k.width, height=k.height)
        d = frame.depth[region.mask_in_frame(frame.rgb.shape) & np.isfinite(frame.depth)]
        distance = float(np.percentile(d, 10)) if d.size else self.max_distance
        self._last_obs = make_observation(ex, ey, distance, max_distance=self.max_distance)
        return self._last_obs, True

    def true_offset(self) -> tuple[float, float]:
        """The object's centre projected into the arm camera (ground truth)."""
        w = self.world
        pose = w.camera_pose("arm")
        p = w.truth.object_position(self.object_name)
        cam = np.linalg.inv(pose) @ np.r_[p, 1.0]
        k = w.intrinsics("arm")
        u = k.fx * cam[0] / cam[2] + k.cx
        v = k.fy * cam[1] / cam[2] + k.cy
        return (u - k.cx) / (k.width / 2), (v - k.cy) / (k.height / 2)

    def action_effects(self) -> dict[Action, tuple[float, float]]:
        """How each move shifts the object's true image offset from the episode's start pose.

        Measured once per episode by teleporting the arm to each nudged pose
        and back (no physics step): ground truth, for a scripted teacher.
        """
        if self._effects is None:
            w = self.world
            home = {j: w.joint_states().positions[j] for j in w.joint_names}
            before = np.array(self.true_offset())
            effects = {}
            for action in (Action.LEFT, Action.RIGHT, Action.UP, Action.DOWN):
                point = nudge(self._point, int(action), step=self.step_size, geometry=w.geometry)
                w.set_arm_pose(inverse_kinematics(point, w.geometry, tool_pitch=TOP_DOWN))
                effects[action] = tuple(float(v) for v in np.array(self.true_offset()) - before)
            w.set_arm_pose(home)
            self._effects = effects
        return dict(self._effects)

    def info(self) -> dict[str, Any]:
        return {"object": self.object_name}

    def render(self, mode: str) -> np.ndarray | None:
        return None if self.world is None else self.world.frame("arm", depth=False).rgb

    def close(self) -> None:
        if self.world is not None:
            self.world.close()
            self.world = None


class SimTrackingEnv(TrackingEnv):
    """The tracking env (its rules) over :class:`MuJoCoTrackingBackend`.

    Parameters
    ----------
    threshold, max_steps, missed_catch_ends, reward_table, render_mode : keyword-only
        The rules, as :class:`~teachbot.control.tracking_env.TrackingEnv`.
    **backend
        :class:`MuJoCoTrackingBackend` parameters (``step``, ``start_offset``,
        ``hover``, ``max_distance``, ``arm_size``, ``kinds``, ``settle``,
        ``world_options``).
    """

    metadata: ClassVar[dict[str, Any]] = {"render_modes": ["rgb_array"], "render_fps": 5}

    def __init__(self, *, threshold: float = 0.1, max_steps: int = 40,
                 missed_catch_ends: bool = True, reward_table: Any = None,
                 render_mode: str | None = None, **backend: Any) -> None:
        super().__init__(MuJoCoTrackingBackend(**backend), threshold=threshold,
                         max_steps=max_steps, missed_catch_ends=missed_catch_ends,
                         reward_table=reward_table, render_mode=render_mode)

    @property
    def world(self) -> SimWorld | None:
        """The current episode's simulated world (None before :meth:`reset`)."""
        return self.backend.world


if ENV_ID not in gym.registry:
    gym.register(id=ENV_ID, entry_point=SimTrackingEnv)
