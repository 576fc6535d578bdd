"""Ground-truth judges of the demo story (:mod:`teachbot.agent.story`).

The story's scripted person and its referee may look at the simulator's
ground truth (which object is where, which pixels belong to which object);
the robot never does. Every function here reads
:class:`teachbot.robot.sim.world.GroundTruth` (or the world's scene) and
returns plain values, so each step of the story is judged by what really
happened, not by what the robot believes.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

#: Horizontal image bands of the dialogue's "on the left / in the middle / on the right".
LEFT_BELOW, RIGHT_ABOVE = 0.4, 0.6


@dataclass(frozen=True)
class Seen:
    """One object the robot reported, matched to ground truth.

    Attributes
    ----------
    seen_id : str
        The perception port's id of the object.
    truth : str or None
        Name of the scene object under it, None when nothing real is there.
    colour, kind : str or None
        What the robot said.
    true_colour, true_kind : str or None
        What it really is.
    """

    seen_id: str
    truth: str | None
    colour: str | None
    kind: str | None
    true_colour: str | None
    true_kind: str | None

    @property
    def colour_ok(self) -> bool:
        return self.truth is not None and self.colour == self.true_colour

    @property
    def kind_ok(self) -> bool | None:
        """None when the robot did not name a 3-D kind."""
        if self.kind is None:
            return None
        return self.truth is not None and self.kind == self.true_kind


def visible_objects(world: Any, camera: str = "scene", *, min_pixels: int = 40
                    ) -> dict[str, np.ndarray]:
    """Masks of the objects with at least ``min_pixels`` visible in ``camera`` now."""
    masks = world.truth.segmentation(camera)
    return {name: mask for name, mask in masks.items() if int(mask.sum()) >= min_pixels}


def object_at(masks: Mapping[str, np.ndarray], u: float, v: float, *, radius: int = 6
              ) -> str | None:
    """The object whose mask holds the normalised image point ``(u, v)``.

    A point within ``radius`` pixels of a mask counts (a region's centroid
    may fall just outside a thin or hollow object's own pixels); the nearest
    mask wins.
    """
    if not masks:
        return None
    height, width = next(iter(masks.values())).shape
    x = min(max(round(u * width), 0), width - 1)
    y = min(max(round(v * height), 0), height - 1)
    best, best_d = None, float(radius) + 1e-9
    for name, mask in masks.items():
        if mask[y, x]:
            return name
        y0, y1 = max(0, y - radius), min(height, y + radius + 1)
        x0, x1 = max(0, x - radius), min(width, x + radius + 1)
        ys, xs = np.nonzero(mask[y0:y1, x0:x1])
        if ys.size:
            d = float(np.min(np.hypot(ys + y0 - y, xs + x0 - x)))
            if d <= best_d:
                best, best_d = name, d
    return best


def match_seen(world: Any, seen: Iterable[Any], masks: Mapping[str, np.ndarray] | None = None
               ) -> list[Seen]:
    """Match the robot's seen objects (``id``, ``colour``, ``position``, ``kind``) to truth."""
    if masks is None:
        masks = world.truth.segmentation("scene")
    out = []
    for obj in seen:
        name = object_at(masks, *obj.position)
        true = world.scene.get(name) if name is not None else None
        out.append(Seen(str(obj.id), name, obj.colour, getattr(obj, "kind", None),
                        true.colour if true else None, true.kind if true else None))
    return out


def judge_description(world: Any, seen: Iterable[Any], *, min_pixels: int = 40) -> dict:
    """Did the robot see every visible object, each once and in its colour?

    Returns a dict with ``ok``, ``cause`` and the lists behind the verdict
    (``missed``, ``extra``, ``wrong_colour``, ``wrong_kind``, ``kinds_named``).
    """
    masks = world.truth.segmentation("scene")
    visible = {n for n, m in masks.items() if int(m.sum()) >= min_pixels}
    matched = match_seen(world, seen, masks)
    names = [m.truth for m in matched if m.truth is not None]
    extra = [m.seen_id for m in matched if m.truth is None]
    twice = sorted({n for n in names if names.count(n) > 1})
    missed = sorted(visible - set(names))
    wrong_colour = [m.truth for m in matched if m.truth is not None and not m.colour_ok]
    wrong_kind = [m.truth for m in matched if m.kind_ok is False]
    causes = [f"{c} {', '.join(map(str, bad))}" for c, bad in (
        ("missed", missed), ("saw objects that are not there:", extra),
        ("counted twice", twice), ("wrong colour of", wrong_colour),
        ("wrong kind of", wrong_kind)) if bad]
    return {
        "ok": not causes,
        "cause": ", ".join(causes) or None,
        "visible": sorted(visible),
        "seen": [{"id": m.seen_id, "truth": m.truth, "colour": m.colour, "kind": m.kind}
                 for m in matched],
        "missed": missed,
        "extra": extra,
        "counted_twice": twice,
        "wrong_colour": wrong_colour,
        "wrong_kind": wrong_kind,
        "kinds_named": sum(m.kind is not None for m in matched),
    }


def image_band(mask: np.ndarray) -> tuple[str, float]:
    """``("left" | "centre" | "right", x)``: where a mask's centroid is across the image."""
    _ys, xs = np.nonzero(mask)
    x = float(xs.mean() + 0.5) / mask.shape[1]
    band = "left" if x < LEFT_BELOW else "right" if x > RIGHT_ABOVE else "centre"
    return band, x


def acceptable_bands(x: float, *, margin: float = 0.03) -> set[str]:
    """The bands a position ``x`` may honestly be called (both, near a border)."""
    bands = set()
    if x < LEFT_BELOW + margin:
        bands.add("left")
    if LEFT_BELOW - margin <= x <= RIGHT_ABOVE + margin:
        bands.add("centre")
    if x > RIGHT_ABOVE - margin:
        bands.add("right")
    return bands


def positions(world: Any) -> dict[str, list[float]]:
    """Every object's true ``[x, y, z]`` (metres, world frame), rounded to mm."""
    return {n: [round(float(v), 3) for v in p] for n, p in world.truth.object_positions().items()}


def displaced(before: Mapping[str, list[float]], after: Mapping[str, list[float]], *,
              skip: Iterable[str] = (), tolerance: float = 0.02) -> dict[str, float]:
    """Objects (other than ``skip``) that moved more than ``tolerance`` m on the floor."""
    skip = set(skip)
    out = {}
    for name, p in before.items():
        if name in skip or name not in after:
            continue
        d = math.hypot(after[name][0] - p[0], after[name][1] - p[1])
        if d > tolerance:
            out[name] = round(d, 3)
    return out


def map_snapshot(world: Any) -> dict:
    """What the table map draws: objects (name, kind, colour, x, y), places, robot pose."""
    from teachbot.robot.sim.scenes import PLACES

    pos = world.truth.object_positions()
    objects = [{"name": o.name, "kind": o.kind, "colour": o.colour,
                "x": round(float(pos[o.name][0]), 3), "y": round(float(pos[o.name][1]), 3)}
               for o in world.scene.objects]
    x, y, yaw = world.base_pose()
    return {"objects": objects,
            "places": {k: [float(v[0]), float(v[1])] for k, v in PLACES.items()},
            "robot": [round(x, 3), round(y, 3), round(yaw, 4)]}


class InViewMonitor:
    """A world listener that samples whether an object is in a camera's view.

    Sampling renders a segmentation image, so it runs every ``period``
    simulated seconds only, and only while :attr:`on` is True.
    """

    def __init__(self, name: str, *, camera: str = "arm", period: float = 0.2,
                 min_pixels: int = 12) -> None:
        self.name, self.camera, self.period = name, camera, float(period)
        self.min_pixels = int(min_pixels)
        self.on = False
        self.samples: list[tuple[float, bool]] = []
        self._next = -1.0

    def __call__(self, world: Any) -> None:
        if not self.on or world.time + 1e-9 < self._next:
            return
        self._next = world.time + self.period
        mask = world.truth.segmentation(self.camera)[self.name]
        self.samples.append((world.time, int(mask.sum()) >= self.min_pixels))

    def longest_run(self) -> float:
        """Longest stretch of consecutive in-view samples, simulated seconds."""
        best, start = 0.0, None
        for t, seen in self.samples:
            if seen and start is None:
                start = t
            if not seen:
                start = None
            if start is not None:
                best = max(best, t - start)
        return round(best, 3)

    def first_seen(self) -> float | None:
        return next((t for t, seen in self.samples if seen), None)


class Slider:
    """The scripted person slides an object sideways (``velocity`` m/s, world
    x/y) while :attr:`on` and ``gate()`` (if given) holds, e.g. once the robot
    has the object in its arm camera, for at most ``max_distance`` metres."""

    def __init__(self, world: Any, name: str, velocity: tuple[float, float],
                 gate: Any = None, max_distance: float = math.inf) -> None:
        mj = world._mj  # the simulator's own handle: the person's hand, not the robot
        joint = mj.mj_name2id(world.model, mj.mjtObj.mjOBJ_JOINT, f"{name}_free")
        if joint < 0:
            raise ValueError(f"no free joint for object {name!r}")
        self.qadr = int(world.model.jnt_qposadr[joint])
        self.dadr = int(world.model.jnt_dofadr[joint])
        self.velocity = np.asarray(velocity, dtype=float)
        self.name = name
        self.gate = gate
        self.max_distance = float(max_distance)
        self.on = False
        self.moved = 0.0

    def __call__(self, world: Any) -> None:
        if self.on and self.moved < self.max_distance and (self.gate is None or self.gate()):
            shift = self.velocity * world.control_dt
            if hasattr(world.truth, "move_object"):
                world.truth.move_object(self.name, shift=shift)
            else:
                world.data.qpos[self.qadr:self.qadr + 2] += shift
                world.data.qvel[self.dadr:self.dadr + 6] = 0.0
            self.moved += float(np.linalg.norm(self.velocity)) * world.control_dt
