"""``teachbot evaluate edges``: the edge operators compared by measured criteria.

Seed 001 Tables 1-2 rate Sobel, Laplace and Canny (and Canny thresholds
40/40, 100/100, 20/100, 40/100) in words: noise, edge integrity, fuzziness.
Here the same comparison is measured on COIL-100 photos, whose silhouette
(the object against black velvet) is a known edge:

* ``edge %``: share of pixels marked as edge;
* ``outline recall``: share of silhouette pixels with an edge within 2 px
  (edge integrity: is the outline complete?);
* ``on outline``: share of edge pixels within 2 px of the silhouette (the rest
  is texture or clutter);
* ``pieces``: connected edge pieces per 100 outline pixels (broken contours:
  fewer is more continuous);
* ``noise gain``: edge pixels with Gaussian noise (sigma 10) added, divided
  by edge pixels without (response to noise; 1 is immune);
* ``ms``: median time per 128x128 image.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import cv2
import numpy as np

from teachbot.config import Settings
from teachbot.evaluation._data import data_path, read_labelled_images
from teachbot.evaluation.progress import Progress, tracked
from teachbot.vision.edges import canny_edges, fuzzy_sobel_edges, laplace_edges, sobel_edges
from teachbot.vision.image import read_image

# evaluate_edges measures and returns an EdgesReport; teachbot.interfaces.evaluate.edges
# parses the options and prints (issue 11 §1).

OPERATORS: dict[str, Callable[[np.ndarray], np.ndarray]] = {
    "sobel": sobel_edges,
    "fuzzy sobel": fuzzy_sobel_edges,
    "laplace": laplace_edges,
    "canny 40/100": lambda g: canny_edges(g, low=40, high=100),
    "canny 0.4*th2 (th2=100)": lambda g: canny_edges(g, high=100),
    "canny 40/40": lambda g: canny_edges(g, low=40, high=40),
    "canny 100/100": lambda g: canny_edges(g, low=100, high=100),
    "canny 20/100": lambda g: canny_edges(g, low=20, high=100),
}


@dataclass(frozen=True)
class EdgesParams:
    """What ``evaluate edges`` measures on.

    Parameters
    ----------
    data : Path or None
        Data root holding ``coil-100``; None: the settings' ``data_dir``.
    images : int
        Number of COIL-100 images, every 6th of the set (>= 1).
    """

    data: Path | None = None
    images: int = 200

    def __post_init__(self) -> None:
        if isinstance(self.images, bool) or not isinstance(self.images, int) or self.images < 1:
            raise ValueError(f"images must be a whole number >= 1, got {self.images!r}")


@dataclass(frozen=True)
class EdgesReport:
    """The measured criteria of every operator (see the module's docstring).

    ``operators`` maps an operator's name to its ``edge_pct``, ``outline_recall``,
    ``on_outline``, ``pieces``, ``noise_gain`` and ``ms``.
    """

    images: int
    operators: dict[str, dict[str, float]] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        """The ``--json`` object: ``{"images": n, "operators": {...}}``."""
        return {"images": self.images, "operators": {k: dict(v) for k, v in
                                                     self.operators.items()}}


def silhouette_outline(rgb: np.ndarray) -> np.ndarray:
    fg = (rgb.max(axis=2) > 40).astype(np.uint8)
    fg = cv2.morphologyEx(fg, cv2.MORPH_OPEN, np.ones((3, 3), np.uint8))
    return cv2.morphologyEx(fg, cv2.MORPH_GRADIENT, np.ones((3, 3), np.uint8)) > 0


def measure(
    grey_images: list[np.ndarray],
    outlines: list[np.ndarray],
    op: Callable[[np.ndarray], np.ndarray],
    *,
    seed: int = 0,
) -> dict[str, float]:
    rng = np.random.default_rng(seed)
    kernel = np.ones((5, 5), np.uint8)
    frac, recall, on, pieces, gain, times = [], [], [], [], [], []
    for grey, outline in zip(grey_images, outlines, strict=True):
        t0 = time.perf_counter()
        e = op(grey)
        times.append(time.perf_counter() - t0)
        near_outline = cv2.dilate(outline.astype(np.uint8), kernel) > 0
        near_edge = cv2.dilate(e.astype(np.uint8), kernel) > 0
        frac.append(e.mean())
        recall.append((near_edge & outline).sum() / max(1, outline.sum()))
        on.append((e & near_outline).sum() / max(1, e.sum()))
        n, _ = cv2.connectedComponents(e.astype(np.uint8), connectivity=8)
        pieces.append(100.0 * (n - 1) / max(1, outline.sum()))
        noisy = np.clip(grey + rng.normal(0, 10, grey.shape), 0, 255).astype(np.uint8)
        gain.append(op(noisy).sum() / max(1, e.sum()))
    return {
        "edge_pct": 100 * float(np.mean(frac)),
        "outline_recall": float(np.mean(recall)),
        "on_outline": float(np.mean(on)),
        "pieces": float(np.mean(pieces)),
        "noise_gain": float(np.median(gain)),
        "ms": 1000 * float(np.median(times)),
    }


def evaluate_edges(params: EdgesParams, settings: Settings, *,
                   progress: Progress | None = None) -> EdgesReport:
    """Measure every operator of :data:`OPERATORS` on COIL-100 silhouettes.

    Parameters
    ----------
    params : EdgesParams
        Data root and number of images.
    settings : Settings
        Gives ``data_dir`` when ``params.data`` is None.
    progress : callable, optional
        ``progress(stage, done, total)`` for the stages ``"load"`` and ``"operators"``.

    Returns
    -------
    EdgesReport

    Raises
    ------
    ValueError
        The data set or its ``labels.csv`` is missing.
    """
    items = read_labelled_images(data_path(Path(params.data or settings.data_dir), "coil-100"))
    items = items[::6][: params.images]
    if not items:
        raise ValueError("the coil-100 labels.csv lists no images: nothing to measure")
    greys, outlines = [], []
    for path, _ in tracked(items, "load", progress):
        rgb = read_image(path)
        greys.append(cv2.cvtColor(rgb, cv2.COLOR_RGB2GRAY))
        outlines.append(silhouette_outline(rgb))
    operators = {
        name: measure(greys, outlines, op)
        for name, op in tracked(list(OPERATORS.items()), "operators", progress)
    }
    return EdgesReport(images=len(items), operators=operators)
