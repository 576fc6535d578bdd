"""Shape recognition cost per region: the default classifier against the seed's vector.

Issue 13 asks for shape recognition <= 0.3 ms per region in ``teachbot
detect``. Measured in the same run, one mask at a time as ``label_shapes``
calls it, CPU time (``time.process_time``) and wall time, median and p90 over
the masks:

1. the seed's neuro-Zernike vector alone (:func:`neuro_zernike_features`,
   features only, no decision): the baseline named by the brief;
2. the old default ``zernike_contour`` (that vector + 8 contour values -> MLP);
3. the default classifier (``default``: routing + its silhouette reader) on
   camera-like silhouettes, the regions ``detect`` labels;
4. the default on outline drawings (routing + ``drawn_contour``), for the
   record: drawings are not what ``detect`` sees.

Silhouettes: seeded synthetic masks (96 px and 200 px canvases, the sizes of
regions in a 640x480 frame); drawings: the synthetic stroke drawings.

Run: ``.venv/bin/python benchmarks/bench_shapes.py [--quick]``.
"""

from __future__ import annotations

import argparse
import dataclasses
import time
from collections.abc import Callable, Sequence

import numpy as np

from teachbot.vision.shape import load_models, neuro_zernike_features
from teachbot.vision.shape_data import (
    TRAINING_RANGES,
    synthetic_drawings,
    synthetic_shapes,
)

BUDGET_MS = 0.3


def per_mask(fn: Callable[[np.ndarray], object], masks: Sequence[np.ndarray], repeats: int):
    """Median and p90 CPU and wall milliseconds per mask."""
    for m in masks[:5]:
        fn(m)  # warm caches (basis, model)
    cpu, wall = [], []
    for _ in range(repeats):
        for m in masks:
            c0, w0 = time.process_time(), time.perf_counter()
            fn(m)
            cpu.append(time.process_time() - c0)
            wall.append(time.perf_counter() - w0)
    cpu_ms, wall_ms = 1e3 * np.array(cpu), 1e3 * np.array(wall)
    return {
        "cpu_median": float(np.median(cpu_ms)),
        "cpu_mean": float(cpu_ms.mean()),
        "wall_median": float(np.median(wall_ms)),
        "wall_p90": float(np.quantile(wall_ms, 0.9)),
    }


def silhouettes(n: int) -> list[np.ndarray]:
    filled = dataclasses.replace(TRAINING_RANGES, outline_probability=0.0)
    small, _ = synthetic_shapes(n, seed=7, size=96, ranges=filled)
    large, _ = synthetic_shapes(n, seed=8, size=200, ranges=filled)
    return small + large


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer masks and repeats")
    args = parser.parse_args()
    n, repeats = (10, 1) if args.quick else (40, 3)
    models = load_models()
    default = models["default"]
    sil = silhouettes(n)
    drawings, _ = synthetic_drawings(n, seed=7, camera_share=0.0)
    rows = {
        "seed neuro-Zernike vector alone": per_mask(neuro_zernike_features, sil, repeats),
        "old default zernike_contour": per_mask(
            lambda m: models["zernike_contour"].predict([m]), sil, repeats
        ),
        "default, silhouettes": per_mask(lambda m: default.predict([m]), sil, repeats),
        "default, outline drawings": per_mask(lambda m: default.predict([m]), drawings, repeats),
    }
    routed = sum(default.route(m)[0] is default.silhouette for m in sil)
    print(f"{len(sil)} silhouettes ({routed} routed to the silhouette reader), "
          f"{len(drawings)} drawings, {repeats} repeats; ms per mask")
    print(f"{'':34}{'CPU med':>9}{'CPU mean':>9}{'wall med':>9}{'wall p90':>9}")
    for name, r in rows.items():
        print(f"{name:34}{r['cpu_median']:>9.3f}{r['cpu_mean']:>9.3f}"
              f"{r['wall_median']:>9.3f}{r['wall_p90']:>9.3f}")
    base = rows["seed neuro-Zernike vector alone"]["cpu_median"]
    ours = rows["default, silhouettes"]["cpu_median"]
    print(f"default on silhouettes / seed vector alone (CPU median): {ours / base:.2f}x; "
          f"budget {BUDGET_MS} ms per region: {'met' if ours <= BUDGET_MS else 'MISSED'}")


if __name__ == "__main__":
    main()
