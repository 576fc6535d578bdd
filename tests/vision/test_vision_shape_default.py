"""The default shape classifier: silhouettes and outline drawings routed to their readers."""

from __future__ import annotations

import json

import cv2
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from teachbot.interfaces.cli import main
from teachbot.vision.drawing import ink_measures, is_silhouette, read_drawing
from teachbot.vision.shape import (
    DEFAULT_CLASSIFIER,
    SHAPE_LABELS,
    classify_mask,
    load_models,
    make_classifier,
    train_classifiers,
)
from teachbot.vision.shape_data import render_drawing, synthetic_drawings, synthetic_shapes
from teachbot.vision.shape_default import DefaultShapeConfig, RoutedShapeClassifier, build_default


def filled_square(side: int = 40) -> np.ndarray:
    mask = np.zeros((70, 70), np.uint8)
    cv2.rectangle(mask, (15, 15), (15 + side, 15 + side), 1, -1)
    return mask > 0


def drawn_triangle(gap: bool = True) -> np.ndarray:
    canvas = np.zeros((70, 70), np.uint8)
    cv2.polylines(canvas, [np.array([[10, 60], [60, 60], [35, 12]])], True, 1, 2)
    if gap:
        canvas[54:64, 30:36] = 0  # the pen did not meet
    return canvas > 0


def test_ink_measures_tell_a_silhouette_from_strokes():
    assert is_silhouette(filled_square())
    assert not is_silhouette(drawn_triangle())  # thin strokes, open
    ring = np.zeros((70, 70), np.uint8)
    cv2.circle(ring, (35, 35), 25, 1, 3)
    measured = ink_measures(ring > 0)
    assert measured.coverage < 0.5 and not measured.silhouette  # a closed outline
    pieces = filled_square(10)
    pieces[40:60, 40:45] = True  # a second stroke as large as the first
    pieces[5:25, 60:65] = True
    assert ink_measures(pieces).share < 0.8 and not is_silhouette(pieces)


def test_ink_measures_reject_bad_masks():
    with pytest.raises(ValueError, match="empty"):
        ink_measures(np.zeros((5, 5), bool))
    with pytest.raises(ValueError, match="2-D"):
        ink_measures(np.zeros((2, 2, 2), bool))


def test_the_default_is_the_routed_classifier_and_reads_both_kinds():
    assert DEFAULT_CLASSIFIER == "default"
    default = load_models()["default"]
    assert isinstance(default, RoutedShapeClassifier)
    config = DefaultShapeConfig()
    assert default.route(filled_square())[0] is default.silhouette
    assert default.route(drawn_triangle())[0] is default.drawing
    assert default.silhouette.name == config.silhouette
    assert classify_mask(filled_square())[0] == "square"
    assert classify_mask(drawn_triangle())[0] == "triangle"
    long_box = np.zeros((60, 100), bool)
    long_box[20:40, 10:90] = True
    assert classify_mask(long_box)[0] == "rectangle"


def test_an_open_spiral_circle_is_closed_by_its_hull_and_read_as_a_circle():
    # As ellipse.if5.0117: the pen ends outside its start, the ends miss by a wide gap.
    t = np.linspace(0.25 * np.pi, 2.05 * np.pi, 200)
    r = 25 * np.linspace(0.95, 1.1, t.size)
    pts = np.stack([35 + r * np.cos(t), 35 + r * np.sin(t)], axis=1)
    canvas = np.zeros((70, 70), np.uint8)
    cv2.polylines(canvas, [np.round(pts).astype(np.int32)], False, 1, 2)
    reading = read_drawing(canvas > 0)
    assert reading.hull_used  # not taken for a silhouette of its own stroke
    assert classify_mask(canvas > 0)[0] == "circle"


def test_missing_parts_are_named():
    models = load_models()
    del models["drawn_contour"]
    with pytest.raises(ValueError, match="drawn_contour"):
        build_default(models)
    with pytest.raises(ValueError, match="assembled"):
        make_classifier("default")


