"""The hybrid ensemble of seed 002 on real COIL-100 views."""

from __future__ import annotations

import numpy as np
import pytest
from sklearn.linear_model import LogisticRegression
from sklearn.neighbors import KNeighborsClassifier

from teachbot.learning.datasets import angle_block_split, load_labelled_dir
from teachbot.learning.ensemble import (
    UNKNOWN,
    HybridEnsemble,
    LearnerSpec,
    seed_learners,
)
from teachbot.learning.metrics import seed_precision_recall
from teachbot.learning.mlp import RpropMLP
from teachbot.learning.novelty import NoveltyParams

OBJECTS = ["obj1", "obj4", "obj13", "obj28", "obj47"]


@pytest.fixture(scope="module")
def coil(data_dir):
    views = load_labelled_dir(data_dir / "coil-100", labels=OBJECTS)
    y = np.array([v.label for v in views])
    train, test = angle_block_split(y, [v.pose_deg for v in views])
    rois = [v.roi for v in views]
    feats = HybridEnsemble().extract(rois)
    return rois, y, train, test, feats


def _subset(feats, idx):
    return {k: v[idx] for k, v in feats.items()}


def test_seed_set_up_is_the_default():
    ens = HybridEnsemble()
    kinds = [s.feature for s in ens.learners]
    assert kinds.count("colour_texture") == 5 and kinds.count("tiny_pic") == 3
    assert kinds.count("keypoint_orb") == 2
    seeds = {s.estimator.random_state for s in ens.learners}
    assert len(seeds) == 10 and all(isinstance(s.estimator, RpropMLP) for s in ens.learners)


def test_learns_and_recognises_held_out_poses(coil):
    rois, y, train, test, feats = coil
    ens = HybridEnsemble()
    ens.fit_features(_subset(feats, train), y[train])
    pred, conf = ens.decide(ens.predict_proba_features(_subset(feats, test)))
    r = seed_precision_recall(y[test], pred, conf)
    assert r.precision >= 0.95 and r.recall >= 0.9
    label, c = ens.classify(rois[test[0]])
    assert label == y[test[0]] and 0.45 <= c <= 1.0


def test_threshold_makes_unsure_answers_unknown(coil):
    _rois, y, train, test, feats = coil
    ens = HybridEnsemble(threshold=1.0)
    ens.fit_features(_subset(feats, train), y[train])
    pred, _ = ens.decide(ens.predict_proba_features(_subset(feats, test)))
    assert (pred == UNKNOWN).all()


def test_votes_follow_their_formulas():
    ens = HybridEnsemble(seed_learners(colour_texture=2, tiny_pic=0, keypoint=0))
    a = np.array([[0.8, 0.2]])
    b = np.array([[0.4, 0.6]])
    assert np.allclose(ens.combine([a, b], [1.0, 3.0]), [[(0.8 + 1.2) / 4, (0.2 + 1.8) / 4]])
    ens.vote = "eq1"  # seed eq. (1) as printed: max_l(o g) / sum_l(o g)
    assert np.allclose(ens.combine([a, b], [1.0, 3.0]), [[1.2 / 2.0, 1.8 / 2.0]])


def test_add_object_is_incremental_and_keeps_the_memory(coil):
    rois, y, train, test, feats = coil
    first = train[y[train] != "obj47"]
    ens = HybridEnsemble()
    ens.fit_features(_subset(feats, first), y[first])
    before = {k: v.copy() for k, v in ens.memory.items()}
    new_views = [rois[i] for i in train[y[train] == "obj47"]]
    ens.add_object(new_views, "obj47")
    assert ens.classes_.tolist() == sorted(OBJECTS)
    for k, v in before.items():
        assert np.array_equal(ens.memory[k][: len(v)], v) and len(ens.memory[k]) == train.size
    pred, _ = ens.predict([rois[i] for i in test[y[test] == "obj47"]])
    assert (pred == "obj47").mean() >= 0.8
    with pytest.raises(ValueError, match="label"):
        ens.add_object(new_views, UNKNOWN)
    with pytest.raises(ValueError, match="no views"):
        ens.add_object([], "obj99")


def test_any_scikit_learn_classifier_can_be_a_learner(coil):
    _rois, y, train, test, feats = coil
    learners = [
        LearnerSpec("colour_texture", KNeighborsClassifier(n_neighbors=3), weight=1.0),
        LearnerSpec("tiny_pic", LogisticRegression(max_iter=300), weight=2.0),
    ]
    ens = HybridEnsemble(learners)
    ens.fit_features(_subset(feats, train), y[train])
    pred, _conf = ens.decide(ens.predict_proba_features(_subset(feats, test)))
    assert (pred == y[test]).mean() >= 0.9


