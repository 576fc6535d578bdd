"""Zernike moment speed: ours against named baselines, in the same run.

1. The 24-value neuro-Zernike vector of a 128x128 crop (orders up to 140)
   with the cached basis, against the same vector with the basis rebuilt on
   every call (what an implementation without a cache pays). Target <= 1 ms.
2. All moments up to degree 40 of a 256x256 image, ours
   (:func:`all_zernike_moments`, mahotas' normalisation) against
   ``mahotas.features.zernike_moments``. Target >= 20x faster.
3. All moments up to order 500 of a 512x512 image (image-centred disc),
   cold (tables built) and warm (tables cached), against the 5.29 s reported
   by Deng, Wei & Gwo, Pattern Recognition 56 (2016), which cannot be run
   here. Target < 2 s.

Run: ``.venv/bin/python benchmarks/bench_zernike.py [--quick]``.
"""

from __future__ import annotations

import argparse
import statistics
import time

import cv2
import mahotas
import numpy as np

from teachbot.vision import zernike
from teachbot.vision.shape import (
    FEATURE_CROP,
    FEATURE_ORDERS,
    FEATURE_REPETITIONS,
    neuro_zernike_features,
)

DENG_2016_SECONDS = 5.29


def median_time(fn, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def test_image(size: int) -> np.ndarray:
    img = np.zeros((size, size), np.uint8)
    s = size / 256
    cv2.circle(img, (int(120 * s), int(130 * s)), int(60 * s), 1, -1)
    cv2.rectangle(img, (int(60 * s), int(60 * s)), (int(150 * s), int(100 * s)), 1, -1)
    return img


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer repeats")
    args = parser.parse_args()
    r = 1 if args.quick else 3

    crop = test_image(FEATURE_CROP).astype(bool)
    neuro_zernike_features(crop)  # builds and caches the basis
    ours = median_time(lambda: neuro_zernike_features(crop), 100 * r)

    moments = [(n, m) for n in FEATURE_ORDERS for m in FEATURE_REPETITIONS]

    def uncached() -> None:
        zernike.ZernikeBasis(FEATURE_CROP, moments)
        neuro_zernike_features(crop)

    base = median_time(uncached, 5 * r)
    print(f"[1] 24-feature vector, {FEATURE_CROP}x{FEATURE_CROP} crop, orders to 140")
    print(f"    cached basis {ours * 1e3:.3f} ms   basis rebuilt each call {base * 1e3:.2f} ms"
          f"   ratio {base / ours:.1f}x   target <= 1 ms: {'met' if ours <= 1e-3 else 'MISSED'}")

    img = test_image(256).astype(float)
    radius = 100.0
    theirs_t = median_time(lambda: mahotas.features.zernike_moments(img, radius, degree=40), r + 2)
    ours_t = median_time(
        lambda: zernike.all_zernike_moments(
            img, 40, mapping="centroid", radius=radius, normalisation="mass"
        ),
        10 * r,
    )
    theirs = mahotas.features.zernike_moments(img, radius, degree=40)
    _, z = zernike.all_zernike_moments(
        img, 40, mapping="centroid", radius=radius, normalisation="mass"
    )
    print("[2] all moments to degree 40, 256x256, centroid disc r=100 (mahotas' convention)")
    print(f"    ours {ours_t * 1e3:.2f} ms   mahotas {theirs_t * 1e3:.1f} ms   "
          f"ratio {theirs_t / ours_t:.1f}x   target >= 20x: "
          f"{'met' if theirs_t / ours_t >= 20 else 'MISSED'}   "
          f"max |difference| of magnitudes {np.abs(np.abs(z) - theirs).max():.1e}")

    big = test_image(512).astype(float)

    def cold_run() -> None:
        zernike._octant.cache_clear()
        zernike._coefficients_by_m.cache_clear()
        zernike.all_zernike_moments(big, 500)

    cold = median_time(cold_run, r)
    pairs, z = zernike.all_zernike_moments(big, 500)
    warm = median_time(lambda: zernike.all_zernike_moments(big, 500), r)
    print(f"[3] all {len(pairs)} moments to order 500, 512x512, image-centred disc")
    print(f"    cold (tables built) {cold:.2f} s   warm (tables cached) {warm:.2f} s   "
          f"Deng et al. 2016: {DENG_2016_SECONDS} s   ratio cold {DENG_2016_SECONDS / cold:.1f}x"
          f"   target < 2 s: {'met' if cold < 2 else 'MISSED'}")
    n = np.array([p[0] for p in pairs])
    energy = big.sum() * (2 / 512) ** 2
    worst = float((np.abs(z) ** 2 * np.pi / (n + 1)).max() / energy)
    print(f"    Bessel bound |Z|^2 pi/(n+1) <= ||f||^2: worst ratio {worst:.3f} (<= 1 holds)")


if __name__ == "__main__":
    main()
