"""Seeded synthetic scenes of coloured shapes with ground truth, for tests,
benchmarks and the demo (no external data needed)."""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from teachbot.types import BBox

#: Saturated RGB colours of the colour table, as drawn in synthetic scenes.
SCENE_COLOURS: dict[str, tuple[int, int, int]] = {
    "red": (220, 30, 30),
    "orange": (240, 130, 20),
    "yellow": (235, 220, 30),
    "green": (40, 180, 50),
    "cyan": (30, 200, 210),
    "blue": (30, 60, 220),
    "magenta": (200, 40, 200),
}
SCENE_SHAPES = ("circle", "square", "rectangle", "triangle")


@dataclass(frozen=True)
class SceneObject:
    colour: str
    shape: str
    bbox: BBox


def _draw(
    img: np.ndarray,
    shape: str,
    cx: int,
    cy: int,
    size: int,
    angle: float,
    rgb: tuple[int, int, int],
    rng: np.random.Generator,
) -> None:
    if shape == "circle":
        cv2.circle(img, (cx, cy), size // 2, rgb, -1, cv2.LINE_AA)
        return
    if shape == "triangle":
        r = size / np.sqrt(3)
        angles = angle + np.array([90.0, 210.0, 330.0])
        rad = np.radians(angles)
        pts = np.stack([cx + r * np.cos(rad), cy - r * np.sin(rad)], 1)
    else:
        w = size
        h = size if shape == "square" else int(size * rng.uniform(0.45, 0.6))
        box = cv2.boxPoints(((float(cx), float(cy)), (float(w), float(h)), float(angle)))
        pts = box
    cv2.fillPoly(img, [np.round(pts).astype(np.int32)], rgb, cv2.LINE_AA)


def synthetic_scene(
    *,
    seed: int = 0,
    n_objects: int = 4,
    width: int = 640,
    height: int = 480,
    background: tuple[int, int, int] = (60, 60, 64),
    noise_sigma: float = 4.0,
) -> tuple[np.ndarray, list[SceneObject]]:
    """A frame with ``n_objects`` non-overlapping coloured shapes and their boxes.

    Returns
    -------
    rgb : uint8 ``(height, width, 3)``
    objects : list of SceneObject, ground truth (box from the drawn pixels)
    """
    if n_objects < 0:
        raise ValueError(f"n_objects must be >= 0, got {n_objects}")
    rng = np.random.default_rng(seed)
    img = np.empty((height, width, 3), np.uint8)
    img[:] = background
    objects: list[SceneObject] = []
    taken = np.zeros((height, width), bool)
    colours = list(SCENE_COLOURS)
    smin = max(12, min(width, height) // 10)
    smax = max(smin + 1, min(width, height) // 4)
    for _ in range(n_objects):
        for _attempt in range(100):
            size = int(rng.integers(smin, smax))
            m = size
            cx = int(rng.integers(m, max(m + 1, width - m)))
            cy = int(rng.integers(m, max(m + 1, height - m)))
            if not taken[max(0, cy - m) : cy + m, max(0, cx - m) : cx + m].any():
                break
        else:
            break
        colour = colours[int(rng.integers(len(colours)))]
        shape = SCENE_SHAPES[int(rng.integers(len(SCENE_SHAPES)))]
        layer = np.zeros((height, width), np.uint8)
        _draw(layer, shape, cx, cy, size, float(rng.uniform(0, 90)), 255, rng)
        ys, xs = np.nonzero(layer > 127)
        img[layer > 127] = SCENE_COLOURS[colour]
        taken[max(0, cy - m) : cy + m, max(0, cx - m) : cx + m] = True
        objects.append(
            SceneObject(
                colour,
                shape,
                (
                    int(xs.min()),
                    int(ys.min()),
                    int(xs.max() - xs.min() + 1),
                    int(ys.max() - ys.min() + 1),
                ),
            )
        )
    if noise_sigma > 0:
        noise = rng.normal(0.0, noise_sigma, img.shape)
        img = np.clip(img.astype(np.float32) + noise, 0, 255).astype(np.uint8)
    return img, objects
