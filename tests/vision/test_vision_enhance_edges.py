import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from teachbot.vision.edges import (
    canny_edges,
    fuzzy_sobel_edges,
    laplace_edges,
    sobel_edges,
)
from teachbot.vision.enhance import fuzzy_intensify, fuzzy_lut, int_operator, median_denoise


def test_int_operator_matches_eq_1():
    mu = np.array([0.0, 0.25, 0.5, 0.75, 1.0])
    assert int_operator(mu).tolist() == pytest.approx([0.0, 0.125, 0.5, 0.875, 1.0])


def test_fuzzy_lut_is_monotone_and_raises_contrast():
    lut = fuzzy_lut()
    assert (np.diff(lut.astype(int)) >= 0).all()
    assert lut[64] < 64 and lut[192] > 192 and lut[0] == 0 and lut[255] == 255
    img = np.full((20, 20), 200, np.uint8)
    assert fuzzy_intensify(img)[0, 0] == lut[200]
    assert fuzzy_intensify(img, iterations=2)[0, 0] > lut[200]


def test_median_removes_salt_and_pepper():
    rng = np.random.default_rng(0)
    img = np.full((64, 64), 128, np.uint8)
    noisy = img.copy()
    idx = rng.random(img.shape) < 0.05
    noisy[idx] = rng.choice([0, 255], size=idx.sum())
    out = median_denoise(noisy)
    assert np.abs(out.astype(int) - 128).mean() < 0.2 * np.abs(noisy.astype(int) - 128).mean()
    with pytest.raises(ValueError):
        median_denoise(img, ksize=4)


def _square():
    img = np.zeros((64, 64), np.uint8)
    img[16:48, 16:48] = 200
    return img


@pytest.mark.parametrize("op", [sobel_edges, fuzzy_sobel_edges, laplace_edges, canny_edges])
def test_edges_sit_on_the_square_outline(op):
    e = op(_square())
    assert e.dtype == bool and e.shape == (64, 64)
    assert e[16, 30] or e[15, 30] or e[17, 30]
    assert not e[32, 32] and not e[2, 2]


def test_canny_ratio_and_bad_thresholds():
    img = _square()
    assert canny_edges(img, high=100).sum() == canny_edges(img, high=100, low=40).sum()
    with pytest.raises(ValueError):
        canny_edges(img, high=10, low=50)


@settings(max_examples=30, deadline=None)
@given(st.integers(16, 80), st.integers(16, 80), st.integers(0, 2**32 - 1))
def test_edge_operators_never_crash_on_noise(h, w, seed):
    img = np.random.default_rng(seed).integers(0, 256, (h, w, 3), dtype=np.uint8)
    for op in (sobel_edges, fuzzy_sobel_edges, laplace_edges, canny_edges):
        assert op(img).shape == (h, w)
