"""Speed of the whole ``teachbot detect`` command on video against bare OpenCV (issue 13).

A 300-frame 640x480 video (mp4v) is written to a temporary folder, from the
shared fruit photos when the data folder has them (scaled to 640x480, each
shown for a few frames), else from seeded synthetic scenes. Then, in the same
run and interleaved so that both see the same machine load, each of these runs
as a fresh process with its output to /dev/null:

* **bare OpenCV**: a short script doing the same colour work per frame, and
  nothing else: read the frame, BGR -> HSV (full-range hue), one ``inRange``
  per chromatic colour of the table (red in two ranges), opening and closing
  with the same kernel, ``findContours``, ``boundingRect`` and area of each
  contour, one printed line per region;
* ``teachbot detect VIDEO --no-shapes --json``;
* ``teachbot detect VIDEO --json`` (with shape recognition, the default);
* ``teachbot detect VIDEO --mode photo --no-shapes --json`` (for the record).

CPU time is user + system of the child process (``os.wait4``), steadier than
wall time on a shared machine; both are printed as medians over ``--repeats``
runs, with the ratios to the bare run. The goals of issue 13: <= 1.3x without
shapes, <= 1.6x with shapes. Start-up is part of every run (a person runs the
command, not a library call); it is also measured alone (the same commands on
a 1-frame video) and the per-frame figures without it are printed too.

Shape recognition per region is measured in-process as ``teachbot detect``
calls it (``label_shapes`` on each frame's regions), CPU time per region.

Run: ``.venv/bin/python benchmarks/bench_detect.py [--repeats N] [--frames N]``.
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

from teachbot.config import Settings

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT.parent / "shared" / "data" / "fruit-detection-voc"
GOALS = {"detect --no-shapes": 1.3, "detect (shapes)": 1.6}

#: The bare script: the colour work of colour-first extraction and nothing more.
#: Bounds are those of teachbot.vision.colour (S >= 0.30, V >= 0.20, full-range
#: hue); the kernel is the one extract_regions uses at 640x480 (5x5 ellipse); the
#: smallest region is the settings' default (vision.min_area_fraction, 154 px).
BARE = r"""
import sys, cv2
cv2.setNumThreads(1)
MIN_AREA = float(sys.argv[2])
HUES = [("red", 235, 255), ("red", 0, 10), ("orange", 11, 28), ("yellow", 29, 49),
        ("green", 50, 106), ("cyan", 107, 149), ("blue", 150, 191), ("magenta", 192, 234)]
k = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (5, 5))
cap = cv2.VideoCapture(sys.argv[1])
i = 0
out = []
while True:
    ok, bgr = cap.read()
    if not ok:
        break
    hsv = cv2.cvtColor(bgr, cv2.COLOR_BGR2HSV_FULL)
    min_area = MIN_AREA * bgr.shape[0] * bgr.shape[1]
    for name, lo, hi in HUES:
        mask = cv2.inRange(hsv, (lo, 77, 52), (hi, 255, 255))
        mask = cv2.morphologyEx(cv2.morphologyEx(mask, cv2.MORPH_OPEN, k), cv2.MORPH_CLOSE, k)
        contours, _ = cv2.findContours(mask, cv2.RETR_TREE, cv2.CHAIN_APPROX_SIMPLE)
        for c in contours:
            a = cv2.contourArea(c)
            if a >= min_area:
                x, y, w, h = cv2.boundingRect(c)
                out.append(f"{i} {x} {y} {w} {h} {a} {name}")
    i += 1
