"""``teachbot detect``: find coloured objects in images, folders or videos."""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Iterator
from pathlib import Path

import cv2
import numpy as np
from tqdm import tqdm

from teachbot.config import Settings
from teachbot.types import Region
from teachbot.vision.colour import COLOUR_NAMES
from teachbot.vision.draw import annotate
from teachbot.vision.enhance import median_denoise
from teachbot.vision.image import read_image
from teachbot.vision.segment import extract_regions

IMAGE_SUFFIXES = {".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".webp", ".ppm", ".pgm"}
VIDEO_SUFFIXES = {".mp4", ".avi", ".mkv", ".mov", ".m4v", ".mjpg", ".mjpeg"}


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "detect",
        help="find coloured objects in images, folders or videos",
        description="Find coloured objects (colour-first extraction, seed 000/001/002) and "
        "print each frame's regions: box, centroid, area, colour, colour confidence "
        "and shape.",
    )
    p.add_argument(
        "inputs", nargs="+", metavar="IMAGE", help="image files, folders of images, or video files"
    )
    p.add_argument(
        "--colour",
        "--color",
        choices=[*COLOUR_NAMES, "any"],
        metavar="NAME",
        help=f"only objects of this colour ({', '.join(COLOUR_NAMES)}); "
        "default: all chromatic objects; 'any': all that is not black",
    )
    p.add_argument("--out", metavar="DIR", help="write annotated images (boxes, contours, labels)")
    p.add_argument("--json", action="store_true", help="print JSON lines instead of a table")
    p.add_argument("--denoise", action="store_true", help="median-filter frames first")
    p.add_argument("--no-shapes", action="store_true", help="skip shape recognition")
    p.set_defaults(func=run)


def _expand(inputs: list[str]) -> list[Path]:
    paths: list[Path] = []
    for raw in inputs:
        p = Path(raw)
        if p.is_dir():
            paths.extend(sorted(q for q in p.rglob("*") if q.suffix.lower() in IMAGE_SUFFIXES))
        else:
            paths.append(p)
    return paths


def _video_length(path: Path) -> int:
    cap = cv2.VideoCapture(str(path))
    n = int(cap.get(cv2.CAP_PROP_FRAME_COUNT)) if cap.isOpened() else 0
    cap.release()
    return max(n, 0)


def iter_frames(paths: list[Path]) -> Iterator[tuple[str, np.ndarray | None, str | None]]:
    """Yield ``(name, rgb, error)`` for every frame of every input."""
    for path in paths:
        if path.suffix.lower() in VIDEO_SUFFIXES:
            if not path.is_file():
                yield str(path), None, f"{path}: no such video file"
                continue
            cap = cv2.VideoCapture(str(path))
            if not cap.isOpened():
                yield str(path), None, f"{path}: cannot open video (mp4v, MJPG ... accepted)"
                continue
            i = 0
            while True:
                ok, bgr = cap.read()
                if not ok:
                    break
                yield f"{path}#{i}", cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB), None
                i += 1
            cap.release()
            if i == 0:
                yield str(path), None, f"{path}: the video has no readable frames"
            continue
        try:
            yield str(path), read_image(path), None
        except ValueError as exc:
            yield str(path), None, str(exc)


def region_record(name: str, index: int, r: Region) -> dict:
    return {
        "file": name,
        "index": index,
        "bbox": list(r.bbox),
        "centroid": [round(r.centroid[0], 2), round(r.centroid[1], 2)],
        "area": r.area,
        "colour": r.colour,
        "colour_confidence": round(r.colour_confidence, 4),
        "holes": len(r.holes),
        "shape": r.shape,
        "shape_confidence": round(r.shape_confidence, 4),
    }


def _label_shapes(regions: list[Region]) -> None:
    from teachbot.vision.shape import label_shapes

    label_shapes(regions)


def run(args: argparse.Namespace, settings: Settings) -> int:
    paths = _expand(args.inputs)
    if not paths:
        print("teachbot detect: no images found in the given inputs", file=sys.stderr)
        return 1
    total = sum(_video_length(p) if p.suffix.lower() in VIDEO_SUFFIXES else 1 for p in paths)
    out_dir = Path(args.out) if args.out else None
    if out_dir:
        out_dir.mkdir(parents=True, exist_ok=True)
    failures = 0
    if not args.json:
        print(
            f"{'file':40s} {'#':>2s} {'x':>5s} {'y':>5s} {'w':>5s} {'h':>5s} "
            f"{'cx':>7s} {'cy':>7s} {'area':>8s} {'colour':8s} {'conf':>5s} shape"
        )
    bar = tqdm(total=total or None, unit="frame", file=sys.stderr, disable=None, desc="detect")
    for name, rgb, error in iter_frames(paths):
        bar.update(1)
        if error is not None:
            failures += 1
            tqdm.write(f"teachbot detect: {error}", file=sys.stderr)
            continue
        assert rgb is not None
        frame = median_denoise(rgb, ksize=settings.vision.median_ksize) if args.denoise else rgb
        regions = extract_regions(
            frame, colour=args.colour, min_area_fraction=settings.vision.min_area_fraction
        )
        if not args.no_shapes:
            _label_shapes(regions)
        for i, r in enumerate(regions):
            rec = region_record(name, i, r)
            if args.json:
                print(json.dumps(rec), flush=False)
            else:
                x, y, w, h = r.bbox
                shape = f"{r.shape} {r.shape_confidence:.2f}" if r.shape else "-"
                print(
                    f"{name[-40:]:40s} {i:2d} {x:5d} {y:5d} {w:5d} {h:5d} "
                    f"{r.centroid[0]:7.1f} {r.centroid[1]:7.1f} {r.area:8.0f} "
                    f"{r.colour:8s} {r.colour_confidence:5.2f} {shape}"
                )
        if not regions and not args.json:
            print(f"{name[-40:]:40s}  - no objects found")
        if out_dir:
            stem = Path(name.split("#")[0]).stem + (f"_{name.split('#')[1]}" if "#" in name else "")
            target = out_dir / f"{stem}_detect.png"
            cv2.imwrite(str(target), cv2.cvtColor(annotate(frame, regions), cv2.COLOR_RGB2BGR))
    bar.close()
    if failures:
        print(f"teachbot detect: {failures} input(s) could not be read", file=sys.stderr)
    return 1 if failures else 0
