"""Labelled view sets for object learning, and the angle-block train/test split.

A data set directory holds images and a ``labels.csv`` with the columns
``file,label,pose_deg`` (like ``../shared/data/coil-100`` and
``coil-20-proc``). :func:`load_labelled_dir` reads it into
:class:`~teachbot.types.RoiPic` views: the object is found by
:func:`mask_dark_background` (objects photographed on black: brightness
above the background level, largest connected component), which is more
robust on these sets than the colour-first extraction meant for scenes.

The split (:func:`angle_block_split`): neighbouring COIL poses are only 15
degrees apart, so a random split would test on near-copies of training
views. Per object the poses are sorted by angle and cut into ``n_blocks``
equal sectors of the circle; the first ``n_train / n_blocks`` poses of each
sector are for training and the rest of the sector for testing. With 24
poses, 15 training views and 3 blocks: poses 0-60 deg train, 75-105 test,
120-180 train, 195-225 test, 240-300 train, 315-345 test.

This module does I/O (reading the files); the pure parts are
:func:`mask_dark_background` and :func:`angle_block_split`.
"""

from __future__ import annotations

import csv
import os
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, cast

import cv2
import numpy as np

from teachbot.types import RoiPic
from teachbot.vision.image import read_image

#: Evaluation subsets of COIL-100 objects 1-50 (chosen by eye from pose 0,
#: see docs/EVALUATION.md): ten objects of different kinds and colours, and
#: three yellow toy cars.
SUBSETS: dict[str, tuple[str, ...]] = {
    "diverse10": (
        "obj2",
        "obj4",
        "obj13",
        "obj14",
        "obj28",
        "obj36",
        "obj39",
        "obj41",
        "obj43",
        "obj47",
    ),
    "similar3": ("obj6", "obj8", "obj15"),
}


@dataclass(frozen=True)
class LabelledView:
    """One view of a labelled object."""

    roi: RoiPic
    label: str
    pose_deg: float
    file: str


def mask_dark_background(rgb: np.ndarray, *, margin: int = 20, close_px: int = 3) -> np.ndarray:
    """Boolean object mask of an object photographed on a dark background.

    The background level is the median brightness (max of R, G, B) of the
    image border; pixels brighter than it by ``margin`` are object, a
    closing of ``close_px`` joins thin gaps, and the largest connected
    component is kept. Returns an all-False mask when nothing stands out.
    """
    if rgb.ndim != 3 or rgb.shape[2] != 3 or rgb.dtype != np.uint8:
        raise ValueError(f"expected an RGB uint8 image (h, w, 3), got {rgb.dtype} {rgb.shape}")
    bright = rgb.max(axis=2)
    border = np.concatenate([bright[0], bright[-1], bright[:, 0], bright[:, -1]])
    level = int(np.median(border))
    binary = (bright > min(level + margin, 254)).astype(np.uint8)
    if close_px > 1:
        kernel = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (close_px, close_px))
        binary = cv2.morphologyEx(binary, cv2.MORPH_CLOSE, kernel)
    n, labels, stats, _ = cv2.connectedComponentsWithStats(binary, connectivity=8)
    if n <= 1:
        return np.zeros(bright.shape, dtype=bool)
    largest = 1 + int(np.argmax(stats[1:, cv2.CC_STAT_AREA]))
    return cast(np.ndarray, labels == largest)


def roi_from_image(rgb: np.ndarray, **mask_options: int) -> RoiPic:
    """The RoiPic of the one object in an image on a dark background (cropped to its box).

    Raises ValueError when no object stands out from the background.
    """
    mask = mask_dark_background(rgb, **mask_options)
    if not mask.any():
        raise ValueError("no object found: nothing is brighter than the background")
    rows = np.flatnonzero(mask.any(axis=1))
    cols = np.flatnonzero(mask.any(axis=0))
    ys, xs = slice(rows[0], rows[-1] + 1), slice(cols[0], cols[-1] + 1)
    return RoiPic(image=np.ascontiguousarray(rgb[ys, xs]), mask=np.ascontiguousarray(mask[ys, xs]))


