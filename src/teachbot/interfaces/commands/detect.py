"""``teachbot detect``: find coloured objects in images, folders or videos."""

from __future__ import annotations

import argparse
import json
import os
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
from teachbot.vision.image import read_image_scaled
from teachbot.vision.segment import extract_regions

#: Photos with a longer side beyond this are shrunk for detection (a 24-megapixel
#: photo is 6000 px wide); boxes are reported in the photo's own pixels.
DETECT_MAX_SIDE = 2048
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
    p.add_argument("--out", metavar="DIR", help="write annotated images (boxes, contours, labels) "
                   "as DIR/<path under the input folder>/<name>_<ext>[_<frame>]_detect.png")
    p.add_argument("--json", action="store_true", help="print JSON lines instead of a table")
    p.add_argument("--denoise", action="store_true", help="median-filter frames first")
    p.add_argument("--no-shapes", action="store_true", help="skip shape recognition")
    p.set_defaults(func=run)


def _expand(inputs: list[str]) -> list[Path]:
    return [path for path, _rel in _expand_with_names(inputs)]


def _expand_with_names(inputs: list[str]) -> list[tuple[Path, Path]]:
    """Each input file with the relative path its outputs are named after: a file
    found in a folder keeps its place under that folder, so ``x/pic.png`` and
    ``y/pic.png`` do not write over each other."""
    out: list[tuple[Path, Path]] = []
    for raw in inputs:
        p = Path(raw)
        if p.is_dir():
            found = sorted(q for q in p.rglob("*") if q.suffix.lower() in IMAGE_SUFFIXES)
            out.extend((q, q.relative_to(p)) for q in found)
        else:
            out.append((p, Path(p.name)))
    return out


def output_name(relative: Path, frame: int | None, used: set[Path]) -> Path:
    """A unique annotated-image path (relative to ``--out``) for one input frame.

    The input's suffix is kept in the name (``pic.png`` and ``pic.jpg`` differ),
    a video frame adds its number, and a clash with an earlier output adds a count.
    """
    suffix = relative.suffix.lower().lstrip(".")
    stem = relative.stem + (f"_{suffix}" if suffix else "") + (
        f"_{frame:06d}" if frame is not None else "")
    candidate = relative.with_name(f"{stem}_detect.png")
    n = 1
    while candidate in used:
        n += 1
        candidate = relative.with_name(f"{stem}_{n}_detect.png")
    used.add(candidate)
    return candidate


def _check_out_dir(out_dir: Path) -> str | None:
    """Why annotated images cannot be written to ``out_dir``, or None when they can."""
    if out_dir.exists() and not out_dir.is_dir():
        return f"--out {out_dir}: this is a file, not a folder"
    try:
        out_dir.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        return f"--out {out_dir}: cannot create this folder ({exc.strerror or exc})"
    if not os.access(out_dir, os.W_OK | os.X_OK):
        return f"--out {out_dir}: this folder is not writable"
    return None


def _video_length(path: Path) -> int:
    cap = cv2.VideoCapture(str(path))
    n = int(cap.get(cv2.CAP_PROP_FRAME_COUNT)) if cap.isOpened() else 0
    cap.release()
    return max(n, 0)


def iter_frames(paths: list[Path]) -> Iterator[tuple[str, np.ndarray | None, str | None]]:
    """Yield ``(name, rgb, error)`` for every frame of every input."""
    for name, rgb, error, _path, _frame, _scale in iter_numbered_frames(paths):
        yield name, rgb, error