def test_training_the_default_trains_its_two_parts():
    masks, labels = synthetic_shapes(6, seed=2, size=64)
    drawn, drawn_labels = synthetic_drawings(6, seed=2)
    models = train_classifiers(masks + drawn, labels + drawn_labels, names=["default"])
    config = DefaultShapeConfig()
    assert set(models) == {"default", config.silhouette, config.drawing}
    out = models["default"].predict(masks[:5] + drawn[:5])
    assert all(label in SHAPE_LABELS and 0.0 <= conf <= 1.0 for label, conf in out)


def test_synthetic_circles_are_reproducible_and_round():
    a = render_drawing("circle", rng=np.random.default_rng(3))
    b = render_drawing("circle", rng=np.random.default_rng(3))
    assert np.array_equal(a, b)
    closed = read_drawing(a).filled
    contour, _ = cv2.findContours(closed, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)
    (_, (w, h), _) = cv2.minAreaRect(max(contour, key=cv2.contourArea))
    assert max(w, h) / min(w, h) < 1.5


@settings(max_examples=30, deadline=None)
@given(arrays(bool, st.tuples(st.integers(1, 60), st.integers(1, 60))))
def test_the_default_answers_any_mask_with_a_label(mask):
    if not mask.any():
        mask[0, 0] = True
    label, conf = classify_mask(mask)
    assert label in SHAPE_LABELS and 0.0 <= conf <= 1.0


def test_grouped_cv_of_the_default_routes_and_counts_every_mask(tmp_path, capsys):
    folder = tmp_path / "mixed"
    folder.mkdir()
    drawn, labels = synthetic_drawings(3, seed=4, camera_share=0.0)
    solid, solid_labels = synthetic_shapes(2, seed=4, size=64)
    rows = ["file,label,drawer"]
    masks = drawn + solid
    for i, (mask, label) in enumerate(zip(masks, labels + solid_labels, strict=True)):
        cv2.imwrite(str(folder / f"{i}.png"), np.where(mask, 0, 255).astype(np.uint8))
        rows.append(f"{i}.png,{label},p{i % 2}")
    (folder / "labels.csv").write_text("\n".join(rows) + "\n")
    code = main([
        "evaluate", "shapes", "--data", str(folder), "--cv-by", "drawer", "--cv-drawings", "3",
        "--train-synthetic", "3", "--classifiers", "default", "--json", "--quiet",
    ])
    assert code == 0
    report = json.loads(capsys.readouterr().out)
    (results,) = report["sets"].values()
    assert report["default"] == "default"
    assert sum(results["default"]["counts"].values()) == len(masks)
    assert sum(results["default"]["routed"].values()) == len(masks)
    assert results["default"]["routed"]["drawn_contour"] >= len(drawn) - 1


def test_an_ensemble_of_members_is_their_logit_average_in_one_net():
    from teachbot.vision.shape import MLPShapeClassifier, contour_features

    masks, labels = synthetic_shapes(8, seed=6, size=48)
    x = np.stack([contour_features(m) for m in masks])
    three = MLPShapeClassifier("neuro_contour", contour_features, hidden=8, members=3)
    three.fit_features(x, labels)
    assert three.params["w0"].shape == (x.shape[1], 24)
    singles = [
        MLPShapeClassifier("neuro_contour", contour_features, hidden=8, seed=k).fit_features(
            x, labels
        )
        for k in range(3)
    ]
    mean_log = np.mean([np.log(s.proba_features(x)) for s in singles], axis=0)
    expected = np.exp(mean_log) / np.exp(mean_log).sum(axis=1, keepdims=True)
    assert np.allclose(three.proba_features(x), expected, atol=1e-9)
    with pytest.raises(ValueError, match="members"):
        MLPShapeClassifier("neuro_contour", contour_features, members=0)
