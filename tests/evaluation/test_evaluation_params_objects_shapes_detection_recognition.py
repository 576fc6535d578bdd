"""The parameters of objects, shapes, detection and recognition refuse any bad value with
a ValueError naming the field -- never another exception (hypothesis)."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from teachbot.evaluation.detection import DetectionParams
from teachbot.evaluation.objects import ObjectsParams
from teachbot.evaluation.recognition import RecognitionParams
from teachbot.evaluation.shapes import ShapesParams

VALUES = st.one_of(st.integers(-10**6, 10**6), st.floats(allow_nan=True), st.booleans(),
                   st.text(max_size=4), st.none(), st.tuples(st.integers(-3, 3)), st.tuples(),
                   st.lists(st.text(max_size=3), max_size=2),
                   st.dictionaries(st.text(max_size=3), st.integers(), max_size=2))
CASES = [(ObjectsParams, f) for f in ("data", "objects", "subset", "pose_step", "train",
                                      "vote", "outputs", "unseen", "weights", "novelty")]
CASES += [(ShapesParams, f) for f in ("data", "part", "train", "model", "synthetic",
                                      "classifiers", "cv_by", "cv_drawings",
                                      "synthetic_seed")]
CASES += [(DetectionParams, f) for f in ("data", "max_side", "min_area", "limit", "mode",
                                         "part", "coil")]
CASES += [(RecognitionParams, f) for f in ("first", "seeds")]


@settings(max_examples=300, deadline=None, derandomize=True)
@given(case=st.sampled_from(CASES), value=VALUES)
def test_params_build_or_raise_a_value_error_naming_the_field(case, value):
    cls, name = case
    try:
        cls(**{name: value})
    except ValueError as exc:
        assert name in str(exc), (cls.__name__, name, value, exc)


def test_the_synthetic_seed_chooses_another_beyond_training_set():
    import pytest

    from teachbot.config import Settings
    from teachbot.evaluation.shapes import evaluate_shapes

    def confusion(seed):
        params = ShapesParams(synthetic=20, synthetic_seed=seed, classifiers=("neuro_zernike",))
        report = evaluate_shapes(params, Settings()).to_dict()
        return report["sets"]["synthetic beyond training"]["neuro_zernike"]["confusion"]

    first = confusion(1000)
    assert confusion(1000) == first  # the same seed, the same set and answers
    assert confusion(2000) != first  # another seed, other masks (seeded, so always so)
    with pytest.raises(ValueError, match="synthetic_seed"):
        ShapesParams(synthetic_seed=-1)
