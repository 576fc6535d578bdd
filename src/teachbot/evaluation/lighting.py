"""``teachbot evaluate lighting``: is HSV "not affected by light like RGB"?

Seed 000 (Fig. 20) claims the HSV colour table names colours more reliably
than its first method, the mean RGB of a region matched to a colour map,
because HSV is less affected by light. Here both name the same object pixels
while the brightness is scaled from 0.4x to 1.6x (values clipped at 255):

* fruit photos: the pixels of the extracted region that best matches each
  ground-truth box (IoU >= 0.5) at 1.0x; right answer apple red/green,
  banana yellow, orange orange;
* synthetic scenes: 40 seeded frames of shapes in the table's colours.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from teachbot.config import Settings
from teachbot.evaluation._data import data_path, read_boxed_images, scale_box
from teachbot.evaluation.detection import FRUIT_COLOURS
from teachbot.evaluation.progress import Progress, tracked
from teachbot.vision.colour import colour_labels, mean_rgb_colour, vote_colour
from teachbot.vision.image import read_image
from teachbot.vision.metrics import iou
from teachbot.vision.segment import extract_regions
from teachbot.vision.synthetic import synthetic_scene

SCALES = (0.4, 0.6, 0.8, 1.0, 1.2, 1.4, 1.6)

# evaluate_lighting measures and returns a LightingReport; teachbot.interfaces.evaluate.lighting
# parses the options and prints (issue 11 §1).


@dataclass(frozen=True)
class LightingParams:
    """What ``evaluate lighting`` measures on.

    Parameters
    ----------
    data : Path or None
        Data root holding ``fruit-detection-voc``; None: the settings' ``data_dir``.
    limit : int
        Use only the first ``limit`` photos; 0: all of them.
    synthetic : int
        Number of seeded synthetic frames (4 shapes each).
    """

    data: Path | None = None
    limit: int = 0
    synthetic: int = 40

    def __post_init__(self) -> None:
        for name in ("limit", "synthetic"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < 0:
                raise ValueError(f"{name} must be a whole number >= 0, got {value!r}")


@dataclass(frozen=True)
class LightingScore:
    """Share of one set's objects whose colour each method names right, by scale."""

    objects: int
    scales: list[float]
    hsv_table: list[float]
    mean_rgb: list[float]


@dataclass(frozen=True)
class LightingReport:
    """One :class:`LightingScore` per set (``fruit photos``, ``synthetic shapes``)."""

    sets: dict[str, LightingScore] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        """The ``--json`` object: set name -> objects, scales, hsv_table, mean_rgb."""
        return {name: asdict(score) for name, score in self.sets.items()}


def _samples_fruit(
    folder: Path, limit: int, progress: Progress | None = None
) -> list[tuple[np.ndarray, np.ndarray, set[str]]]:
    out = []
    images = read_boxed_images(folder)
    for item in tracked(images[:limit] if limit else images, "fruit", progress):
        img = read_image(item.path, max_side=600)
        scale = img.shape[1] / item.width
        regions = extract_regions(img, min_area_fraction=0.005)
        for label, box in item.boxes:
            gt = scale_box(box, scale)
            best = max(regions, key=lambda r, gt=gt: iou(r.bbox, gt), default=None)
            if best is not None and iou(best.bbox, gt) >= 0.5:
                out.append((best.roi.image, best.roi.mask, FRUIT_COLOURS[label]))
    return out


def _samples_synthetic(n: int = 40) -> list[tuple[np.ndarray, np.ndarray, set[str]]]:
    out = []
    for seed in range(n):
        img, objects = synthetic_scene(seed=seed, n_objects=4, width=320, height=240)
        for obj in objects:
            x, y, w, h = obj.bbox
            crop = img[y : y + h, x : x + w]
            # object pixels: those differing from the plain background
            mask = np.abs(crop.astype(int) - 62).max(axis=2) > 40
            out.append((crop, mask, {obj.colour}))
    return out


def score(samples: list[tuple[np.ndarray, np.ndarray, set[str]]]) -> dict[str, list[float]]:
    """Accuracy of each method at each brightness scale."""
    acc: dict[str, list[float]] = {"hsv_table": [], "mean_rgb": []}
    for s in SCALES:
        ok_hsv = ok_rgb = 0
        for crop, mask, right in samples:
            lit = np.clip(crop.astype(np.float32) * s, 0, 255).astype(np.uint8)
            if min(lit.shape[:2]) < 16:
                lit = np.pad(
                    lit, ((0, max(0, 16 - lit.shape[0])), (0, max(0, 16 - lit.shape[1])), (0, 0))
                )
                mask = np.pad(
                    mask, ((0, lit.shape[0] - mask.shape[0]), (0, lit.shape[1] - mask.shape[1]))
                )
            name, _ = vote_colour(colour_labels(lit), mask)
            ok_hsv += name in right
            ok_rgb += mean_rgb_colour(lit, mask) in right
        acc["hsv_table"].append(ok_hsv / max(1, len(samples)))
        acc["mean_rgb"].append(ok_rgb / max(1, len(samples)))
    return acc


def evaluate_lighting(params: LightingParams, settings: Settings, *,
                      progress: Progress | None = None) -> LightingReport:
    """Name the colours of fruit photos and synthetic shapes at every brightness scale.

    Parameters
    ----------
    params : LightingParams
        Data root, photo limit and number of synthetic frames.
    settings : Settings
        Gives ``data_dir`` when ``params.data`` is None.
    progress : callable, optional
        ``progress(stage, done, total)`` for the stage ``"fruit"`` (photos read).

    Returns
    -------
    LightingReport

    Raises
    ------
    ValueError
        The fruit data set or its ``labels.csv`` is missing.
    """
    root = Path(params.data or settings.data_dir)
    sets = {
        "fruit photos": _samples_fruit(data_path(root, "fruit-detection-voc"), params.limit,
                                       progress),
        "synthetic shapes": _samples_synthetic(params.synthetic),
    }
    return LightingReport({
        name: LightingScore(objects=len(s), scales=list(SCALES), **score(s))
        for name, s in sets.items()
    })
