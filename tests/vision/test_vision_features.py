"""Feature extractors of seed 002: TinyPic, colour and texture, keypoint hash."""

from __future__ import annotations

import cv2
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from teachbot.types import RoiPic
from teachbot.vision.features import (
    COLOUR_TEXTURE_LAYOUT,
    COLOUR_TEXTURE_LENGTH,
    EXTRACTORS,
    KEYPOINT_HASH_LENGTH,
    TINY_PIC_LENGTH,
    colour_texture_features,
    isolate,
    keypoint_hash,
    standardise_descriptors,
    tiny_pic,
)
from teachbot.vision.image import read_image

CORE = ["colour_texture", "keypoint_orb", "keypoint_sift", "tiny_pic"]


def _slot(name: str) -> slice:
    start = 0
    for key, n in COLOUR_TEXTURE_LAYOUT:
        if key == name:
            return slice(start, start + n)
        start += n
    raise KeyError(name)


def _uniform(rgb, side=40, *, disc=False) -> RoiPic:
    image = np.zeros((side, side, 3), np.uint8)
    image[:] = rgb
    mask = np.ones((side, side), bool)
    if disc:
        mask[:] = False
        cv2.circle(mask.view(np.uint8), (side // 2, side // 2), side // 2 - 1, 1, -1)
    return RoiPic(image=image, mask=mask)


def _textured(seed=0, side=96) -> RoiPic:
    rng = np.random.default_rng(seed)
    image = np.zeros((side, side, 3), np.uint8)
    for _ in range(40):
        c = tuple(int(v) for v in rng.integers(0, 256, 3))
        x, y = (int(v) for v in rng.integers(0, side, 2))
        cv2.circle(image, (x, y), int(rng.integers(3, 12)), c, -1)
    return RoiPic(image=image, mask=np.ones((side, side), bool))


def test_tiny_pic_of_a_red_square_is_pure_red():
    v = tiny_pic(_uniform((255, 0, 0)))
    assert v.shape == (TINY_PIC_LENGTH,) and v.dtype == np.float32
    rgb = v.reshape(16, 16, 3)
    assert np.allclose(rgb[..., 0], 1.0) and np.allclose(rgb[..., 1:], -1.0)


def test_tiny_pic_blacks_out_the_background_and_fills_the_square():
    roi = _uniform((255, 255, 255), side=64, disc=True)
    rgb = tiny_pic(roi).reshape(16, 16, 3)
    assert np.allclose(rgb[0, 0], -1.0)  # corner outside the disc: background is black
    assert np.allclose(rgb[8, 8], 1.0)  # centre: object
    # The object is cropped to its box first, so a small object in a big crop
    # gives the same TinyPic.
    big = np.zeros((200, 200, 3), np.uint8)
    big_mask = np.zeros((200, 200), bool)
    big[100:164, 20:84] = roi.image
    big_mask[100:164, 20:84] = roi.mask
    assert np.allclose(tiny_pic(RoiPic(big, big_mask)), tiny_pic(roi))


def test_isolate_crops_to_the_mask():
    image = np.full((30, 30, 3), 200, np.uint8)
    mask = np.zeros((30, 30), bool)
    mask[5:10, 12:20] = True
    assert isolate(RoiPic(image, mask)).shape == (5, 8, 3)


def test_layout_adds_up_to_the_vector_length():
    assert COLOUR_TEXTURE_LENGTH == 79
    assert colour_texture_features(_uniform((0, 0, 255))).shape == (COLOUR_TEXTURE_LENGTH,)
    assert sum(n for k, n in COLOUR_TEXTURE_LAYOUT if k.startswith("hue_bins")) == 54


def test_colour_features_of_a_pure_red_object():
    v = colour_texture_features(_uniform((255, 0, 0)))
    six = v[_slot("hue_bins_6_shift0")]
    assert six[0] == pytest.approx(1.0) and np.allclose(six[1:], -1.0)  # all red, none else
    assert v[_slot("coloured_proportion")][0] == pytest.approx(1.0)
    assert v[_slot("mean_hue_cos")][0] == pytest.approx(1.0, abs=0.02)
    assert v[_slot("mean_hue_sin")][0] == pytest.approx(0.0, abs=0.05)
    assert v[_slot("object_mean_saturation")][0] == pytest.approx(1.0)
    # 30 degree shift moves red to the 30 degree bin of the 12-bin set
    twelve_shift = v[_slot("hue_bins_12_shift30")]
    assert twelve_shift.argmax() == 1


def test_colour_features_of_a_blue_object_point_to_blue():
    v = colour_texture_features(_uniform((0, 0, 255)))
    angle = np.arctan2(v[_slot("mean_hue_sin")][0], v[_slot("mean_hue_cos")][0])
    assert np.degrees(angle) % 360 == pytest.approx(240, abs=3)
    assert v[_slot("hue_bins_6_shift0")].argmax() == 4  # 240 degrees = bin 4 of six


def test_grey_object_has_no_colour_but_a_brightness_spectrum():
    v = colour_texture_features(_uniform((128, 128, 128), disc=True))
    assert np.allclose(v[:54], -1.0)
    assert v[_slot("coloured_proportion")][0] == pytest.approx(-1.0)
    assert v[_slot("mean_hue_sin")][0] == 0.0 and v[_slot("mean_hue_cos")][0] == 0.0
    assert v[_slot("uncoloured_mean_grey")][0] == pytest.approx(2 * 128 / 255 - 1, abs=0.01)
    spectrum = v[_slot("brightness_spectrum")]
    assert spectrum[4] == pytest.approx(1.0) and (np.delete(spectrum, 4) == -1.0).all()
    assert -1.0 < v[_slot("object_proportion")][0] < 1.0  # a disc fills ~79 % of its box


def test_standardise_descriptors_rise_fall_bits_and_laplacian():
    rising = np.repeat(np.arange(8, dtype=np.float32), 16)[None]  # 128-d like SIFT
    falling = rising[:, ::-1].copy()
    codes = standardise_descriptors(np.vstack([rising, falling]), np.array([True, False]))
    assert codes.tolist() == [255, 0]
    orb_like = np.zeros((1, 32), np.uint8)
    orb_like[0, 28:] = 255  # last block of 32 bits set: only the last step rises
    assert standardise_descriptors(orb_like, np.array([False])).tolist() == [1 << 6]


@pytest.mark.parametrize("detector", ["sift", "orb"])
def test_keypoint_hash_is_a_normalised_histogram(detector):
    h = keypoint_hash(_textured(), detector=detector)
    assert h.shape == (KEYPOINT_HASH_LENGTH,)
    assert h.max() == pytest.approx(1.0) and h.min() >= 0.0
    assert np.count_nonzero(h) > 1


def test_keypoint_hash_of_a_plain_object_is_all_zero():
    assert not keypoint_hash(_uniform((90, 90, 90))).any()


def test_keypoint_hash_rejects_unknown_detector():
    with pytest.raises(ValueError, match="detector"):
        keypoint_hash(_textured(), detector="surf")


@pytest.mark.parametrize("name", CORE)
def test_empty_mask_raises(name):
    roi = RoiPic(np.zeros((20, 20, 3), np.uint8), np.zeros((20, 20), bool))
    with pytest.raises(ValueError, match="no object pixel"):
        EXTRACTORS[name](roi)


@pytest.mark.parametrize("name", CORE)
def test_bad_shapes_raise(name):
    with pytest.raises(ValueError, match="does not match"):
        EXTRACTORS[name](RoiPic(np.zeros((20, 20, 3), np.uint8), np.ones((10, 20), bool)))
    with pytest.raises(ValueError, match="RGB uint8"):
        EXTRACTORS[name](RoiPic(np.zeros((20, 20), np.uint8), np.ones((20, 20), bool)))


@settings(max_examples=50, deadline=None)
@given(
    h=st.integers(1, 40),
    w=st.integers(1, 40),
    seed=st.integers(0, 2**31 - 1),
    fill=st.floats(0.01, 1.0),
)
def test_any_nonempty_roi_gives_bounded_fixed_length_vectors(h, w, seed, fill):
    rng = np.random.default_rng(seed)
    image = rng.integers(0, 256, (h, w, 3), dtype=np.uint8)
    mask = rng.random((h, w)) < fill
    mask.flat[rng.integers(mask.size)] = True
    roi = RoiPic(image, mask)
    for name, length in (("tiny_pic", 768), ("colour_texture", 79),
                         ("keypoint_sift", 256), ("keypoint_orb", 256)):
        v = EXTRACTORS[name](roi)
        assert v.shape == (length,) and np.isfinite(v).all()
        assert v.min() >= -1.0 and v.max() <= 1.0


def test_real_coil_views_red_tomato_and_blue_bottle(data_dir):
    def roi(name):
        rgb = read_image(data_dir / "coil-100" / "images" / name)
        return RoiPic(rgb, rgb.max(axis=2) > 50)

    tomato = colour_texture_features(roi("obj4__0.png"))
    bottle = colour_texture_features(roi("obj13__0.png"))
    red = _slot("hue_bins_6_shift0").start  # bin 0 of six: red
    blue = red + 4
    assert tomato[red] > tomato[blue] and bottle[blue] > bottle[red]
    # Two views of the same object are closer than views of different objects.
    t2 = colour_texture_features(roi("obj4__15.png"))
    assert np.linalg.norm(tomato - t2) < np.linalg.norm(tomato - bottle)


def test_laplacian_sign_bit_tells_dark_from_bright_blobs():
    from teachbot.vision.features import _laplacian_signs

    grey = np.full((100, 100), 128, np.uint8)
    cv2.circle(grey, (30, 30), 6, 20, -1)  # dark blob: Laplacian > 0
    cv2.circle(grey, (70, 70), 6, 250, -1)  # bright blob: Laplacian < 0
    kps = [cv2.KeyPoint(30, 30, 12), cv2.KeyPoint(70, 70, 12)]
    assert _laplacian_signs(grey, kps).tolist() == [True, False]
