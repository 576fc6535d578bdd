"""Scenes for the simulator: gripper-sized objects on the floor in front of the
robot, built from a seed, and the MJCF that holds them.

Shapes (``kind``): ``cube``, ``box``, ``cylinder``, ``disc``, ``prism`` (a
triangular prism standing on its triangle), ``sphere``, and everyday-like
objects ``can``, ``mug``, ``ball`` and ``banana``. Colours are the colour
table's names (red, green, blue, yellow, cyan, magenta, orange, black, white);
in a random scene each object has its own colour, so "the red one" is never
ambiguous.

Placement points (where a carried object can be put down) are part of the
robot's world model: ``table`` (a low table to the robot's left), ``tray`` (a
floor pad to its right) and ``user`` (a floor pad behind it).

The scene description (:class:`Scene`) is ground truth and is for building the
world and for evaluation; the robot's own logic never reads it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from importlib import resources

import numpy as np

#: Linear RGB of each colour-table colour as the simulator paints it.
COLOUR_RGBA: dict[str, tuple[float, float, float, float]] = {
    "red": (0.85, 0.08, 0.08, 1.0),
    "green": (0.1, 0.7, 0.15, 1.0),
    "blue": (0.1, 0.2, 0.9, 1.0),
    "yellow": (0.92, 0.85, 0.08, 1.0),
    "cyan": (0.08, 0.8, 0.85, 1.0),
    "magenta": (0.8, 0.08, 0.75, 1.0),
    "orange": (0.95, 0.38, 0.03, 1.0),
    "black": (0.04, 0.04, 0.04, 1.0),
    "white": (0.97, 0.97, 0.97, 1.0),
}

PRIMITIVE_KINDS: tuple[str, ...] = ("cube", "box", "cylinder", "disc", "prism", "sphere")
EVERYDAY_KINDS: tuple[str, ...] = ("can", "mug", "ball", "banana")
KINDS: tuple[str, ...] = PRIMITIVE_KINDS + EVERYDAY_KINDS

#: Placement points: name -> (x, y, surface z) in the world frame (see robot.xml).
PLACES: dict[str, tuple[float, float, float]] = {
    "table": (-0.10, 0.80, 0.10),
    "tray": (-0.10, -0.80, 0.0),
    "user": (-0.70, 0.0, 0.0),
}


@dataclass(frozen=True)
class SceneObject:
    """One object of a scene (ground truth).

    Attributes
    ----------
    name : str
        Unique body name, e.g. ``"red_cube"``.
    kind : str
        One of :data:`KINDS`.
    colour : str
        One of :data:`COLOUR_RGBA`.
    size : tuple of float
        Kind-specific dimensions in metres: box/cube ``(x, y, z)`` full sizes;
        cylinder/disc/can/mug ``(diameter, height)``; sphere/ball ``(diameter,)``;
        prism ``(side, height)``; banana ``(diameter, length)``.
    position : (x, y)
        Where it rests on the floor, world frame.
    yaw : float
        Rotation about the vertical, radians.
    """

    name: str
    kind: str
    colour: str
    size: tuple[float, ...]
    position: tuple[float, float]
    yaw: float = 0.0

    @property
    def height(self) -> float:
        """Height of the resting object."""
        if self.kind in ("cube", "box"):
            return self.size[2]
        if self.kind in ("sphere", "ball", "banana"):
            return self.size[0]
        return self.size[1]

    @property
    def grip_width(self) -> float:
        """Narrowest horizontal width (what a well-turned gripper closes on)."""
        if self.kind in ("cube", "box"):
            return min(self.size[0], self.size[1])
        if self.kind == "prism":
            return self.size[0] * math.sqrt(3) / 2
        return self.size[0]


@dataclass
class Scene:
    """A whole scene: objects plus the robot's start pose.

    Attributes
    ----------
    objects : list of SceneObject
    seed : int or None
        The seed it was drawn from, if any.
    robot_pose : (x, y, yaw)
        Start pose of the robot base.
    """

    objects: list[SceneObject] = field(default_factory=list)
    seed: int | None = None
    robot_pose: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def get(self, name: str) -> SceneObject:
        for obj in self.objects:
            if obj.name == name:
                return obj
        names = ", ".join(o.name for o in self.objects)
        raise ValueError(f"no object {name!r} in the scene; it has: {names}")

    def find(self, *, colour: str | None = None, kind: str | None = None) -> list[SceneObject]:
        """Objects matching a colour and/or kind (ground truth, for evaluation)."""
        return [
            o
            for o in self.objects
            if (colour is None or o.colour == colour) and (kind is None or o.kind == kind)
        ]


def _draw_size(kind: str, rng: np.random.Generator) -> tuple[float, ...]:
    u = rng.uniform
    if kind == "cube":
        s = u(0.035, 0.05)
        return (s, s, s)
    if kind == "box":
        return (u(0.03, 0.045), u(0.055, 0.075), u(0.03, 0.05))
    if kind == "cylinder":
        return (u(0.035, 0.05), u(0.05, 0.075))
    if kind == "disc":
        return (u(0.05, 0.07), u(0.02, 0.025))
    if kind == "prism":
        return (u(0.045, 0.06), u(0.03, 0.045))
    if kind == "sphere":
        return (u(0.04, 0.055),)
    if kind == "can":
        return (0.052, 0.09)
    if kind == "mug":
        return (0.055, 0.07)
    if kind == "ball":
        return (0.06,)
    if kind == "banana":
        return (0.032, 0.11)
    raise ValueError(f"unknown object kind {kind!r}; known: {', '.join(KINDS)}")


def make_object(
    kind: str,
    colour: str,
    position: tuple[float, float],
    *,
    yaw: float = 0.0,
    size: tuple[float, ...] | None = None,
    name: str | None = None,
    rng: np.random.Generator | None = None,
) -> SceneObject:
    """One object with a drawn (or given) size; validates kind and colour."""
    if kind not in KINDS:
        raise ValueError(f"unknown object kind {kind!r}; known: {', '.join(KINDS)}")
    if colour not in COLOUR_RGBA:
        raise ValueError(f"unknown colour {colour!r}; known: {', '.join(COLOUR_RGBA)}")
    if size is None:
        size = _draw_size(kind, rng or np.random.default_rng(0))
    return SceneObject(
        name=name or f"{colour}_{kind}",
        kind=kind,
        colour=colour,
        size=tuple(float(s) for s in size),
        position=(float(position[0]), float(position[1])),
        yaw=float(yaw),
    )


def random_scene(
    seed: int,
    *,
    n_objects: int | None = None,
    everyday: bool = True,
    area: tuple[float, float, float, float] = (0.38, 0.95, -0.35, 0.35),
    min_spacing: float = 0.13,
    layout: str = "front",
) -> Scene:
    """A reproducible random scene.

    Parameters
    ----------
    seed : int
        Seed of the random draw; the same seed gives the same scene.
    n_objects : int, optional
        How many objects (default: 3-5 drawn from the seed). At most 9 (one per colour).
    everyday : bool
        Whether everyday-like objects may appear besides the primitive shapes.
    area : (x_min, x_max, y_min, y_max)
        Floor area in front of the robot where objects are placed.
    min_spacing : float
        Minimum centre-to-centre distance, so the gripper fits between objects.
    layout : {"front", "around"}
        ``"front"``: objects in ``area``, in the head camera's view at the
        start. ``"around"``: objects anywhere 0.45-1.1 m around the robot
        (kept 0.3 m clear of the placement points), so the robot must often
        search by turning and drive past other objects.
    """
    if layout not in ("front", "around"):
        raise ValueError(f"layout must be 'front' or 'around', got {layout!r}")
    rng = np.random.default_rng(seed)
    if n_objects is None:
        n_objects = int(rng.integers(3, 6))
    if not 1 <= n_objects <= len(COLOUR_RGBA):
        raise ValueError(f"n_objects must be in 1..{len(COLOUR_RGBA)}, got {n_objects}")
    colours = list(rng.permutation(list(COLOUR_RGBA)))[:n_objects]
    kinds_pool = list(KINDS if everyday else PRIMITIVE_KINDS)
    objects: list[SceneObject] = []
    placed: list[tuple[float, float]] = []
    for colour in colours:
        # Primitive shapes twice as likely as everyday ones.
        weights = np.array([2.0 if k in PRIMITIVE_KINDS else 1.0 for k in kinds_pool])
        kind = str(rng.choice(kinds_pool, p=weights / weights.sum()))
        for _ in range(500):
            if layout == "front":
                xy = (rng.uniform(area[0], area[1]), rng.uniform(area[2], area[3]))
            else:
                r, a = rng.uniform(0.45, 1.1), rng.uniform(-math.pi, math.pi)
                xy = (r * math.cos(a), r * math.sin(a))
                if any(math.dist(xy, p[:2]) < 0.3 for p in PLACES.values()):
                    continue
            if all(math.dist(xy, p) >= min_spacing for p in placed):
                break
        else:
            raise ValueError(f"could not place {n_objects} objects {min_spacing} m apart in {area}")
        placed.append(xy)
        yaw = float(rng.uniform(-math.pi, math.pi))
        objects.append(make_object(kind, str(colour), xy, yaw=yaw, rng=rng))
    return Scene(objects=objects, seed=seed)


# ---------------------------------------------------------------------------
# MJCF


def _f(values) -> str:
    return " ".join(f"{v:.5g}" for v in values)


def _prism_vertices(side: float, height: float) -> list[float]:
    r = side / math.sqrt(3)  # circumradius of the equilateral triangle
    verts = []
    for z in (-height / 2, height / 2):
        for k in range(3):
            a = 2 * math.pi * k / 3
            verts += [r * math.cos(a), r * math.sin(a), z]
    return verts


def object_mjcf(obj: SceneObject) -> tuple[str, str]:
    """``(asset_xml, body_xml)`` of one object as a free body resting on the floor."""
    rgba = _f(COLOUR_RGBA[obj.colour])
    h = obj.height
    quat = (math.cos(obj.yaw / 2), 0.0, 0.0, math.sin(obj.yaw / 2))
    pos = (obj.position[0], obj.position[1], h / 2)
    asset = ""
    g = f'class="object" rgba="{rgba}"'
    k, s = obj.kind, obj.size
    if k in ("cube", "box"):
        geoms = f'<geom name="{obj.name}" type="box" size="{_f(np.array(s) / 2)}" {g}/>'
    elif k in ("cylinder", "disc", "can"):
        geoms = f'<geom name="{obj.name}" type="cylinder" size="{_f((s[0] / 2, s[1] / 2))}" {g}/>'
    elif k == "mug":
        r, hh = s[0] / 2, s[1] / 2
        geoms = (
            f'<geom name="{obj.name}" type="cylinder" size="{_f((r, hh))}" {g}/>'
            f'<geom name="{obj.name}_handle" type="box" pos="{_f((r + 0.008, 0, 0))}" '
            f'size="{_f((0.008, 0.005, hh * 0.6))}" {g}/>'
        )
    elif k in ("sphere", "ball"):
        geoms = f'<geom name="{obj.name}" type="sphere" size="{s[0] / 2:.5g}" {g}/>'
    elif k == "prism":
        asset = f'<mesh name="{obj.name}_mesh" vertex="{_f(_prism_vertices(s[0], s[1]))}"/>'
        geoms = f'<geom name="{obj.name}" type="mesh" mesh="{obj.name}_mesh" {g}/>'
    elif k == "banana":
        r, length = s[0] / 2, s[1]
        half = length / 2 - r
        geoms = (
            f'<geom name="{obj.name}" type="capsule" fromto="{_f((-half, 0, 0, half, 0, 0))}" '
            f'size="{r:.5g}" {g}/>'
        )
    else:  # pragma: no cover - make_object validates kinds
        raise ValueError(f"unknown object kind {k!r}")
    body = (
        f'<body name="{obj.name}" pos="{_f(pos)}" quat="{_f(quat)}">'
        f'<freejoint name="{obj.name}_free"/>{geoms}</body>'
    )
    return asset, body


def robot_template() -> str:
    """The robot MJCF with ``{OBJECT_ASSETS}`` / ``{OBJECT_BODIES}`` markers."""
    return resources.files("teachbot.robot.sim").joinpath("assets/robot.xml").read_text("utf-8")


def scene_mjcf(scene: Scene) -> str:
    """The whole world's MJCF: the robot, the room and the scene's objects."""
    names = [o.name for o in scene.objects]
    if len(set(names)) != len(names):
        raise ValueError(f"object names must be unique, got {names}")
    assets, bodies = [], []
    for obj in scene.objects:
        a, b = object_mjcf(obj)
        assets.append(a)
        bodies.append(b)
    xml = robot_template()
    return xml.replace("{OBJECT_ASSETS}", "\n".join(assets)).replace(
        "{OBJECT_BODIES}", "\n".join(bodies)
    )
