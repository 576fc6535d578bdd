"""``evaluate recognition``'s judging step on views given as data (no simulator)."""

from __future__ import annotations

import numpy as np

from teachbot.evaluation.recognition import judge_views, summarise
from teachbot.learning.ensemble import HybridEnsemble, seed_learners
from teachbot.learning.novelty import NoveltyParams
from teachbot.learning.shape3d import DepthRoi


def _views(height: float, grey: int, n: int, seed: int) -> list[DepthRoi]:
    """Views of a flat-topped object of one height and one grey level."""
    rng = np.random.default_rng(seed)
    mask = np.zeros((24, 24), bool)
    mask[4:20, 4:20] = True
    out = []
    for _ in range(n):
        r = 0.025 * np.sqrt(rng.uniform(0, 1, 300))
        a = rng.uniform(0, 2 * np.pi, 300)
        pts = np.stack([r * np.cos(a), r * np.sin(a), np.full(300, height)], axis=1)
        img = np.full((24, 24, 3), grey, np.uint8) + rng.integers(0, 6, (24, 24, 3),
                                                                  dtype=np.uint8)
        out.append(DepthRoi(img, mask, points=pts + rng.normal(0, 0.0005, pts.shape)))
    return out


def _small_ensemble() -> HybridEnsemble:
    return HybridEnsemble(
        seed_learners(colour_texture=0, tiny_pic=0, keypoint=0, shape3d=1),
        novelty=NoveltyParams(combine="max", weights=(("shape3d", 1.0),),
                              min_spread=(("shape3d", 0.03),), min_radius=0.6))


def test_judging_counts_taught_apart_and_untaught_unknown():
    names = ["A_grey_cube", "B_grey_disc", "U1_grey_box", "U2_white_can"]
    heights = [0.04, 0.02, 0.07, 0.09]
    collected = {
        "seed": 5, "objects": names, "colours": dict.fromkeys(names, "grey"),
        "teach": {names[0]: _views(0.04, 100, 6, 0), names[1]: _views(0.02, 100, 6, 1)},
        "look": {n: _views(h, 100, 2, 10 + i)
                 for i, (n, h) in enumerate(zip(names, heights, strict=True))},
        "displaced_max_m": 0.001, "sim_seconds": 12.0,
    }
    collected["look"][names[3]] = []  # no view of it: the answer is "unknown"
    row = judge_views(collected, _small_ensemble)
    assert row["two"] == {names[0]: names[0], names[1]: names[1], names[2]: None,
                          names[3]: None}
    assert row["one"][names[0]] == names[0] and row["one"][names[1]] is None
    assert all(row["two_right"].values()) and all(row["one_right"].values())
    assert row["views"] == {names[0]: 6, names[1]: 6}
    s = summarise([row])
    assert s["two_labels"]["taught_told_apart"] == 1.0
    assert s["one_label"]["others_unknown"] == 1.0
    # a taught object never seen when teaching is judged wrong, not skipped
    collected["teach"][names[1]] = []
    row = judge_views(collected, _small_ensemble)
    assert row["two_right"][names[1]] is False and row["views"][names[1]] == 0
