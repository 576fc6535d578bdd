"""What the robot sees, as the dialogue's :class:`PerceptionPort`: regions from
the vision pipeline over any frame source (a picture, the simulator's head
camera with depth), turned into :class:`SeenObject` values."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from teachbot.dialogue.ports import (
    ScriptedScene,
    SeenObject,
)
from teachbot.types import Region

#: Shape labels the dialogue knows (the vision classifier may also say "unknown").
KNOWN_SHAPES = frozenset({"circle", "square", "rectangle", "triangle"})
#: Colour names of the vision layer the vocabulary does not use as they are.
_COLOUR_ALIASES = {"purple": "magenta", "violet": "magenta", "pink": "magenta"}


def seen_objects_from_regions(
    regions: list[Region],
    frame_shape: tuple[int, ...],
    *,
    small_below: float = 0.01,
    big_above: float = 0.08,
) -> list[SeenObject]:
    """Turn vision :class:`~teachbot.types.Region` s into dialogue :class:`SeenObject` s.

    Parameters
    ----------
    regions : list of Region
        As returned by :func:`teachbot.vision.segment.extract_regions`.
    frame_shape : tuple
        ``(height, width, ...)`` of the frame the regions came from.
    small_below, big_above : float
        Area fractions under / over which an object is called "small" / "big".
    """
    if len(frame_shape) < 2 or frame_shape[0] <= 0 or frame_shape[1] <= 0:
        raise ValueError(f"frame_shape must be (height, width, ...) > 0, got {frame_shape!r}")
    height, width = int(frame_shape[0]), int(frame_shape[1])
    seen = []
    for index, region in enumerate(regions):
        cx, cy = region.centroid
        share = float(region.area) / float(width * height)
        shape = region.shape if region.shape in KNOWN_SHAPES else None
        colour = _COLOUR_ALIASES.get(region.colour, region.colour)
        if colour in ("unknown", "", None):
            colour = None
        seen.append(
            SeenObject(
                id=f"r{index}",
                colour=colour,
                shape=shape,
                position=(float(cx) / width, float(cy) / height),
                area=share,
                size="small" if share < small_below else "big" if share > big_above else None,
                features=(index,),
                kind=region.kind,
            )
        )
    return seen


class RegionPerception:
    """A :class:`PerceptionPort` over frames from any source, through the vision pipeline.

    Parameters
    ----------
    frame_source : callable
        Returns the current RGB uint8 frame ``(H, W, 3)``.
    min_area_fraction : float
        Smallest object as a share of the frame (see ``extract_regions``).
    static : bool
        True when the frame never changes (an image file): regions are
        computed once and cached.
    """

    def __init__(
        self,
        frame_source: Callable[[], np.ndarray],
        *,
        min_area_fraction: float = 0.0005,
        static: bool = False,
        frame_key: Callable[[], object] | None = None,
    ) -> None:
        self.frame_source = frame_source
        self.min_area_fraction = float(min_area_fraction)
        self.static = static
        self.frame_key = frame_key
        self._key: object = None
        self._cache: list[SeenObject] | None = None
        self.regions: list[Region] = []
        self.shape_error: str | None = None

    @classmethod
    def from_image(
        cls, path: str | Path, *, min_area_fraction: float = 0.0005, max_side: int = 640
    ) -> RegionPerception:
        """Perception of one still image file (RGB after reading)."""
        from teachbot.vision.image import read_image

        image = read_image(path, max_side=max_side)
        return cls(lambda: image, min_area_fraction=min_area_fraction, static=True)

    def visible_objects(self) -> list[SeenObject]:
        if self._cache is not None and (
            self.static or (self.frame_key is not None and self.frame_key() == self._key)
        ):
            return list(self._cache)
        if self.frame_key is not None:
            self._key = self.frame_key()
        from teachbot.vision.segment import extract_regions
        from teachbot.vision.shape import label_shapes

        frame = self.frame_source()
        regions = extract_regions(frame, min_area_fraction=self.min_area_fraction)
        try:
            label_shapes(regions)
            self.shape_error = None
        except (OSError, ValueError) as exc:
            # No trained shape model here: colours and positions still work.
            self.shape_error = str(exc)
        self.regions = regions
        objects = seen_objects_from_regions(regions, frame.shape)
        if self.static or self.frame_key is not None:
            self._cache = objects
        return list(objects)


class RgbdPerception(RegionPerception):
    """A :class:`PerceptionPort` over a robot's head camera with depth: every
    object standing on the floor or a table, black, white and grey included,
    each with its 3-D kind (:func:`teachbot.vision.rgbd.regions_from_rgbd`).
    Falls back to the colour extraction when no support plane is in view.
    Regions touching the bottom edge (the robot's own base) are left out.

    A robot with a lamp (``set_lamp``) is looked through
    :func:`teachbot.agent.skills.sensing.lit_frame`, as the skills look: the
    lamp goes on in a dark room (light sensor or a dark picture) and off when
    the room is bright again, so "describe the table" sees what a skill would.

    Parameters
    ----------
    robot : Robot
        Anything with ``frame("scene", depth=True)`` and a ``time``; with
        ``light()`` and ``set_lamp(on)`` too, its lamp is switched.
    min_area_fraction : float
        Smallest object as a share of the frame.
    sense : SenseParams, optional
        The lamp's thresholds (``dark_below``, ``bright_above``) of the skills.
    """

    def __init__(self, robot: Any, *, min_area_fraction: float = 0.0005,
                 sense: Any = None) -> None:
        super().__init__(lambda: robot.frame("scene", depth=False).rgb,
                         min_area_fraction=min_area_fraction, frame_key=self._frame_key)
        self.robot = robot
        self.sense = sense
        self.has_lamp = callable(getattr(robot, "set_lamp", None))

    def _frame_key(self) -> object:
        # the room's light is part of the key: a change of it switches the lamp
        light = getattr(self.robot, "light", None) if self.has_lamp else None
        return (self.robot.time, light() if callable(light) else None)

    def _look(self) -> Any:
        """The head camera's RGB-D frame, with the lamp switched as the skills do."""
        if not self.has_lamp:
            return self.robot.frame("scene", depth=True)
        from teachbot.agent.skills.sensing import lit_frame

        return lit_frame(self.robot, "scene", depth=True, params=self.sense)

    def visible_objects(self) -> list[SeenObject]:
        if self._cache is not None and self._frame_key() == self._key:
            return list(self._cache)
        from teachbot.vision.rgbd import regions_from_rgbd
        from teachbot.vision.segment import extract_regions

        frame = self._look()
        self._key = self._frame_key()  # after the look: switching the lamp lets time pass
        try:
            regions = regions_from_rgbd(frame.rgb, frame.depth, frame.intrinsics, frame.pose)
        except ValueError:  # no support plane in view
            regions = extract_regions(frame.rgb, min_area_fraction=self.min_area_fraction)
        h, w = frame.rgb.shape[:2]
        regions = [r for r in regions if r.area >= self.min_area_fraction * h * w
                   and r.bbox[1] + r.bbox[3] < h - 1]
        self.regions = regions
        self._cache = seen_objects_from_regions(regions, frame.rgb.shape)
        return list(self._cache)


def demo_scene() -> ScriptedScene:
    """Three objects on a table, for trying the dialogue without a camera."""
    return ScriptedScene.of(
        ("red", "circle", 0.2, 0.55),
        ("blue", "square", 0.5, 0.5),
        ("yellow", "triangle", 0.8, 0.6),
    )


def sim_perception(
    *, gl_backend: str | None = None, seed: int = 0, size: tuple[int, int] = (320, 240),
    min_area_fraction: float = 0.0005,
) -> tuple[RegionPerception, Any]:
    """Perception of the MuJoCo simulation's head camera with depth (a random
    everyday scene of ``seed``), :class:`RgbdPerception`.

    Returns the perception port and the :class:`teachbot.robot.sim.world.SimWorld`
    (close it when done).

    Raises
    ------
    ValueError
        If the simulator is not installed or cannot render here.
    """
    try:
        from teachbot.robot.sim.scenes import random_scene
        from teachbot.robot.sim.world import SimWorld
    except ImportError as exc:
        raise ValueError(f"simulation scene not available: {exc}") from exc
    try:
        world = SimWorld(random_scene(seed), scene_size=size, gl_backend=gl_backend)
    except Exception as exc:  # MuJoCo / OpenGL set-up failures come in many types
        raise ValueError(f"simulation scene could not start: {type(exc).__name__}: {exc}") from exc
    # One frame per simulated instant: a turn asks several times.
    return RgbdPerception(world, min_area_fraction=min_area_fraction), world