print("\n".join(out))
"""


@dataclass(frozen=True)
class Run:
    wall_s: float
    cpu_s: float


def make_video(path: Path, frames: int, *, hold: int = 5) -> str:
    """Write ``frames`` 640x480 frames to ``path``; returns where they came from."""
    writer = cv2.VideoWriter(str(path), cv2.VideoWriter.fourcc(*"mp4v"), 25.0, (640, 480))
    if not writer.isOpened():
        raise RuntimeError(f"OpenCV cannot write mp4v video to {path}")
    photos = sorted(DATA.glob("train/*.jpg")) if DATA.is_dir() else []
    source = f"{len(photos)} fruit photos" if photos else "synthetic scenes"
    for i in range(frames):
        if photos:
            bgr = cv2.imread(str(photos[(i // hold) % len(photos)]))
            bgr = cv2.resize(bgr, (640, 480), interpolation=cv2.INTER_AREA)
        else:
            from teachbot.vision.synthetic import synthetic_scene

            rgb, _ = synthetic_scene(seed=i // hold, n_objects=4)
            bgr = cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR)
        writer.write(bgr)
    writer.release()
    return source


def timed(argv: list[str]) -> Run:
    """Wall and CPU (user + system) time of one child process, output discarded."""
    env = {**os.environ, "OMP_NUM_THREADS": "1", "OPENCV_FOR_THREADS_NUM": "1"}
    t0 = time.perf_counter()
    proc = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=env)
    _pid, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - t0
    err = proc.stderr.read().decode(errors="replace") if proc.stderr else ""
    if os.waitstatus_to_exitcode(status) != 0:
        raise RuntimeError(f"{' '.join(argv)} failed: {err[-500:]}")
    return Run(wall, usage.ru_utime + usage.ru_stime)


def commands(video: Path, photo: bool = True) -> dict[str, list[str]]:
    py = sys.executable
    detect = [py, "-m", "teachbot.interfaces.cli", "detect", str(video), "--json"]
    cmds = {
        "bare OpenCV": [py, "-c", BARE, str(video), str(Settings().vision.min_area_fraction)],
        "detect --no-shapes": [*detect, "--no-shapes"],
        "detect (shapes)": detect,
        "detect --mode photo --no-shapes": [*detect, "--mode", "photo", "--no-shapes"],
    }
    if not photo:
        del cmds["detect --mode photo --no-shapes"]
    return cmds


def measure(video: Path, repeats: int, photo: bool = True) -> dict[str, Run]:
    cmds = commands(video, photo)
    runs: dict[str, list[Run]] = {name: [] for name in cmds}
    for _ in range(repeats):  # interleaved: every command sees the same load
        for name, argv in cmds.items():
            runs[name].append(timed(argv))
    return {
        name: Run(statistics.median(r.wall_s for r in rs), statistics.median(r.cpu_s for r in rs))
        for name, rs in runs.items()
    }


def shape_ms_per_region(video: Path, frames: int = 60) -> tuple[float, int]:
    """CPU ms per region of ``label_shapes`` on the regions ``detect`` finds."""
    from teachbot.vision.segment import extract_regions
    from teachbot.vision.shape import label_shapes

    cap = cv2.VideoCapture(str(video))
    per_frame = []
    for _ in range(frames):
        ok, bgr = cap.read()
        if not ok:
            break
        per_frame.append(extract_regions(cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB),
                                         min_area_fraction=Settings().vision.min_area_fraction))
    cap.release()
    label_shapes(per_frame[0])  # the model is read once, outside the timing
    n = sum(len(r) for r in per_frame)
    t0 = time.process_time()
    for regions in per_frame:
        for r in regions:
            r.shape = None
        label_shapes(regions)
    return 1000.0 * (time.process_time() - t0) / max(1, n), n


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--frames", type=int, default=300)
    parser.add_argument("--no-photo", action="store_true", help="skip the photo-mode run")
    parser.add_argument("--hold", type=int, default=5,
                        help="frames each photo is shown for (default 5; 1: every frame new)")
    args = parser.parse_args()
    cv2.setNumThreads(1)
    with tempfile.TemporaryDirectory() as tmp:
        video = Path(tmp) / "frames.mp4"
        one = Path(tmp) / "one.mp4"
        source = make_video(video, args.frames, hold=max(1, args.hold))
        make_video(one, 1)
        print(f"# {platform.machine()} {os.cpu_count()} cores, Python {platform.python_version()},"
              f" OpenCV {cv2.__version__}; {args.frames} frames 640x480 from {source}, each "
              f"shown for {max(1, args.hold)} frame(s); median of {args.repeats} runs")
        full = measure(video, args.repeats, not args.no_photo)
        start = measure(one, args.repeats, not args.no_photo)
        shape_ms, n_regions = shape_ms_per_region(video)
    base, base0 = full["bare OpenCV"], start["bare OpenCV"]
    print(f"{'command':34s} {'wall s':>7s} {'cpu s':>7s} {'wall x':>7s} {'cpu x':>7s} "
          f"{'start cpu s':>11s} {'cpu ms/frame':>12s} {'frame x':>8s} {'goal':>5s}")
    for name, r in full.items():
        s = start[name]
        per_frame = 1000.0 * (r.cpu_s - s.cpu_s) / max(1, args.frames - 1)
        base_frame = 1000.0 * (base.cpu_s - base0.cpu_s) / max(1, args.frames - 1)
        goal = GOALS.get(name)
        print(f"{name:34s} {r.wall_s:7.2f} {r.cpu_s:7.2f} {r.wall_s / base.wall_s:7.2f} "
              f"{r.cpu_s / base.cpu_s:7.2f} {s.cpu_s:11.2f} {per_frame:12.2f} "
              f"{per_frame / max(base_frame, 1e-9):8.2f} {goal if goal else '-':>5}")
    print(f"shape recognition: {shape_ms:.3f} ms CPU per region over {n_regions} regions "
          "(goal <= 0.3)")
    return 0


if __name__ == "__main__":
    np.seterr(all="ignore")
    raise SystemExit(main())