def read_labels(directory: str | os.PathLike[str]) -> list[tuple[str, str, float]]:
    """Rows ``(file, label, pose_deg)`` of ``DIR/labels.csv``; ValueError if it is malformed."""
    path = Path(directory) / "labels.csv"
    if not path.is_file():
        raise ValueError(
            f"{path} not found; a data set directory needs labels.csv "
            "with columns file,label,pose_deg"
        )
    with path.open(newline="") as fh:
        reader = csv.DictReader(fh)
        need = {"file", "label", "pose_deg"}
        if reader.fieldnames is None or not need <= set(reader.fieldnames):
            raise ValueError(f"{path} has columns {reader.fieldnames}; needed: file,label,pose_deg")
        rows = []
        for i, row in enumerate(reader, start=2):
            try:
                rows.append((row["file"], row["label"], float(row["pose_deg"])))
            except (TypeError, ValueError):
                raise ValueError(
                    f"{path} line {i}: pose_deg {row['pose_deg']!r} is not a number"
                ) from None
    return rows


def load_labelled_dir(
    directory: str | os.PathLike[str],
    *,
    labels: Sequence[str] | None = None,
    pose_step_deg: float | None = None,
    progress: Callable[[Iterable[Any]], Iterable[Any]] | None = None,
) -> list[LabelledView]:
    """Read a ``labels.csv`` directory into views.

    Parameters
    ----------
    labels : sequence of str, optional
        Keep only these objects (all by default).
    pose_step_deg : float, optional
        Keep only poses that are multiples of this angle (e.g. 15 to bring
        COIL-20's 72 poses down to COIL-100's 24).
    progress : callable, optional
        Wraps the row iterable (e.g. ``tqdm``) to show progress.
    """
    rows = read_labels(directory)
    if labels is not None:
        wanted = set(labels)
        missing = wanted - {r[1] for r in rows}
        if missing:
            raise ValueError(f"labels not in {directory}: {sorted(missing)}")
        rows = [r for r in rows if r[1] in wanted]
    if pose_step_deg:
        rows = [r for r in rows if abs(r[2] / pose_step_deg - round(r[2] / pose_step_deg)) < 1e-6]
    views = []
    for file, label, pose in progress(rows) if progress else rows:
        rgb = read_image(Path(directory) / file)
        try:
            roi = roi_from_image(rgb)
        except ValueError as exc:
            raise ValueError(f"{file}: {exc}") from None
        views.append(LabelledView(roi=roi, label=label, pose_deg=pose, file=file))
    return views


def angle_block_split(
    labels: Sequence[str],
    poses_deg: Sequence[float],
    *,
    n_train: int = 15,
    n_blocks: int = 3,
) -> tuple[np.ndarray, np.ndarray]:
    """Per object, train on ``n_train`` poses in ``n_blocks`` angle blocks, test on the rest.

    Returns
    -------
    train_index, test_index : ndarray of int
        Indices into ``labels``/``poses_deg``.
    """
    labels_arr = np.asarray(labels)
    poses = np.asarray(poses_deg, dtype=float)
    if labels_arr.shape != poses.shape:
        raise ValueError(f"{labels_arr.size} labels but {poses.size} poses")
    if n_train < 1 or n_blocks < 1 or n_train % n_blocks:
        raise ValueError(
            f"n_train ({n_train}) must be a positive multiple of n_blocks ({n_blocks})"
        )
    per_block = n_train // n_blocks
    train, test = [], []
    for label in dict.fromkeys(labels_arr.tolist()):
        idx = np.flatnonzero(labels_arr == label)
        idx = idx[np.argsort(poses[idx] % 360.0, kind="stable")]
        if idx.size <= n_train:
            raise ValueError(f"object {label!r} has {idx.size} views; needs more than {n_train}")
        sectors = np.array_split(idx, n_blocks)
        for sector in sectors:
            if sector.size <= per_block:
                raise ValueError(
                    f"object {label!r}: an angle block of {sector.size} views "
                    f"leaves none for testing"
                )
            train.extend(sector[:per_block].tolist())
            test.extend(sector[per_block:].tolist())
    return np.array(sorted(train), dtype=int), np.array(sorted(test), dtype=int)