def test_state_round_trip_gives_identical_answers(coil):
    _rois, y, train, test, feats = coil
    learners = [*seed_learners(colour_texture=1, tiny_pic=1, keypoint=1),
                LearnerSpec("colour_texture", LogisticRegression(max_iter=300))]
    ens = HybridEnsemble(learners)
    ens.fit_features(_subset(feats, train), y[train])
    arrays, meta = ens.to_state()
    assert all(isinstance(v, np.ndarray) and v.dtype != object for v in arrays.values())
    again = HybridEnsemble.from_state(arrays, meta)
    p1 = ens.predict_proba_features(_subset(feats, test))
    p2 = again.predict_proba_features(_subset(feats, test))
    assert np.allclose(p1, p2)
    with pytest.raises(ValueError, match="version"):
        HybridEnsemble.from_state(arrays, {**meta, "version": 99})
    bad = {**meta, "learners": [{**meta["learners"][0], "class": "os.system"}]}
    with pytest.raises(ValueError, match="not from"):
        HybridEnsemble.from_state(arrays, bad)


def test_raw_outputs_are_the_networks_own_and_survive_the_state(coil):
    _rois, y, train, test, feats = coil
    ens = HybridEnsemble(seed_learners(colour_texture=2, tiny_pic=0, keypoint=0),
                         outputs="raw")
    ens.fit_features(_subset(feats, train), y[train])
    x = feats["colour_texture"][test]
    expected = np.mean([s.fitted.decision_function(x) for s in ens.learners], axis=0)
    got = ens.predict_proba_features(_subset(feats, test))
    assert np.allclose(got, expected)
    again = HybridEnsemble.from_state(*ens.to_state())
    assert again.outputs == "raw"
    assert np.allclose(again.predict_proba_features(_subset(feats, test)), got)


def test_bad_configuration():
    with pytest.raises(ValueError, match="outputs"):
        HybridEnsemble(outputs="softmax")
    with pytest.raises(ValueError, match="vote"):
        HybridEnsemble(vote="max")
    with pytest.raises(ValueError, match="unknown feature"):
        HybridEnsemble([LearnerSpec("smell", RpropMLP())])
    with pytest.raises(ValueError, match="knows no object"):
        HybridEnsemble().predict_proba_features({"tiny_pic": np.zeros((1, 768))})


def test_learns_from_the_regions_of_the_vision_pipeline():
    from teachbot.vision.segment import extract_regions
    from teachbot.vision.synthetic import synthetic_scene

    rois, labels = [], []
    for seed in range(16):
        frame, truth = synthetic_scene(seed=seed, n_objects=4, width=320, height=240)
        for region in extract_regions(frame):
            cx, cy = region.centroid
            # the ground-truth object whose box holds the region's centre names it
            names = [t.colour for t in truth
                     if t.bbox[0] <= cx < t.bbox[0] + t.bbox[2]
                     and t.bbox[1] <= cy < t.bbox[1] + t.bbox[3]]
            if len(names) == 1:
                rois.append(region.roi)
                labels.append(names[0])
    labels = np.array(labels)
    half = len(rois) // 2
    ens = HybridEnsemble().fit(rois[:half], labels[:half])
    pred, _ = ens.predict(rois[half:])
    known = np.isin(labels[half:], ens.classes_)
    assert known.sum() >= 10
    assert (pred[known] == labels[half:][known]).mean() >= 0.9


# -- the calibrated "unknown" and the prior ----------------------------------------------

NOVEL = NoveltyParams(combine="max", weights=(("colour_texture", 1.0), ("tiny_pic", 1.0)),
                      margins=(("colour_texture", 2.0), ("tiny_pic", 2.0)))


def test_one_taught_label_is_a_memory_not_an_answer_for_everything(coil):
    _rois, y, train, test, feats = coil
    first = [i for i in train if y[i] == OBJECTS[0]]
    ens = HybridEnsemble(novelty=NOVEL)
    ens.fit_features(_subset(feats, first), y[first])
    own = [i for i in test if y[i] == OBJECTS[0]]
    others = [i for i in test if y[i] != OBJECTS[0]]
    f_own, f_other = _subset(feats, own), _subset(feats, others)
    own_labels, own_conf = ens.decide(ens.predict_proba_features(f_own),
                                      novelty=ens.novelty_scores(f_own))
    other_labels, _ = ens.decide(ens.predict_proba_features(f_other),
                                 novelty=ens.novelty_scores(f_other))
    assert np.mean(own_labels == OBJECTS[0]) >= 0.8
    assert np.all((own_conf > 0) & (own_conf <= 1))
    assert np.mean(other_labels == UNKNOWN) >= 0.9
    # without the novelty model every view is the one label
    plain = HybridEnsemble()
    plain.fit_features(_subset(feats, first), y[first])
    assert np.all(plain.decide(plain.predict_proba_features(f_other))[0] == OBJECTS[0])


