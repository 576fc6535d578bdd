"""Vision speed: colour-first extraction and edge operators at 640x480, one core.

Baselines in the same run:
* "bare OpenCV": the OpenCV calls the extraction is made of (cvtColor,
  inRange, open, close, findContours, boundingRect, moments), with none of
  our bookkeeping (crops, colour votes, holes, children);
* plain ``cv2.Sobel`` + magnitude + threshold, plain ``cv2.Canny``;
* seed 000 Table 2 (fuzzy Sobel 48.8 s / 72.6 s, Sobel 0.105 s / 0.204 s,
  colour 0.109 s / 0.110 s per image, one / four objects).

Prints medians of repeated runs and ratios.
"""

from __future__ import annotations

import platform
import statistics
import time

import cv2
import numpy as np

from teachbot.vision.edges import canny_edges, fuzzy_sobel_edges, sobel_edges
from teachbot.vision.segment import extract_regions
from teachbot.vision.synthetic import synthetic_scene

SEED_TABLE_2 = {  # seconds per image: (one object, four objects)
    "fuzzy sobel": (48.8273, 72.5782),
    "sobel": (0.1049, 0.2035),
    "colour extraction": (0.1090, 0.1099),
}


def median_ms(fn, arg, *, repeats: int = 7, number: int = 30) -> float:
    fn(arg)
    runs = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(number):
            fn(arg)
        runs.append((time.perf_counter() - t0) / number)
    return 1000.0 * statistics.median(runs)


def bare_extraction(rgb: np.ndarray) -> list:
    hsv = cv2.cvtColor(rgb, cv2.COLOR_RGB2HSV_FULL)
    mask = cv2.inRange(hsv, (0, 77, 52), (255, 255, 255))
    k = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (5, 5))
    mask = cv2.morphologyEx(cv2.morphologyEx(mask, cv2.MORPH_OPEN, k), cv2.MORPH_CLOSE, k)
    contours, _ = cv2.findContours(mask, cv2.RETR_TREE, cv2.CHAIN_APPROX_SIMPLE)
    return [(cv2.boundingRect(c), cv2.moments(c)) for c in contours if cv2.contourArea(c) >= 154]


def bare_sobel(rgb: np.ndarray) -> np.ndarray:
    g = cv2.cvtColor(rgb, cv2.COLOR_RGB2GRAY)
    mag = cv2.magnitude(cv2.Sobel(g, cv2.CV_32F, 1, 0), cv2.Sobel(g, cv2.CV_32F, 0, 1))
    return mag > 100


def bare_canny(rgb: np.ndarray) -> np.ndarray:
    g = cv2.GaussianBlur(cv2.cvtColor(rgb, cv2.COLOR_RGB2GRAY), (0, 0), 1.0)
    return cv2.Canny(g, 40, 100)


def main() -> None:
    cv2.setNumThreads(1)
    print(f"machine: {platform.machine()} {platform.processor() or ''}, "
          f"python {platform.python_version()}, opencv {cv2.__version__}, one thread")
    print(f"{'operation':24s} {'objects':>7s} {'ours ms':>8s} {'baseline ms':>12s} "
          f"{'ours/base':>9s} {'seed s':>8s} {'seed/ours':>10s}")
    for n_obj, col in ((1, 0), (4, 1)):
        frame, objects = synthetic_scene(seed=11 + n_obj, n_objects=n_obj)
        assert len(extract_regions(frame)) == len(objects), "benchmark scene not understood"
        rows = [
            ("colour extraction", extract_regions, bare_extraction, "colour extraction"),
            ("sobel", sobel_edges, bare_sobel, "sobel"),
            ("fuzzy sobel", fuzzy_sobel_edges, bare_sobel, "fuzzy sobel"),
            ("canny (th1=0.4 th2)", canny_edges, bare_canny, None),
        ]
        for name, ours, base, seed_key in rows:
            o = median_ms(ours, frame)
            b = median_ms(base, frame)
            seed = SEED_TABLE_2[seed_key][col] if seed_key else None
            seed_txt = f"{seed:8.4f} {1000 * seed / o:10.0f}x" if seed else f"{'-':>8s} {'-':>10s}"
            print(f"{name:24s} {n_obj:7d} {o:8.3f} {b:12.3f} {o / b:9.2f} {seed_txt}")


if __name__ == "__main__":
    main()
