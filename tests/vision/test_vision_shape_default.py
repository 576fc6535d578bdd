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
    cv2.circle(ring, (35, 35), 25, 1, 2)
    measured = ink_measures(ring > 0)
    # A closed outline in a pen line (thin for its size): strokes, not a frame.
    assert measured.coverage < 0.5 and measured.ring_width < 0.07 and not measured.silhouette
    pieces = filled_square(10)
    pieces[40:60, 40:45] = True  # a second stroke as large as the first
    pieces[5:25, 60:65] = True
    assert ink_measures(pieces).share < 0.8 and not is_silhouette(pieces)


def frame(side: int = 34, width: int = 5, size: int = 96) -> np.ndarray:
    """A square outline as a camera sees a small hollow object: wide for its size."""
    mask = np.zeros((size, size), np.uint8)
    x0 = (size - side) // 2
    cv2.rectangle(mask, (x0, x0), (x0 + side, x0 + side), 1, width)
    return mask > 0


def noisy_ring(seed: int = 0) -> np.ndarray:
    """A thin clean circle outline (2-3 px on 200 px) among segmentation noise specks."""
    mask = np.zeros((200, 200), np.uint8)
    cv2.circle(mask, (100, 100), 70, 1, 3)
    rng = np.random.default_rng(seed)
    ys, xs = rng.integers(0, 200, size=(2, 400))
    far = np.hypot(ys - 100, xs - 100) > 75  # specks apart from the outline
    mask[ys[far], xs[far]] = 1
    return mask > 0


def test_a_clean_closed_frame_is_read_as_the_silhouette_it_encloses():
    measured = ink_measures(frame())
    assert not measured.solid and measured.clean_frame and measured.silhouette
    assert measured.interior > 0.4 and measured.ring_coverage > 0.99
    assert measured.ring_width >= 0.1
    default = load_models()["default"]
    part, given = default.route(frame())
    assert part is default.silhouette
    assert given.sum() > 0.9 * (given.shape[0] - 4) * (given.shape[1] - 4)  # given filled
    assert classify_mask(frame())[0] == "square"
    assert classify_mask(frame(side=50, width=7))[0] == "square"


def test_a_thin_outline_among_noise_specks_goes_to_the_silhouette_reader():
    ring = noisy_ring()
    measured = ink_measures(ring)
    assert measured.specks >= 20 and measured.ring_width < 0.07 and measured.clean_frame
    default = load_models()["default"]
    assert default.route(ring)[0] is default.silhouette
    assert classify_mask(ring)[0] == "circle"
    ring_only = np.zeros((200, 200), np.uint8)
    cv2.circle(ring_only, (100, 100), 70, 1, 3)
    assert ink_measures(ring_only > 0).specks == 0
    assert not ink_measures(ring_only > 0).silhouette  # a thin pen line: the drawing reader


def test_open_thin_or_busy_outlines_stay_with_the_drawing_reader():
    default = load_models()["default"]
    gapped = frame()
    gapped[30:40, 25:40] = False  # the outline is open: no interior
    assert not ink_measures(gapped).silhouette
    assert default.route(gapped)[0] is default.drawing
    assert not ink_measures(outline_frame_thin := frame(side=60, width=2)).clean_frame
    assert default.route(outline_frame_thin)[0] is default.drawing
    face = frame(side=50, width=6).astype(np.uint8)
    cv2.circle(face, (40, 42), 3, 1, -1)  # a face inside: a drawing of something else
    cv2.circle(face, (56, 42), 3, 1, -1)
    cv2.line(face, (34, 58), (62, 58), 1, 4)  # its mouth, a stroke of its own
    measured = ink_measures(face > 0)
    assert measured.inner > 0.05 and not measured.clean_frame
    split = frame(side=50, width=6).astype(np.uint8)
    cv2.line(split, (23, 35), (73, 35), 1, 5)  # a second hole: a cylinder's top
    measured = ink_measures(split > 0)
    assert measured.inner > 0.05 and not measured.silhouette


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
    # Routed as the default routes: thin strokes to the drawing reader; thick
    # pen strokes closed round an empty interior are clean frames, read filled.
    to_drawing = sum(not ink_measures(m).silhouette for m in masks)
    assert results["default"]["routed"]["drawn_contour"] == to_drawing
    assert to_drawing >= len(drawn) // 2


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
