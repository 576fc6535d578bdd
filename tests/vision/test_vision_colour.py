import numpy as np
import pytest

from teachbot.vision.colour import (
    COLOUR_NAMES,
    RGB_PROTOTYPES,
    colour_code,
    colour_labels,
    hue_bin_memberships,
    mean_rgb_colour,
    opencv_hue_to_unit,
    rgb_to_hsv,
    vote_colour,
)


def _flat(rgb):
    img = np.zeros((16, 16, 3), np.uint8)
    img[:] = rgb
    return img


@pytest.mark.parametrize("name", list(RGB_PROTOTYPES))
def test_prototype_colours_are_named(name):
    code = colour_labels(_flat(RGB_PROTOTYPES[name]))[0, 0]
    assert COLOUR_NAMES[code] == name


def test_table_1_boundaries():
    # hue 0.3 (108 deg) is green in Table 1, 0.5 cyan, 0.7 blue, 0.85 magenta
    import colorsys

    for hue, name in [(0.3, "green"), (0.5, "cyan"), (0.7, "blue"), (0.85, "magenta"),
                      (0.97, "red"), (0.02, "red"), (0.08, "orange"), (0.16, "yellow")]:
        r, g, b = colorsys.hsv_to_rgb(hue, 1.0, 1.0)
        img = _flat((round(r * 255), round(g * 255), round(b * 255)))
        assert COLOUR_NAMES[colour_labels(img)[0, 0]] == name, hue
    dark = _flat((40, 0, 0))  # V = 0.157 <= 0.19: black whatever the hue
    assert COLOUR_NAMES[colour_labels(dark)[0, 0]] == "black"
    pale = _flat((200, 190, 190))  # low saturation, mid-high value: not a hue
    assert COLOUR_NAMES[colour_labels(pale)[0, 0]] in ("white", "grey")


def test_hsv_in_unit_range():
    hsv = rgb_to_hsv(_flat((0, 0, 255)))
    assert hsv[0, 0, 0] == pytest.approx(2 / 3, abs=0.01)
    assert hsv[0, 0, 1] == pytest.approx(1.0)
    assert opencv_hue_to_unit(90) == 0.5


def test_vote_prefers_chromatic_and_reports_share():
    labels = np.full((10, 10), colour_code("black"), np.uint8)
    labels[:, :6] = colour_code("red")
    assert vote_colour(labels) == ("red", pytest.approx(0.6))
    assert vote_colour(labels, np.zeros((10, 10), bool)) == ("unknown", 0.0)


def test_unknown_colour_name_lists_known():
    with pytest.raises(ValueError, match="magenta"):
        colour_code("mauve")


def test_hue_bins_overlap_like_the_seed():
    m = hue_bin_memberships(np.array([15 / 360]), 12)
    assert m[0, 0] and m[0, 1] and m.sum() == 2  # both red and orange
    # shifted by 30 deg, red (0) lands at 30: 30 deg from both 6-bin centres 0 and 60,
    # outside their +-20 deg; orange (30 deg) lands on the 60 deg centre
    shifted = hue_bin_memberships(np.array([0.0, 30 / 360]), 6, shift_deg=30)
    assert shifted[0].sum() == 0
    assert shifted[1].tolist() == [False, True, False, False, False, False]
    assert hue_bin_memberships(np.zeros((3, 4)), 9).shape == (3, 4, 9)
    with pytest.raises(ValueError):
        hue_bin_memberships(np.zeros(2), 0)


def test_mean_rgb_baseline():
    assert mean_rgb_colour(_flat((250, 10, 10))) == "red"
