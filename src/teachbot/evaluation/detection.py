"""``teachbot evaluate detection``: object extraction on real photos, per mode.

* fruit-detection-voc: recall of ground-truth boxes at IoU >= 0.5 by a region
  of the right colour (apple red or green, banana yellow, orange orange),
  precision of the fruit-coloured regions and of all returned regions, and
  mean RoI quality q (seed 002 eq. 2) of the best right-coloured region per
  box. Modes: ``colour`` (the seeds' colour-first extraction, the default of
  ``teachbot detect``) and ``photo`` (:mod:`teachbot.vision.photo`, colour cut
  by edges with a region scorer). Parts: ``tune`` is the photos whose index
  (sorted by file name) is not a multiple of 4, ``held-out`` the others; the
  photo mode was tuned and its scorer fitted on ``tune`` only;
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
from teachbot.vision.photo import (
    FEATURE_NAMES,
    PhotoConfig,
    RegionScorer,
    extract_photo_regions,
    photo_candidates,
    quadratic_terms,
)
from teachbot.vision.segment import extract_regions

FRUIT_COLOURS = {"apple": {"red", "green"}, "banana": {"yellow"}, "orange": {"orange"}}
FRUIT_HUES = {"red", "green", "yellow", "orange"}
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
    p.add_argument("--mode", choices=["colour", "photo", "both"], default="both",
                   help="fruit photos by the colour-first variants, the photo mode, or both "
                   "(default both)")
    p.add_argument("--part", choices=list(PARTS), default="all",
                   help="which fruit photos: tune (index not a multiple of 4), held-out "
                   "(multiples of 4) or all; 'all' reports tune and held-out side by side")
    p.add_argument("--no-coil", action="store_true", help="skip COIL-100")
    p.add_argument("--fit-scorer", metavar="JSON",
                   help="fit the photo mode's region scorer on the tune photos and write it "
                   "to JSON (the shipped one is src/teachbot/vision/models/photo_scorer.json)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


#: Which photos each part holds, by index in file-name order.
PARTS = {
    "tune": lambda i: i % 4 != 0,
    "held-out": lambda i: i % 4 == 0,
    "all": lambda _i: True,
}

#: The extraction variants the fruit table compares: report key -> (title, options).
FRUIT_VARIANTS: dict[str, tuple[str, dict]] = {
    "fruit": ("colour-first extraction", {}),
    "fruit_separate_touching": ("+ watershed split of touching objects",
                                {"separate_touching": True}),
    "fruit_one_mask": ("one chromatic mask, no mixed-colour split", {"split_below": 0.0}),
}


def select_part(images: list, part: str) -> list[tuple[int, object]]:
    """``(index, image)`` of the images of one part (see :data:`PARTS`); ValueError
    names the parts."""
    if part not in PARTS:
        raise ValueError(f"unknown part {part!r}; known: {', '.join(PARTS)}")
    keep = PARTS[part]
    return [(i, im) for i, im in enumerate(images) if keep(i)]


def _score_image(regions: list[Region], truth: list[tuple[str, BBox]]) -> dict:
    """One photo's counts: boxes and hits per class, q per box, regions matched."""
    hits: Counter = Counter()
    totals: Counter = Counter()
    qs = []
    for label, gt in truth:
        totals[label] += 1
        cands = [r for r in regions if r.colour in FRUIT_COLOURS[label]]
        hits[label] += any(iou(r.bbox, gt) >= 0.5 for r in cands)
        qs.append(max((roi_quality(r.bbox, gt) for r in cands), default=0.0))
    matched = [
        any(r.colour in FRUIT_COLOURS[lab] and iou(r.bbox, gt) >= 0.5 for lab, gt in truth)
        for r in regions
    ]
    fruit = [r.colour in FRUIT_HUES for r in regions]
    return {"hits": hits, "totals": totals, "qs": qs, "all": len(regions),
            "all_ok": sum(matched), "fruit": sum(fruit),
            "fruit_ok": sum(m and f for m, f in zip(matched, fruit, strict=True))}


