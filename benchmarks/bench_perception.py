"""Perception speed: the RGB-D pipeline (:func:`teachbot.vision.rgbd.regions_from_rgbd`)
against the chromatic extraction (:func:`teachbot.vision.segment.extract_regions`)
on the simulator's head-camera frames, one thread.

Frames of seeded scenes (320x240, the simulator's default head camera) are
rendered once; then each pipeline runs on them repeatedly. Also split: the
point cloud, the RANSAC support plane and the kinds. Prints medians in ms per
frame and the objects each pipeline found against the ground truth count.
"""

from __future__ import annotations

import os
import platform
import statistics
import sys
import time

import cv2
import numpy as np

os.environ.setdefault("MUJOCO_GL", "osmesa")
os.environ.setdefault("PYOPENGL_PLATFORM", "osmesa")

SEEDS = range(100, 110)


def frames() -> list:
    from teachbot.robot.sim.scenes import random_scene
    from teachbot.robot.sim.world import SimWorld

    out = []
    for seed in SEEDS:
        with SimWorld(random_scene(seed)) as world:
            f = world.frame("scene", depth=True)
            n = len(world.truth.boxes("scene", min_pixels=30))
        out.append((f, n))
    return out


def median_ms(fn, items, *, repeats: int = 5) -> float:
    for it in items:
        fn(it)
    runs = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        for it in items:
            fn(it)
        runs.append((time.perf_counter() - t0) / len(items))
    return 1000.0 * statistics.median(runs)


def main() -> int:
    from teachbot.vision.depth import DepthParams, fit_support_plane, point_cloud
    from teachbot.vision.rgbd import regions_from_rgbd
    from teachbot.vision.segment import extract_regions

    cv2.setNumThreads(1)
    data = frames()
    fs = [f for f, _ in data]
    truth = sum(n for _, n in data)
    print(f"machine: {platform.machine()} {platform.processor() or ''}, python "
          f"{platform.python_version()}, opencv {cv2.__version__}, numpy {np.__version__}, "
          f"one OpenCV thread; {len(fs)} head-camera frames {fs[0].rgb.shape[1]}x"
          f"{fs[0].rgb.shape[0]}, seeds {SEEDS.start}-{SEEDS.stop - 1}, {truth} objects")

    def rgbd(f):
        return regions_from_rgbd(f.rgb, f.depth, f.intrinsics, f.pose)

    found_rgbd = sum(len(rgbd(f)) for f in fs)
    found_chroma = sum(len(extract_regions(f.rgb)) for f in fs)
    rows = [
        ("regions_from_rgbd (all)", median_ms(rgbd, fs), found_rgbd),
        ("  point cloud", median_ms(lambda f: point_cloud(f.depth, f.intrinsics, f.pose), fs),
         None),
        ("  + support plane", median_ms(lambda f: fit_support_plane(
            point_cloud(f.depth, f.intrinsics, f.pose), DepthParams()), fs), None),
        ("extract_regions (chromatic)", median_ms(lambda f: extract_regions(f.rgb), fs),
         found_chroma),
    ]
    print(f"{'pipeline':30s} {'ms/frame':>9s} {'regions':>8s}")
    for name, ms, found in rows:
        print(f"{name:30s} {ms:9.2f} {'' if found is None else found:>8}")
    ratio = rows[0][1] / rows[3][1]
    print(f"RGB-D / chromatic time: {ratio:.1f}x; objects in view (>= 30 px): {truth}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