def test_untaught_objects_are_unknown_with_several_labels(coil):
    _rois, y, train, test, feats = coil
    taught = OBJECTS[:3]
    idx = [i for i in train if y[i] in taught]
    ens = HybridEnsemble(novelty=NOVEL)
    ens.fit_features(_subset(feats, idx), y[idx])
    known = [i for i in test if y[i] in taught]
    novel = [i for i in test if y[i] not in taught]
    k_labels, _ = ens.decide(ens.predict_proba_features(_subset(feats, known)),
                             novelty=ens.novelty_scores(_subset(feats, known)))
    n_labels, _ = ens.decide(ens.predict_proba_features(_subset(feats, novel)),
                             novelty=ens.novelty_scores(_subset(feats, novel)))
    assert np.mean(k_labels == y[known]) >= 0.8
    assert np.mean(n_labels == UNKNOWN) >= 0.9


def test_prior_is_a_soft_weight_not_an_override():
    ens = HybridEnsemble(learners=[LearnerSpec("f", KNeighborsClassifier(1))],
                         extractors={"f": lambda r: np.zeros(1)})
    ens.fit_features({"f": np.array([[0.0], [1.0]])}, ["a", "b"])
    ens.labels = np.array(["a", "b"], dtype=object)
    close = np.array([[0.55, 0.45]])
    clear = np.array([[0.95, 0.05]])
    assert ens.decide(close)[0][0] == "a"
    assert ens.decide(close, prior={"a": 0.5})[0][0] == "b"  # tips a close vote
    assert ens.decide(clear, prior={"a": 0.5})[0][0] == "a"  # not a clear one
    assert ens.decide(clear, prior={"a": 0.0, "b": 0.0})[0][0] == "a"  # zeros: vote as is
    with pytest.raises(ValueError, match="never taught"):
        ens.decide(close, prior={"c": 1.0})
    with pytest.raises(ValueError, match=">= 0"):
        ens.decide(close, prior=np.array([-1.0, 1.0]))


def test_novelty_survives_the_state_and_can_be_switched_on_later(coil):
    _rois, y, train, test, feats = coil
    ens = HybridEnsemble(novelty=NOVEL)
    ens.fit_features(_subset(feats, train), y[train])
    arrays, meta = ens.to_state()
    back = HybridEnsemble.from_state(arrays, meta)
    f = _subset(feats, test)
    np.testing.assert_allclose(back.novelty_scores(f), ens.novelty_scores(f))
    plain = HybridEnsemble()
    plain.fit_features(_subset(feats, train), y[train])
    assert plain.novelty_scores(f) is None
    plain.set_novelty(NOVEL)
    np.testing.assert_allclose(plain.novelty_scores(f), ens.novelty_scores(f))
    with pytest.raises(ValueError, match="no \\['silhouette'\\] features"):
        plain.set_novelty(NoveltyParams(weights=(("silhouette", 1.0),)))


def test_silhouette_learners_and_feature():
    from teachbot.learning.silhouette import SILHOUETTE_SIZE, silhouette_features
    from teachbot.types import RoiPic

    specs = seed_learners(keypoint=0, silhouette=2, weights={"silhouette": 2.0})
    assert [s.feature for s in specs].count("silhouette") == 2
    assert all(s.weight == 2.0 for s in specs if s.feature == "silhouette")
    small = np.zeros((20, 20), bool)
    small[5:15, 5:15] = True
    big = np.zeros((40, 40), bool)
    big[5:35, 5:35] = True
    img = np.zeros((20, 20, 3), np.uint8)
    f_small = silhouette_features(RoiPic(img, small))
    f_big = silhouette_features(RoiPic(np.zeros((40, 40, 3), np.uint8), big))
    assert f_small.shape == (SILHOUETTE_SIZE,)
    assert f_big[2] > f_small[2]  # the size is kept
    np.testing.assert_allclose(f_big[3:5], f_small[3:5], atol=0.05)  # the shape is the same
    assert np.all(silhouette_features(RoiPic(img, np.zeros((20, 20), bool))) == 0)
    with pytest.raises(ValueError, match="RoiPic"):
        silhouette_features(img)
