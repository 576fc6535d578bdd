"""``teachbot detect``: find coloured objects in images, folders or videos."""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from teachbot.config import Settings
from teachbot.interfaces.lazy import LazyChoices

if TYPE_CHECKING:
    from teachbot.agent.detection import DetectParams, Frame, ShapeCache

# Light at import (the parser of every command is built for ``teachbot --help``):
# the vision work lives in teachbot.agent.detection, imported when detect runs.


def _colour_choices() -> tuple[str, ...]:
    from teachbot.agent.detection import COLOUR_NAMES

    return (*COLOUR_NAMES, "any")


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
        choices=LazyChoices(_colour_choices),
        metavar="NAME",
        help="only objects of this colour (%(choices)s); "
        "default: all chromatic objects; 'any': all that is not black",
    )
    p.add_argument("--out", metavar="DIR", help="write annotated images (boxes, contours, labels) "
                   "as DIR/<path under the input folder>/<name>_<ext>[_<frame>]_detect.png")
    p.add_argument("--json", action="store_true", help="print JSON lines instead of a table")
    p.add_argument("--denoise", action="store_true", help="median-filter frames first")
    p.add_argument("--no-shapes", action="store_true", help="skip shape recognition")
    p.add_argument("--mode", choices=["colour", "photo"], default="colour",
                   help="colour: the seeds' colour-first extraction (default, fast); photo: "
                   "for real photos, colour cut by edges with a region scorer (slower, far "
                   "fewer fragments; chromatic colours only)")
    p.set_defaults(func=run)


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


class _NoBar:
    """The progress bar where tqdm would show none (stderr not a terminal)."""

    def update(self, n: int = 1) -> None:
        pass

    def write(self, message: str) -> None:
        print(message, file=sys.stderr)

    def close(self) -> None:
        pass


class _Bar(_NoBar):
    """tqdm's bar; messages are written above it."""

    def __init__(self, total: int) -> None:
        from tqdm import tqdm

        self._tqdm = tqdm
        self._bar = tqdm(total=total or None, unit="frame", file=sys.stderr, desc="detect")

    def update(self, n: int = 1) -> None:
        self._bar.update(n)

    def write(self, message: str) -> None:
        self._tqdm.write(message, file=sys.stderr)

    def close(self) -> None:
        self._bar.close()


def _progress(total: int) -> _NoBar:
    """tqdm's bar on a terminal; on a pipe or file, where tqdm draws nothing, tqdm
    is not even imported (a twentieth of a second of start-up)."""
    return _Bar(total) if sys.stderr.isatty() else _NoBar()


def run(args: argparse.Namespace, settings: Settings) -> int:
    from teachbot.agent.detection import (
        VIDEO_SUFFIXES,
        DetectParams,
        ShapeCache,
        expand_inputs,
        iter_numbered_frames,
        video_length,
    )

    named = expand_inputs(args.inputs)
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
    try:
        params = DetectParams(colour=args.colour, denoise=args.denoise,
                              shapes=not args.no_shapes,
                              median_ksize=settings.vision.median_ksize,
                              min_area_fraction=settings.vision.min_area_fraction,
                              mode=getattr(args, "mode", "colour"))
    except ValueError as exc:
        print(f"teachbot detect: {exc}", file=sys.stderr)
        return 2
    total = sum(video_length(p) if p.suffix.lower() in VIDEO_SUFFIXES else 1 for p in paths)
    shapes = ShapeCache()  # a mask seen in an earlier frame is not classified again
    used: set[Path] = set()
    failures = 0
    written = 0
    if not args.json:
        print(
            f"{'file':40s} {'#':>2s} {'x':>5s} {'y':>5s} {'w':>5s} {'h':>5s} "
            f"{'cx':>7s} {'cy':>7s} {'area':>8s} {'colour':8s} {'conf':>5s} shape"
        )
    bar = _progress(total)
    for item in iter_numbered_frames(paths):
        bar.update(1)
        if item.error is not None:
            failures += 1
            bar.write(f"teachbot detect: {item.error}")
            continue
        target = (out_dir / output_name(relative_of.get(item.path, Path(item.path.name)),
                                        item.index, used) if out_dir else None)
        why = _detect_frame(item, params, args.json, target, shapes)
        if target is not None:
            if why is None:
                written += 1
            else:
                failures += 1
                bar.write(f"teachbot detect: {target}: not written ({why})")
    bar.close()
    if out_dir:
        print(f"teachbot detect: {written} annotated image(s) in {out_dir}", file=sys.stderr)
    if failures:
        print(f"teachbot detect: {failures} input(s) could not be read or written",
              file=sys.stderr)
    return 1 if failures else 0


def _detect_frame(item: Frame, params: DetectParams, as_json: bool,
                  target: Path | None, shapes: ShapeCache | None = None) -> str | None:
    """Detect in one frame, print its regions, write its annotated image to ``target``;
    why the image was not written, or None."""
    from teachbot.agent.detection import detect_regions, region_record, write_annotated

    assert item.rgb is not None
    frame, regions = detect_regions(item.rgb, params, shapes)
    name = item.name
    for i, r in enumerate(regions):
        rec = region_record(name, i, r, item.scale)
        if as_json:
            print(json.dumps(rec), flush=False)
        else:
            x, y, w, h = rec["bbox"]
            shape = f"{r.shape} {r.shape_confidence:.2f}" if r.shape else "-"
            print(
                f"{name[-40:]:40s} {i:2d} {x:5d} {y:5d} {w:5d} {h:5d} "
                f"{rec['centroid'][0]:7.1f} {rec['centroid'][1]:7.1f} {rec['area']:8.0f} "
                f"{r.colour:8s} {r.colour_confidence:5.2f} {shape}"
            )
    if not regions and not as_json:
        print(f"{name[-40:]:40s}  - no objects found")
    return write_annotated(target, frame, regions) if target is not None else None