def iter_numbered_frames(
    paths: list[Path],
) -> Iterator[tuple[str, np.ndarray | None, str | None, Path, int | None, float]]:
    """Yield ``(name, rgb, error, path, frame, scale)``: ``frame`` is None for a still
    image, ``scale`` maps the frame's pixels to the file's (a shrunk photo)."""
    for path in paths:
        if path.suffix.lower() in VIDEO_SUFFIXES:
            if not path.is_file():
                yield str(path), None, f"{path}: no such video file", path, None, 1.0
                continue
            cap = cv2.VideoCapture(str(path))
            if not cap.isOpened():
                yield (str(path), None, f"{path}: cannot open video (mp4v, MJPG ... accepted)",
                       path, None, 1.0)
                continue
            i = 0
            while True:
                ok, bgr = cap.read()
                if not ok:
                    break
                yield f"{path}#{i}", cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB), None, path, i, 1.0
                i += 1
            cap.release()
            if i == 0:
                yield str(path), None, f"{path}: the video has no readable frames", path, None, 1.0
            continue
        try:
            rgb, factor = read_image_scaled(path, max_side=DETECT_MAX_SIDE)
            yield str(path), rgb, None, path, None, factor
        except ValueError as exc:
            yield str(path), None, str(exc), path, None, 1.0


def region_record(name: str, index: int, r: Region, scale: float = 1.0) -> dict:
    """One region as JSON; ``scale`` maps the detection frame's pixels to the file's."""
    return {
        "file": name,
        "index": index,
        "bbox": [round(v * scale) for v in r.bbox],
        "centroid": [round(r.centroid[0] * scale, 2), round(r.centroid[1] * scale, 2)],
        "area": round(r.area * scale * scale, 1) if scale != 1.0 else r.area,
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
    named = _expand_with_names(args.inputs)
    paths = [path for path, _rel in named]
    relative_of = dict(named)
    if not paths:
        print("teachbot detect: no images found in the given inputs", file=sys.stderr)
        return 1
    out_dir = Path(args.out) if args.out else None
    if out_dir:  # before any work: an output that cannot be written is said at once
        problem = _check_out_dir(out_dir)
        if problem:
            print(f"teachbot detect: {problem}", file=sys.stderr)
            return 2
    total = sum(_video_length(p) if p.suffix.lower() in VIDEO_SUFFIXES else 1 for p in paths)
    used: set[Path] = set()
    failures = 0
    written = 0
    if not args.json:
        print(
            f"{'file':40s} {'#':>2s} {'x':>5s} {'y':>5s} {'w':>5s} {'h':>5s} "
            f"{'cx':>7s} {'cy':>7s} {'area':>8s} {'colour':8s} {'conf':>5s} shape"
        )
    bar = tqdm(total=total or None, unit="frame", file=sys.stderr, disable=None, desc="detect")
    for name, rgb, error, path, frame_index, scale in iter_numbered_frames(paths):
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
            rec = region_record(name, i, r, scale)
            if args.json:
                print(json.dumps(rec), flush=False)
            else:
                x, y, w, h = rec["bbox"]
                shape = f"{r.shape} {r.shape_confidence:.2f}" if r.shape else "-"
                print(
                    f"{name[-40:]:40s} {i:2d} {x:5d} {y:5d} {w:5d} {h:5d} "
                    f"{rec['centroid'][0]:7.1f} {rec['centroid'][1]:7.1f} {rec['area']:8.0f} "
                    f"{r.colour:8s} {r.colour_confidence:5.2f} {shape}"
                )
        if not regions and not args.json:
            print(f"{name[-40:]:40s}  - no objects found")
        if out_dir:
            target = out_dir / output_name(relative_of.get(path, Path(path.name)), frame_index,
                                           used)
            try:
                target.parent.mkdir(parents=True, exist_ok=True)
                ok = cv2.imwrite(str(target), cv2.cvtColor(annotate(frame, regions),
                                                           cv2.COLOR_RGB2BGR))
            except (OSError, cv2.error) as exc:
                ok, why = False, str(exc)
            else:
                why = "OpenCV could not write it"
            if ok:
                written += 1
            else:
                failures += 1
                tqdm.write(f"teachbot detect: {target}: not written ({why})", file=sys.stderr)
    bar.close()
    if out_dir:
        print(f"teachbot detect: {written} annotated image(s) in {out_dir}", file=sys.stderr)
    if failures:
        print(f"teachbot detect: {failures} input(s) could not be read or written",
              file=sys.stderr)
    return 1 if failures else 0