def _aggregate(rows: list[dict], seconds: float) -> dict:
    hits: Counter = sum((r["hits"] for r in rows), Counter())
    totals: Counter = sum((r["totals"] for r in rows), Counter())
    qs = [q for r in rows for q in r["qs"]]
    n_all, n_fruit = sum(r["all"] for r in rows), sum(r["fruit"] for r in rows)
    return {
        "images": len(rows),
        "boxes": sum(totals.values()),
        "per_class": {k: {"boxes": totals[k], "found": hits[k], "recall": hits[k] / totals[k]}
                      for k in sorted(totals)},
        "recall": sum(hits.values()) / max(1, sum(totals.values())),
        "precision": sum(r["fruit_ok"] for r in rows) / max(1, n_fruit),
        "regions": n_fruit,
        "precision_all": sum(r["all_ok"] for r in rows) / max(1, n_all),
        "regions_all": n_all,
        "mean_q": float(np.mean(qs)) if qs else 0.0,
        "seconds_per_image": seconds / max(1, len(rows)),
    }


def evaluate_fruit(
    folder: Path, *, max_side: int, min_area: float, limit: int = 0,
    options: dict | None = None, mode: str = "colour", part: str = "all",
    photo_config: PhotoConfig | None = None,
) -> dict:
    """Recall, precision and q on the fruit photos of one ``part``.

    ``mode="colour"``: ``extract_regions`` with ``options``; ``mode="photo"``:
    ``extract_photo_regions`` with ``photo_config``. ``precision`` is over the
    fruit-coloured regions, ``precision_all`` over all returned regions. With
    ``part="all"`` the figures of each part are also given under its name.
    """
    if mode not in ("colour", "photo"):
        raise ValueError(f"unknown mode {mode!r}; known: colour, photo")
    options = options or {}
    images = select_part(read_boxed_images(folder), part)
    if limit:
        images = images[:limit]
    rows: list[tuple[int, dict]] = []
    t0 = time.perf_counter()
    for index, item in tqdm(images, desc=f"fruit {mode}", unit="img", file=sys.stderr,
                            disable=None):
        img = read_image(item.path, max_side=max_side)
        scale = img.shape[1] / item.width
        if mode == "photo":
            regions = extract_photo_regions(img, config=photo_config)
        else:
            regions = extract_regions(img, min_area_fraction=min_area, **options)
        rows.append((index, _score_image(
            regions, [(label, scale_box(box, scale)) for label, box in item.boxes])))
    seconds = time.perf_counter() - t0
    report = {"mode": mode, "part": part, **_aggregate([r for _i, r in rows], seconds),
              "options": options}
    if part == "all":
        for name in ("tune", "held-out"):
            chosen = [r for i, r in rows if PARTS[name](i)]
            report[name] = _aggregate(chosen, seconds * len(chosen) / max(1, len(rows)))
    return report


