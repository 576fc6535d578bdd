"""Hough-line, Hough-circle and Harris-corner statistics of one object mask.

The features of seed 000 Table 3's "Hough Transform" and "Harris Corner
Detection" rows, and their learned variants (``neuro_hough``,
``neuro_harris``), computed on a 128-pixel canonical crop.
"""

from __future__ import annotations

import cv2
import numpy as np

from teachbot.vision.shape_masks import canonical_crop

_HOUGH_CROP = 128
_HOUGH_RADIUS = 0.85 * _HOUGH_CROP / 2


def _edges(mask: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    crop = canonical_crop(mask, _HOUGH_CROP, fill=0.85)
    binary = (crop > 0.5).astype(np.uint8) * 255
    return binary, cv2.Canny(binary, 50, 150)


def _distinct_lines(lines: np.ndarray | None, limit: int = 12) -> list[tuple[float, float]]:
    """Strongest Hough lines with near-duplicates (same side of the shape) removed."""
    kept: list[tuple[float, float]] = []
    if lines is None:
        return kept
    for rho, theta in lines[:, :2]:
        duplicate = False
        for r0, t0 in kept:
            dt = abs(theta - t0)
            same = dt < np.radians(12) and abs(rho - r0) < 12
            flipped = abs(dt - np.pi) < np.radians(12) and abs(rho + r0) < 12
            if same or flipped:
                duplicate = True
                break
        if not duplicate:
            kept.append((float(rho), float(theta)))
            if len(kept) >= limit:
                break
    return kept


def _circle_fit(edges: np.ndarray) -> float:
    """Share of edge pixels within 2 px of the best Hough circle near the crop centre."""
    ys, xs = np.nonzero(edges)
    if xs.size == 0:
        return 0.0
    circles = cv2.HoughCircles(
        edges,
        cv2.HOUGH_GRADIENT,
        dp=1,
        minDist=_HOUGH_CROP,
        param1=150,
        param2=10,
        minRadius=int(_HOUGH_RADIUS * 0.6),
        maxRadius=int(_HOUGH_RADIUS * 1.1),
    )
    if circles is None:
        return 0.0
    cx, cy, r = circles[0, 0]
    dist = np.abs(np.hypot(xs - cx, ys - cy) - r)
    return float((dist <= 2.0).mean())


def _hough_lines(edges: np.ndarray) -> tuple[list[tuple[float, float]], np.ndarray | None]:
    lines = cv2.HoughLinesWithAccumulator(edges, 1, np.pi / 180, 20)
    if lines is not None:
        # OpenCV 4 gives (N, 1, 3), OpenCV 5 (N, 3): rows (rho, theta, votes).
        lines = lines.reshape(-1, 3)
        lines = lines[np.argsort(-lines[:, 2], kind="stable")]
    return _distinct_lines(lines), lines


def hough_features(mask: np.ndarray) -> np.ndarray:
    """Hough statistics: circle fit, distinct-line counts by vote level, top votes, angles."""
    _, edges = _edges(mask)
    fit = _circle_fit(edges)
    distinct, lines = _hough_lines(edges)
    votes = np.zeros(8)
    counts = np.zeros(5)
    angle_hist = np.zeros(6)
    if lines is not None:
        edge_count = max(int(edges.sum() // 255), 1)
        strength = {}
        for rho, theta, acc in lines:
            key = min(distinct, key=lambda d: abs(d[0] - rho) + 40 * abs(d[1] - theta))
            strength[key] = max(strength.get(key, 0.0), float(acc))
        top = sorted(strength.values(), reverse=True)[:8]
        votes[: len(top)] = np.array(top) / edge_count
        for i, level in enumerate((0.05, 0.08, 0.12, 0.16, 0.22)):
            counts[i] = sum(1 for v in strength.values() if v / edge_count >= level)
        angles = [t for (_, t) in distinct[:4]]
        for i in range(len(angles)):
            for j in range(i + 1, len(angles)):
                d = abs(angles[i] - angles[j]) % np.pi
                d = min(d, np.pi - d)
                angle_hist[min(int(d / (np.pi / 2) * 6), 5)] += 1
    return np.concatenate([[fit], counts, votes, angle_hist])


def _harris_response(mask: np.ndarray) -> np.ndarray:
    binary, _ = _edges(mask)
    # Smoothing first: on a raw binary mask every stair step of a slanted
    # edge is a "corner".
    smooth = cv2.GaussianBlur(np.float32(binary) / 255.0, (0, 0), 2.0)
    return cv2.cornerHarris(smooth, 7, 3, 0.06)


def _corner_points(response: np.ndarray, level: float) -> np.ndarray:
    """Centres of blobs of response above ``level`` x peak, merged within 12 px."""
    peak = float(response.max())
    if peak <= 0:
        return np.zeros((0, 2))
    _, _, _, centres = cv2.connectedComponentsWithStats((response > level * peak).astype(np.uint8))
    kept: list[np.ndarray] = []
    for c in centres[1:]:
        if all(np.hypot(*(c - k)) > 12 for k in kept):
            kept.append(c)
    return np.array(kept).reshape(-1, 2)


def harris_corners(mask: np.ndarray, level: float) -> np.ndarray:
    """Harris corners of ``mask`` above ``level`` x the peak response, ``(N, 2)`` crop pixels."""
    return _corner_points(_harris_response(mask), level)


def harris_features(mask: np.ndarray) -> np.ndarray:
    """Harris statistics: corner counts at 5 response levels, angular gaps of corners."""
    response = _harris_response(mask)
    peak = float(response.max())
    counts = np.zeros(5)
    gaps = np.zeros(6)
    if peak > 0:
        for i, level in enumerate((0.05, 0.1, 0.2, 0.3, 0.5)):
            counts[i] = len(_corner_points(response, level))
        pts = _corner_points(response, 0.2) - (_HOUGH_CROP - 1) / 2
        if len(pts):
            ang = np.sort(np.arctan2(pts[:, 1], pts[:, 0]))
            gap = np.diff(np.concatenate([ang, ang[:1] + 2 * np.pi])) / (2 * np.pi)
            top = np.sort(gap)[::-1][:6]
            gaps[: len(top)] = top
    return np.concatenate([np.minimum(counts, 20) / 10.0, gaps])
