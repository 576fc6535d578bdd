"""Labelled shape images: reading a ``labels.csv`` folder and building the
training set (synthetic shapes, synthetic strokes and the training part of a
folder). Used by ``teachbot shapes train`` and ``evaluate shapes``."""

from __future__ import annotations

import csv
import sys
from pathlib import Path

import cv2
import numpy as np
from tqdm import tqdm

from teachbot.vision.shape import image_to_mask
from teachbot.vision.shape_data import (
    TRAINING_RANGES,
    is_held_out,
    synthetic_drawings,
    synthetic_shapes,
)


def read_labelled_dir(
    directory: str | Path, *, part: str = "all", progress: bool = True
) -> tuple[list[np.ndarray], list[str], list[str]]:
    """Masks, labels and file names of ``directory/labels.csv`` (``file,label``).

    ``part`` is ``"all"``, ``"train"`` or ``"test"`` (see :func:`is_held_out`).
    Images may be silhouettes or outlines, dark on light or light on dark.
    """
    directory = Path(directory)
    table = directory / "labels.csv"
    if not table.is_file():
        raise ValueError(f"{table} not found; a data directory needs labels.csv with file,label")
    if part not in ("all", "train", "test"):
        raise ValueError(f"part must be 'all', 'train' or 'test'; received {part!r}")
    with table.open(newline="", encoding="utf-8") as handle:
        reader = csv.DictReader(handle)
        fields = set(reader.fieldnames or ())
        if not {"file", "label"} <= fields:
            raise ValueError(
                f"{table} has columns {sorted(fields)}; it needs at least 'file' and 'label'"
            )
        rows = [(r["file"], r["label"]) for r in reader]
    if part != "all":
        rows = [r for r in rows if is_held_out(r[0]) == (part == "test")]
    masks, labels, files = [], [], []
    for name, label in tqdm(
        rows, desc=f"reading {directory.name}", disable=not progress, file=sys.stderr, leave=False
    ):
        image = cv2.imread(str(directory / name), cv2.IMREAD_GRAYSCALE)
        if image is None:
            raise ValueError(f"cannot read image {directory / name}")
        mask = image_to_mask(image)
        if not mask.any():
            raise ValueError(f"image {directory / name} has no object")
        masks.append(mask)
        labels.append(label)
        files.append(name)
    return masks, labels, files


def training_set(
    data: str | Path | None,
    *,
    n_synthetic: int,
    seed: int,
    progress: bool = True,
    n_drawings: int = 0,
    part: str = "train",
) -> tuple[list[np.ndarray], list[str]]:
    """The synthetic training masks plus the ``part`` of ``data`` (if given).

    ``n_drawings`` adds that many synthetic stroke drawings per class
    (:func:`teachbot.vision.shape_data.synthetic_drawings`).
    """
    masks: list[np.ndarray] = []
    labels: list[str] = []
    if n_synthetic > 0:
        masks, labels = synthetic_shapes(n_synthetic, seed=seed, size=96, ranges=TRAINING_RANGES)
    if n_drawings > 0:
        drawn, drawn_labels = synthetic_drawings(n_drawings, seed=seed)
        masks += drawn
        labels += drawn_labels
    if data is not None:
        more, more_labels, _ = read_labelled_dir(data, part=part, progress=progress)
        masks += more
        labels += more_labels
    return masks, labels
