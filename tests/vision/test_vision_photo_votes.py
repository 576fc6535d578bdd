"""The fast colour vote of segment (chromatic codes, one histogram) against the
reference rule: vote_colour on the full colour labels of each region's pixels."""

import cv2
import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from teachbot.vision.colour import colour_labels, vote_colour
from teachbot.vision.segment import extract_regions


def _reference(img, r):
    x, y, w, h = r.bbox
    return vote_colour(colour_labels(img)[y:y + h, x:x + w], r.roi.mask)


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2**16), colour=st.sampled_from([None, "any", "red", "grey"]),
       dull=st.booleans())
def test_fast_vote_equals_vote_colour(seed, colour, dull):
    rng = np.random.default_rng(seed)
    img = cv2.resize(rng.integers(0, 256, (6, 8, 3), dtype=np.uint8), (160, 120),
                     interpolation=cv2.INTER_NEAREST)
    if dull:  # mostly grey, white and black patches: the full-label path
        img = (img // 4 + 96).astype(np.uint8)
    for r in extract_regions(img, colour=colour, min_area_fraction=0.002):
        name, confidence = _reference(img, r)
        if colour not in (None, "any"):
            name = colour  # a colour asked for is the region's colour
        assert (r.colour, round(r.colour_confidence, 9)) == (name, round(confidence, 9))
