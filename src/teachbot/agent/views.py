"""Camera snapshots with what perception found drawn over them.

:meth:`teachbot.agent.controller.Controller.view` returns a :class:`CameraView`:
the RGB frame of the head or arm camera, the objects found in it (box, colour,
shape, kind, the learned label, whether it is the object under discussion),
and :meth:`CameraView.drawn` paints boxes and labels on a copy of the frame.

The imagined scene has no camera: :func:`imagined_frame` draws its scripted
objects on a table, shifted as the imagined base turns and drives
(:class:`ImaginedBody`, which an interface moves when a person drives the
imagined robot), so a page shows what an imagined motion would change.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from teachbot.dialogue.ports import SeenObject
from teachbot.types import Region

#: The cameras a view can be asked of.
CAMERAS = ("head", "arm")
#: Imagined arm joints of the demo scene (named as the simulator's arm).
IMAGINED_JOINTS = ("yaw", "shoulder", "elbow", "wrist", "roll")
#: Size of an imagined camera frame (width, height).
IMAGINED_SIZE = (320, 240)
_RGB = {"red": (220, 40, 40), "green": (40, 170, 60), "blue": (40, 70, 220),
        "yellow": (235, 210, 40), "orange": (240, 140, 30), "magenta": (200, 50, 200),
        "white": (245, 245, 245), "black": (20, 20, 20), "grey": (128, 128, 128),
        "cyan": (40, 200, 210), "brown": (120, 70, 30)}
_REFERENT = (255, 60, 60)
_OTHER = (255, 255, 255)


@dataclass
class ImaginedBody:
    """The imagined robot's base pose and arm (nothing moves for real)."""

    x: float = 0.0
    y: float = 0.0
    yaw: float = 0.0
    joints: dict[str, float] = field(default_factory=lambda: dict.fromkeys(IMAGINED_JOINTS, 0.0))
    gripper_closed: bool = False

    def advance(self, linear: float, angular: float, dt: float) -> None:
        """Integrate a base velocity (m/s, rad/s) over ``dt`` seconds."""
        self.yaw += angular * dt
        self.x += linear * math.cos(self.yaw) * dt
        self.y += linear * math.sin(self.yaw) * dt


@dataclass(frozen=True)
class ViewObject:
    """One object in a camera view; ``box`` is ``(x, y, w, h)`` in [0, 1] of the frame."""

    id: str
    colour: str | None
    shape: str | None
    kind: str | None
    label: str | None
    box: tuple[float, float, float, float]
    referent: bool = False

    def to_dict(self) -> dict[str, Any]:
        return {"id": self.id, "colour": self.colour, "shape": self.shape, "kind": self.kind,
                "label": self.label, "box": [round(float(v), 4) for v in self.box],
                "referent": self.referent}


@dataclass(frozen=True)
class CameraView:
    """A snapshot of one camera and what perception found in it."""

    camera: str
    image: np.ndarray
    objects: tuple[ViewObject, ...]
    imagined: bool

    @property
    def width(self) -> int:
        return int(self.image.shape[1])

    @property
    def height(self) -> int:
        return int(self.image.shape[0])

    def to_dict(self) -> dict[str, Any]:
        """Everything but the pixels, as JSON data."""
        return {"camera": self.camera, "width": self.width, "height": self.height,
                "objects": [o.to_dict() for o in self.objects], "imagined": self.imagined}

    def drawn(self) -> np.ndarray:
        """A copy of the frame with each object's box and name; the referent in red."""
        return draw_objects(self.image, self.objects)


def _name(obj: ViewObject) -> str:
    return obj.label or " ".join(w for w in (obj.colour, obj.kind or obj.shape) if w) or obj.id


def draw_objects(image: np.ndarray, objects: Sequence[ViewObject]) -> np.ndarray:
    """``image`` (RGB) with the boxes and names of ``objects`` drawn on a copy."""
    import cv2  # lazily: importing the agent stays light

    out = np.ascontiguousarray(image).copy()
    h, w = out.shape[:2]
    for obj in objects:
        x, y, bw, bh = obj.box
        colour = _REFERENT if obj.referent else _OTHER
        p0 = (round(x * w), round(y * h))
        p1 = (round((x + bw) * w), round((y + bh) * h))
        cv2.rectangle(out, p0, p1, colour, 2 if obj.referent else 1)
        text_at = (max(0, p0[0]), max(10, p0[1] - 3))
        cv2.putText(out, _name(obj), text_at, cv2.FONT_HERSHEY_SIMPLEX, 0.35, colour, 1,
                    cv2.LINE_AA)
    return out