def scorer_training_set(
    folder: Path, *, max_side: int, part: str = "tune", config: PhotoConfig | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Features of every photo-mode candidate and whether it matches a box of its colour."""
    cfg = config or PhotoConfig()
    rows: list[np.ndarray] = []
    labels: list[bool] = []
    for _index, item in select_part(read_boxed_images(folder), part):
        img = read_image(item.path, max_side=max_side)
        scale = img.shape[1] / item.width
        truth = [(label, scale_box(box, scale)) for label, box in item.boxes]
        for colour, bbox, features in photo_candidates(img, cfg):
            rows.append(features)
            labels.append(any(colour in FRUIT_COLOURS[lab] and iou(bbox, gt) >= 0.5
                              for lab, gt in truth))
    return np.array(rows).reshape(-1, len(FEATURE_NAMES)), np.array(labels, dtype=bool)


def fit_scorer(features: np.ndarray, labels: np.ndarray, *, c: float = 0.03) -> RegionScorer:
    """Standardise, add pairwise products, then an L2 logistic regression
    (scikit-learn, inverse strength ``c``, chosen by grouped 5-fold CV on the
    tune photos) as a :class:`RegionScorer`."""
    from sklearn.linear_model import LogisticRegression

    if features.shape[0] == 0 or labels.all() or not labels.any():
        raise ValueError("fitting a scorer needs candidates of both kinds (objects and not)")
    mean = features.mean(axis=0)
    scale = features.std(axis=0)
    scale[scale == 0] = 1.0
    terms = quadratic_terms((features - mean) / scale)
    model = LogisticRegression(C=c, max_iter=5000).fit(terms, labels)
    return RegionScorer(
        mean=tuple(round(float(v), 6) for v in mean),
        scale=tuple(round(float(v), 6) for v in scale),
        weights=tuple(round(float(v), 6) for v in model.coef_[0]),
        bias=round(float(model.intercept_[0]), 6),
    )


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


def _fruit_reports(args: argparse.Namespace, fruit_dir: Path) -> dict:
    runs: list[tuple[str, str, dict]] = []
    if args.mode in ("colour", "both"):
        runs += [(key, "colour", options) for key, (_t, options) in FRUIT_VARIANTS.items()]
    if args.mode in ("photo", "both"):
        runs.append(("fruit_photo", "photo", {}))
    return {
        key: evaluate_fruit(fruit_dir, max_side=args.max_side, min_area=args.min_area,
                            limit=args.limit, options=options, mode=mode, part=args.part)
        for key, mode, options in runs
    }


def _print_fruit(key: str, f: dict) -> None:
    title = FRUIT_VARIANTS[key][0] if key in FRUIT_VARIANTS else PHOTO_TITLE
    print(f"fruit-detection-voc, {title}")
    print(f"  {'part':9s} {'images':>6s} {'boxes':>5s} "
          + " ".join(f"{k:>7s}" for k in FRUIT_COLOURS)
          + f" {'recall':>7s} {'prec.':>6s} {'regions':>7s} {'fruit-p':>7s} {'q':>6s} {'ms':>6s}")
    parts = [(n, f[n]) for n in ("tune", "held-out") if n in f] + [(f["part"], f)]
    for name, v in parts:
        print(f"  {name:9s} {v['images']:6d} {v['boxes']:5d} "
              + " ".join(f"{v['per_class'][k]['recall']:7.3f}" if k in v["per_class"]
                         else f"{'-':>7s}" for k in FRUIT_COLOURS)
              + f" {v['recall']:7.3f} {v['precision_all']:6.3f} {v['regions_all']:7d} "
              f"{v['precision']:7.3f} {v['mean_q']:6.3f} {1000 * v['seconds_per_image']:6.1f}")


PHOTO_TITLE = "photo mode (colour cut by edges, region scorer)"


def _run_fit(args: argparse.Namespace, fruit_dir: Path) -> int:
    features, labels = scorer_training_set(fruit_dir, max_side=args.max_side, part="tune")
    scorer = fit_scorer(features, labels)
    target = Path(args.fit_scorer)
    target.write_text(json.dumps(scorer.to_dict(), indent=1) + "\n", encoding="utf-8")
    print(f"{labels.size} candidates on the tune photos, {int(labels.sum())} match a box; "
          f"scorer written to {target}")
    return 0


def run(args: argparse.Namespace, settings: Settings) -> int:
    root = Path(args.data or settings.data_dir)
    fruit_dir = data_path(root, "fruit-detection-voc")
    if args.fit_scorer:
        return _run_fit(args, fruit_dir)
    report = _fruit_reports(args, fruit_dir)
    if not args.no_coil:
        report["coil"] = evaluate_coil(data_path(root, "coil-100"), limit=args.limit)
    report["seed_002_table_2_hsv"] = SEED_Q
    if args.json:
        print(json.dumps(report, indent=2))
        return 0
    print("(prec.: share of all returned regions that box a fruit of their colour at IoU >= 0.5; "
          "fruit-p: the same over the fruit-coloured regions)")
    for key, f in report.items():
        if key in FRUIT_VARIANTS or key == "fruit_photo":
            _print_fruit(key, f)
    if "coil" in report:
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
