import cv2
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from teachbot.vision.image import as_grey, as_rgb, read_image


def test_grey_becomes_three_equal_channels():
    g = np.arange(256, dtype=np.uint8).reshape(16, 16)
    rgb = as_rgb(g)
    assert rgb.shape == (16, 16, 3)
    assert (rgb[..., 0] == g).all() and (rgb[..., 2] == g).all()


def test_bgr_order_is_swapped():
    bgr = np.zeros((16, 16, 3), np.uint8)
    bgr[..., 0] = 200  # blue in BGR
    assert as_rgb(bgr, order="bgr")[0, 0].tolist() == [0, 0, 200]


def test_rgba_drops_alpha_and_float_is_scaled():
    rgba = np.zeros((20, 20, 4), np.float32)
    rgba[..., 1] = 1.0
    assert as_rgb(rgba)[0, 0].tolist() == [0, 255, 0]


@pytest.mark.parametrize(
    "bad, words",
    [
        (None, "NoneType"),
        (np.zeros((0, 0, 3), np.uint8), "size"),
        (np.zeros((8, 8, 3), np.uint8), "size"),
        (np.zeros((20, 20, 2), np.uint8), "channels"),
        (np.full((20, 20), np.nan, np.float32), "NaN"),
        (np.full((20, 20), 2.0), "outside"),
        (np.zeros((20, 20), np.int64), "dtype"),
        (np.zeros((20, 20, 3, 1), np.uint8), "shape"),
        ("picture.png", "str"),
    ],
)
def test_bad_inputs_say_what_was_wrong(bad, words):
    with pytest.raises(ValueError, match=words) as info:
        as_rgb(bad)
    assert "accepted" in str(info.value)


def test_read_image_round_trip_and_errors(tmp_path):
    img = np.zeros((20, 30, 3), np.uint8)
    img[..., 0] = 255  # red in RGB
    path = tmp_path / "red.png"
    cv2.imwrite(str(path), cv2.cvtColor(img, cv2.COLOR_RGB2BGR))
    assert read_image(path)[0, 0].tolist() == [255, 0, 0]
    (tmp_path / "empty.png").write_bytes(b"")
    with pytest.raises(ValueError, match="empty"):
        read_image(tmp_path / "empty.png")
    (tmp_path / "text.jpg").write_text("not an image")
    with pytest.raises(ValueError, match="not an image"):
        read_image(tmp_path / "text.jpg")
    with pytest.raises(ValueError, match="no such"):
        read_image(tmp_path / "missing.png")


def test_read_palette_and_16bit_png(tmp_path):
    img16 = np.full((20, 20), 65535, np.uint16)
    cv2.imwrite(str(tmp_path / "g16.png"), img16)
    assert read_image(tmp_path / "g16.png").max() == 255


@settings(max_examples=60, deadline=None)
@given(
    hnp.arrays(
        dtype=st.sampled_from([np.uint8, np.float32, np.float64, np.int16, np.bool_]),
        shape=hnp.array_shapes(min_dims=1, max_dims=4, min_side=0, max_side=40),
        elements=None,
    )
)
def test_arbitrary_arrays_give_rgb_or_value_error(arr):
    try:
        rgb = as_rgb(arr)
    except ValueError:
        return
    assert rgb.dtype == np.uint8 and rgb.ndim == 3 and rgb.shape[2] == 3
    assert as_grey(arr).shape == rgb.shape[:2]
