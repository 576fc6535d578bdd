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

import argparse
import json
import sys
from pathlib import Path

import numpy as np
from tqdm import tqdm

from teachbot.config import Settings
from teachbot.evaluation._data import data_path, read_boxed_images, scale_box
from teachbot.evaluation.detection import FRUIT_COLOURS
from teachbot.vision.colour import colour_labels, mean_rgb_colour, vote_colour
from teachbot.vision.image import read_image
from teachbot.vision.metrics import iou
from teachbot.vision.segment import extract_regions
from teachbot.vision.synthetic import synthetic_scene

SCALES = (0.4, 0.6, 0.8, 1.0, 1.2, 1.4, 1.6)


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "lighting",
        help="HSV table vs mean-RGB colour naming under brightness 0.4x-1.6x",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("--data", metavar="DIR", help="data root (default: settings data_dir)")
    p.add_argument("--limit", type=int, default=0, help="use only the first N photos")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def _samples_fruit(folder: Path, limit: int) -> list[tuple[np.ndarray, np.ndarray, set[str]]]:
    out = []
    images = read_boxed_images(folder)
    for item in tqdm(
        images[:limit] if limit else images, desc="fruit", unit="img", file=sys.stderr, disable=None
    ):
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


def run(args: argparse.Namespace, settings: Settings) -> int:
    root = Path(args.data or settings.data_dir)
    sets = {
        "fruit photos": _samples_fruit(data_path(root, "fruit-detection-voc"), args.limit),
        "synthetic shapes": _samples_synthetic(),
    }
    report = {
        name: {"objects": len(s), "scales": list(SCALES), **score(s)} for name, s in sets.items()
    }
    if args.json:
        print(json.dumps(report, indent=2))
        return 0
    for name, r in report.items():
        print(f"{name} ({r['objects']} objects): colour named right, by brightness scale")
        print("  method     " + " ".join(f"{s:>5.1f}x" for s in SCALES))
        for method in ("hsv_table", "mean_rgb"):
            print(f"  {method:10s} " + " ".join(f"{a:6.3f}" for a in r[method]))
    return 0
