"""``teachbot evaluate detection``: colour-first object extraction on real photos.

* fruit-detection-voc: recall of ground-truth boxes at IoU >= 0.5 by a region
  of the right colour (apple red or green, banana yellow, orange orange),
  precision of the fruit-coloured regions, and mean RoI quality q (seed 002
  eq. 2) of the best right-coloured region per box;
* COIL-100: q of the found RoI (union of the regions) against the object's
  box, the bounding box of all pixels brighter than 40/255 (the objects stand
  on black velvet of grey level 25).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from collections import Counter
from pathlib import Path

import cv2
import numpy as np
from tqdm import tqdm

from teachbot.config import Settings
from teachbot.evaluation._data import (
    data_path,
    read_boxed_images,
    read_labelled_images,
    scale_box,
)
from teachbot.types import BBox, Region
from teachbot.vision.image import read_image
from teachbot.vision.metrics import iou, roi_quality
from teachbot.vision.segment import extract_regions

FRUIT_COLOURS = {"apple": {"red", "green"}, "banana": {"yellow"}, "orange": {"orange"}}
SEED_Q = {"Apple": 0.945, "Banana": 0.859, "Dice": 0.960, "Mobile": 0.949, "Pear": 0.959}


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "detection",
        help="colour-first extraction on fruit photos (recall, precision, q) and COIL-100 (q)",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("--data", metavar="DIR", help="data root (default: settings data_dir)")
    p.add_argument(
        "--max-side",
        type=int,
        default=800,
        help="shrink photos to this longer side first (default 800)",
    )
    p.add_argument(
        "--min-area",
        type=float,
        default=0.005,
        help="smallest region as a fraction of the frame (default 0.005)",
    )
    p.add_argument("--limit", type=int, default=0, help="use only the first N images of each set")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


#: The extraction variants the fruit table compares: report key -> (title, options).
FRUIT_VARIANTS: dict[str, tuple[str, dict]] = {
    "fruit": ("colour-first extraction", {}),
    "fruit_separate_touching": ("+ watershed split of touching objects",
                                {"separate_touching": True}),
    "fruit_one_mask": ("one chromatic mask, no mixed-colour split", {"split_below": 0.0}),
}


def evaluate_fruit(
    folder: Path, *, max_side: int, min_area: float, limit: int = 0,
    options: dict | None = None,
) -> dict:
    """Recall, precision and q on the fruit photos; ``options`` go to ``extract_regions``."""
    options = options or {}
    images = read_boxed_images(folder)
    if limit:
        images = images[:limit]
    hits: Counter = Counter()
    totals: Counter = Counter()
    qs: list[float] = []
    n_pred = n_pred_ok = 0
    t0 = time.perf_counter()
    for item in tqdm(images, desc="fruit", unit="img", file=sys.stderr, disable=None):
        img = read_image(item.path, max_side=max_side)
        scale = img.shape[1] / item.width
        regions = extract_regions(img, min_area_fraction=min_area, **options)
        fruit = [r for r in regions if r.colour in {"red", "green", "yellow", "orange"}]
        truth = [(label, scale_box(box, scale)) for label, box in item.boxes]
        for label, gt in truth:
            totals[label] += 1
            cands = [r for r in fruit if r.colour in FRUIT_COLOURS[label]]
            if any(iou(r.bbox, gt) >= 0.5 for r in cands):
                hits[label] += 1
            qs.append(max((roi_quality(r.bbox, gt) for r in cands), default=0.0))
        n_pred += len(fruit)
        n_pred_ok += sum(
            any(r.colour in FRUIT_COLOURS[lab] and iou(r.bbox, gt) >= 0.5 for lab, gt in truth)
            for r in fruit
        )
    per_class = {
        k: {"boxes": totals[k], "found": hits[k], "recall": hits[k] / totals[k]}
        for k in sorted(totals)
    }
    return {
        "images": len(images),
        "boxes": sum(totals.values()),
        "per_class": per_class,
        "recall": sum(hits.values()) / max(1, sum(totals.values())),
        "precision": n_pred_ok / max(1, n_pred),
        "regions": n_pred,
        "mean_q": float(np.mean(qs)) if qs else 0.0,
        "seconds_per_image": (time.perf_counter() - t0) / max(1, len(images)),
        "options": options,
    }


def _union(regions: list[Region]) -> BBox | None:
    if not regions:
        return None
    x0 = min(r.bbox[0] for r in regions)
    y0 = min(r.bbox[1] for r in regions)
    x1 = max(r.bbox[0] + r.bbox[2] for r in regions)
    y1 = max(r.bbox[1] + r.bbox[3] for r in regions)
    return (x0, y0, x1 - x0, y1 - y0)


def coil_truth_box(img: np.ndarray) -> BBox | None:
    """Box of the object: pixels brighter than the velvet (grey level 25-26 in
    COIL) by a margin, after a 3x3 opening against sensor specks."""
    fg = cv2.morphologyEx(
        (img.max(axis=2) > 40).astype(np.uint8), cv2.MORPH_OPEN, np.ones((3, 3), np.uint8)
    )
    ys, xs = np.nonzero(fg)
    if xs.size == 0:
        return None
    return (
        int(xs.min()),
        int(ys.min()),
        int(xs.max() - xs.min() + 1),
        int(ys.max() - ys.min() + 1),
    )


def evaluate_coil(folder: Path, *, limit: int = 0) -> dict:
    items = read_labelled_images(folder)
    if limit:
        items = items[:limit]
    result = {}
    for mode, colour in (("chromatic", None), ("not-black", "any")):
        qs = []
        for path, _label in tqdm(
            items, desc=f"coil {mode}", unit="img", file=sys.stderr, disable=None
        ):
            img = read_image(path)
            gt = coil_truth_box(img)
            if gt is None:
                continue
            found = _union(extract_regions(img, colour=colour, min_area_fraction=0.002))
            qs.append(roi_quality(found, gt) if found else 0.0)
        arr = np.array(qs)
        result[mode] = {
            "images": int(arr.size),
            "mean_q": float(arr.mean()),
            "min_q": float(arr.min()),
            "max_q": float(arr.max()),
            "median_q": float(np.median(arr)),
        }
    return result


def run(args: argparse.Namespace, settings: Settings) -> int:
    root = Path(args.data or settings.data_dir)
    fruit_dir = data_path(root, "fruit-detection-voc")
    coil_dir = data_path(root, "coil-100")
    report = {
        **{key: evaluate_fruit(fruit_dir, max_side=args.max_side, min_area=args.min_area,
                               limit=args.limit, options=options)
           for key, (_title, options) in FRUIT_VARIANTS.items()},
        "coil": evaluate_coil(coil_dir, limit=args.limit),
        "seed_002_table_2_hsv": SEED_Q,
    }
    if args.json:
        print(json.dumps(report, indent=2))
        return 0
    for key, (title, _options) in FRUIT_VARIANTS.items():
        f = report[key]
        print(f"fruit-detection-voc ({f['images']} images, {f['boxes']} boxes), {title}")
        print(f"  {'class':8s} {'boxes':>6s} {'found':>6s} {'recall':>7s}")
        for k, v in f["per_class"].items():
            print(f"  {k:8s} {v['boxes']:6d} {v['found']:6d} {v['recall']:7.3f}")
        print(
            f"  recall {f['recall']:.3f}  precision {f['precision']:.3f} "
            f"({f['regions']} fruit-coloured regions)  mean q {f['mean_q']:.3f}  "
            f"{1000 * f['seconds_per_image']:.1f} ms/image"
        )
    print("COIL-100 RoI quality q (seed 002 eq. 2)")
    for mode, v in report["coil"].items():
        print(
            f"  {mode:10s} images {v['images']:5d} mean {v['mean_q']:.3f} "
            f"median {v['median_q']:.3f} min {v['min_q']:.3f} max {v['max_q']:.3f}"
        )
    print(
        "seed 002 Table 2 (HSV), average q: " + ", ".join(f"{k} {v:.3f}" for k, v in SEED_Q.items())
    )
    return 0
