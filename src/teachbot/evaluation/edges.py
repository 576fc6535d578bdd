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

import argparse
import json
import sys
import time
from collections.abc import Callable
from pathlib import Path

import cv2
import numpy as np
from tqdm import tqdm

from teachbot.config import Settings
from teachbot.evaluation._data import data_path, read_labelled_images
from teachbot.vision.edges import canny_edges, fuzzy_sobel_edges, laplace_edges, sobel_edges
from teachbot.vision.image import read_image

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


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "edges",
        help="Sobel, fuzzy Sobel, Laplace, Canny (4 threshold pairs) measured",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("--data", metavar="DIR", help="data root (default: settings data_dir)")
    p.add_argument(
        "--images", type=int, default=200, help="number of COIL-100 images (every 6th, default 200)"
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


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


def run(args: argparse.Namespace, settings: Settings) -> int:
    items = read_labelled_images(data_path(Path(args.data or settings.data_dir), "coil-100"))
    items = items[::6][: args.images]
    greys, outlines = [], []
    for path, _ in tqdm(items, desc="load", unit="img", file=sys.stderr, disable=None):
        rgb = read_image(path)
        greys.append(cv2.cvtColor(rgb, cv2.COLOR_RGB2GRAY))
        outlines.append(silhouette_outline(rgb))
    report = {
        name: measure(greys, outlines, op)
        for name, op in tqdm(OPERATORS.items(), desc="operators", file=sys.stderr, disable=None)
    }
    if args.json:
        print(json.dumps({"images": len(items), "operators": report}, indent=2))
        return 0
    print(f"COIL-100, {len(items)} images (128x128)")
    print(
        f"  {'operator':24s} {'edge %':>7s} {'outline recall':>15s} {'on outline':>11s} "
        f"{'pieces':>7s} {'noise gain':>11s} {'ms':>6s}"
    )
    for name, m in report.items():
        print(
            f"  {name:24s} {m['edge_pct']:7.2f} {m['outline_recall']:15.3f} "
            f"{m['on_outline']:11.3f} {m['pieces']:7.2f} {m['noise_gain']:11.2f} {m['ms']:6.2f}"
        )
    return 0
