"""Rule-based shape classifiers (no training): contour, Hough and Harris rules.

The rows "Hough Transform" and "Harris Corner Detection" of seed 000 Table 3,
and fast rules on the outer contour.
"""

from __future__ import annotations

from collections.abc import Sequence

import cv2
import numpy as np

from teachbot.vision.shape_classifier import ShapeClassifier
from teachbot.vision.shape_hough import harris_corners, hough_features
from teachbot.vision.shape_masks import prepare_mask


class ContourShapeClassifier(ShapeClassifier):
    """Fast rules on the outer contour: polygon vertices, circularity, solidity.

    ``solidity = area / hull area`` below 0.85 (stars, crosses, L shapes) is
    ``other``; circularity ``4 pi A / P^2`` of the hull above 0.86 with more
    than 6 polygon vertices is a circle; otherwise 3 or 4 vertices of the
    approximated hull (tolerance 4 % of its perimeter) give triangle or
    quadrilateral. The confidence is how well the chosen model fits.
    """

    name = "contour"

    def predict_one(self, mask: np.ndarray) -> tuple[str, float]:
        filled = prepare_mask(mask)
        contours, _ = cv2.findContours(filled, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)
        contour = max(contours, key=cv2.contourArea)
        area = cv2.contourArea(contour)
        hull = cv2.convexHull(contour)
        hull_area = cv2.contourArea(hull)
        if area < 4 or hull_area <= 0:
            return "other", 0.0
        solidity = area / hull_area
        perimeter = cv2.arcLength(hull, True)
        circularity = 4 * np.pi * hull_area / perimeter**2
        poly = cv2.approxPolyDP(hull, 0.04 * perimeter, True)
        vertices = len(poly)
        if solidity < 0.85:
            return "other", float(np.clip((0.85 - solidity) / 0.2 + 0.6, 0, 1))
        if circularity > 0.86 and vertices > 4:
            return "circle", float(np.clip((circularity - 0.80) / 0.12, 0, 1))
        if vertices in (3, 4):
            fit = cv2.contourArea(poly) / hull_area
            label = "triangle" if vertices == 3 else "quadrilateral"
            return label, float(np.clip(1 - abs(1 - fit) * 2, 0.6, 1))
        return "other", 0.7

    def predict_learned(self, masks: Sequence[np.ndarray]) -> list[tuple[str, float]]:
        return [self.predict_one(m) for m in masks]


class HoughShapeClassifier(ShapeClassifier):
    """Rules on the Hough transform (seed 000 Table 3 "Hough Transform").

    A circle when at least 70 % of the edge pixels lie on the Hough circle;
    otherwise the number of distinct strong lines (votes >= 8 % of the edge
    pixels): 3 -> triangle, 4 -> quadrilateral, else other.
    """

    name = "hough"

    def predict_one(self, mask: np.ndarray) -> tuple[str, float]:
        f = hough_features(mask)
        fit, strong = f[0], int(f[2])
        if fit >= 0.7:
            return "circle", float(min(1.0, fit + 0.1))
        if strong == 3:
            return "triangle", float(np.clip(1.5 * f[1 + 5 + 2] / 0.2, 0.6, 1.0))
        if strong == 4:
            return "quadrilateral", float(np.clip(1.5 * f[1 + 5 + 3] / 0.15, 0.6, 1.0))
        return "other", 0.6

    def predict_learned(self, masks: Sequence[np.ndarray]) -> list[tuple[str, float]]:
        return [self.predict_one(m) for m in masks]


class HarrisShapeClassifier(ShapeClassifier):
    """Rules on Harris corners (seed 000 Table 3 "Harris Corner Detection").

    Corners are blobs of (smoothed) response above 20 % of the peak: 0-1 or
    more than 6 -> circle (a smooth rim has no dominant corners), 3 ->
    triangle, 4 -> quadrilateral, else other.
    """

    name = "harris"

    def predict_one(self, mask: np.ndarray) -> tuple[str, float]:
        n = len(harris_corners(mask, 0.2))
        if n <= 1 or n > 6:
            return "circle", 0.7
        if n == 3:
            return "triangle", 0.9
        if n == 4:
            return "quadrilateral", 0.9
        return "other", 0.6

    def predict_learned(self, masks: Sequence[np.ndarray]) -> list[tuple[str, float]]:
        return [self.predict_one(m) for m in masks]