def view_objects(
    seen: Sequence[SeenObject],
    regions: Sequence[Region] | None,
    frame_shape: tuple[int, ...],
    *,
    recognise: Callable[[SeenObject], Any] | None = None,
    referent: str | None = None,
) -> tuple[ViewObject, ...]:
    """The seen objects as :class:`ViewObject` s.

    A seen object whose ``features[0]`` indexes ``regions`` takes that
    region's box; otherwise a square of its area round its position.
    ``recognise`` (an appearance port's) gives the learned label.
    """
    h, w = int(frame_shape[0]), int(frame_shape[1])
    out = []
    for obj in seen:
        index = obj.features[0] if obj.features else None
        if regions is not None and isinstance(index, int) and 0 <= index < len(regions):
            bx, by, bw, bh = regions[index].bbox
            box = (bx / w, by / h, bw / w, bh / h)
        else:
            side = math.sqrt(max(obj.area, 1e-6))
            box = (obj.position[0] - side / 2, obj.position[1] - side / 2, side, side)
        label = None
        if recognise is not None:
            known = recognise(obj)
            label = known[0] if known else None
        out.append(ViewObject(obj.id, obj.colour, obj.shape, obj.kind, label,
                              tuple(float(v) for v in box),  # type: ignore[arg-type]
                              referent=referent is not None and obj.id == referent))
    return tuple(out)


def imagined_objects(objects: Sequence[SeenObject], body: ImaginedBody) -> list[SeenObject]:
    """The scripted objects where the imagined head camera sees them from ``body``'s pose."""
    shift = -body.yaw * 0.4 - body.y * 0.5
    scale = 1.0 / max(0.4, 1.0 - body.x)
    out = []
    for obj in objects:
        px, py = obj.position
        nx = 0.5 + (px - 0.5) * scale + shift
        if 0.0 <= nx <= 1.0:
            out.append(replace(obj, position=(nx, py), area=obj.area * scale * scale))
    return out


def imagined_frame(objects: Sequence[SeenObject], body: ImaginedBody, camera: str
                   ) -> np.ndarray:
    """A drawn frame of the imagined scene: wall, table and the objects in view
    (the arm camera sees the first one only)."""
    import cv2

    w, h = IMAGINED_SIZE
    img = np.zeros((h, w, 3), np.uint8)
    img[: h // 3] = (200, 215, 230)  # wall
    img[h // 3:] = (150, 120, 90)  # table
    horizon = int(h // 3 + (body.joints.get("shoulder", 0.0) * 30 if camera == "arm" else 0))
    cv2.line(img, (0, horizon), (w, horizon), (90, 70, 50), 2)
    for obj in objects if camera == "head" else list(objects)[:1]:
        colour = _RGB.get(obj.colour or "", (128, 128, 128))
        cx, cy = int(obj.position[0] * w), int(obj.position[1] * h)
        r = max(4, int(math.sqrt(obj.area * w * h) / 2))
        if obj.shape in ("square", "rectangle"):
            cv2.rectangle(img, (cx - r, cy - r), (cx + r, cy + r), colour, -1)
        elif obj.shape == "triangle":
            pts = np.array([[cx, cy - r], [cx - r, cy + r], [cx + r, cy + r]], np.int32)
            cv2.fillPoly(img, [pts], colour)
        else:
            cv2.circle(img, (cx, cy), r, colour, -1)
    return img


def check_camera(camera: str) -> None:
    """Raise ValueError unless ``camera`` is one of :data:`CAMERAS`."""
    if camera not in CAMERAS:
        raise ValueError(f"camera must be one of {', '.join(CAMERAS)}; got {camera!r}")


__all__ = [
    "CAMERAS",
    "IMAGINED_JOINTS",
    "IMAGINED_SIZE",
    "CameraView",
    "ImaginedBody",
    "ViewObject",
    "check_camera",
    "draw_objects",
    "imagined_frame",
    "imagined_objects",
    "view_objects",
]
