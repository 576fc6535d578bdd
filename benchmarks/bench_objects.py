"""Benchmark of object learning (seed 002 ensemble) against scikit-learn baselines.

Measured as CPU time of this process on one BLAS and one OpenCV thread
(the "one core" of the issue), medians of repeated runs, COIL-100 views
from ``../shared/data`` (or argv[1]):

1. features per RoI: TinyPic, colour & texture, SIFT and ORB keypoint hash;
   baseline OpenCV ``calcHist`` 8x8x8 HSV histogram, and plain SIFT
   ``detectAndCompute`` (what the hash adds to SIFT);
2. training the ensemble (10 RPROP learners) on 10 objects x 15 views, from
   features; baseline: the same ten learners as scikit-learn
   ``MLPClassifier(100 hidden, max_iter=100)``;
3. teaching one more object (15 views, features included) to a memory of 10;
   baseline: refitting the ensemble from scratch on all 11;
4. classifying one RoI (features + 10 learners + vote; and from features);
   baselines: scikit-learn 1-NN on raw pixels of the whole image, one query,
   and the vote of the ten scikit-learn MLPs from the same features;
5. the calibrated "unknown" (:mod:`teachbot.learning.novelty`): calibrating
   on 10 x 15 views and scoring one RoI's features against every label;
   baseline: scikit-learn ``LocalOutlierFactor(novelty=True)`` per label on
   the same features (fit, and one query against every label).

Run: ``.venv/bin/python benchmarks/bench_objects.py [DATA_DIR]``.
"""

from __future__ import annotations

import statistics
import sys
import time
import warnings
from pathlib import Path

import cv2
import numpy as np
from sklearn.exceptions import ConvergenceWarning
from sklearn.neighbors import KNeighborsClassifier, LocalOutlierFactor
from sklearn.neural_network import MLPClassifier
from threadpoolctl import threadpool_limits

from teachbot.learning.datasets import angle_block_split, load_labelled_dir
from teachbot.learning.ensemble import HybridEnsemble, LearnerSpec, seed_learners
from teachbot.learning.novelty import NoveltyModel, NoveltyParams
from teachbot.learning.silhouette import silhouette_features
from teachbot.vision.features import EXTRACTORS
from teachbot.vision.image import read_image


def clock() -> float:
    """CPU seconds of this process: with one BLAS and one OpenCV thread this is the
    one-core time, and other users of the shared machine do not inflate it as
    much as they inflate wall time (both are printed in the header)."""
    return time.process_time()


def median_time(fn, *, repeat: int = 5, number: int = 1) -> float:
    times = []
    for _ in range(repeat):
        t0 = clock()
        for _ in range(number):
            fn()
        times.append((clock() - t0) / number)
    return statistics.median(times)


def line(name: str, ours: float, base: float, base_name: str, unit: str = "ms") -> None:
    k = 1e3 if unit == "ms" else 1.0
    print(f"{name:<44} ours {ours * k:9.3f} {unit}   {base_name:<34} {base * k:9.3f} {unit}"
          f"   ratio ours/baseline {ours / base:6.2f}")


def main() -> int:
    data = Path(sys.argv[1]) if len(sys.argv) > 1 else Path("../shared/data")
    cv2.setNumThreads(1)
    wall0 = time.perf_counter()
    cpu0 = time.process_time()
    labels = [f"obj{i}" for i in range(1, 12)]
    views = load_labelled_dir(data / "coil-100", labels=labels)
    y = np.array([v.label for v in views])
    train, test = angle_block_split(y, [v.pose_deg for v in views])
    rois = [v.roi for v in views]
    sample = rois[::5][:50]

    print("## features per RoI (COIL-100 crops, median of 5 runs over 50 RoIs)")
    hsv_hist = lambda r: cv2.calcHist(  # noqa: E731
        [cv2.cvtColor(r.image, cv2.COLOR_RGB2HSV)], [0, 1, 2],
        r.mask.astype(np.uint8), [8, 8, 8], [0, 180, 0, 256, 0, 256])
    sift = cv2.SIFT_create()
    plain_sift = lambda r: sift.detectAndCompute(  # noqa: E731
        cv2.cvtColor(r.image, cv2.COLOR_RGB2GRAY), r.mask.astype(np.uint8) * 255)
    t_hist = median_time(lambda: [hsv_hist(r) for r in sample]) / len(sample)
    t_sift = median_time(lambda: [plain_sift(r) for r in sample]) / len(sample)
    for name, fn in {**EXTRACTORS, "silhouette": silhouette_features}.items():
        t = median_time(lambda fn=fn: [fn(r) for r in sample]) / len(sample)
        if name.startswith("keypoint"):
            line(f"{name}", t, t_sift, "OpenCV SIFT detectAndCompute")
        else:
            line(f"{name}", t, t_hist, "OpenCV calcHist HSV 8x8x8")

    with threadpool_limits(1):
        ens = HybridEnsemble()
        feats = ens.extract(rois)
        first = train[y[train] != "obj11"]
        new = train[y[train] == "obj11"]
        sub = {k: v[first] for k, v in feats.items()}
        full = {k: v[train] for k, v in feats.items()}

        print("\n## training, 10 objects x 15 views (from features, median of 5)")
        t_ours = median_time(lambda: ens.fit_features(sub, y[first]))
        warnings.simplefilter("ignore", ConvergenceWarning)
        sk_learners = [
            LearnerSpec(s.feature, MLPClassifier(hidden_layer_sizes=(100,), max_iter=100,
                                                 random_state=i))
            for i, s in enumerate(seed_learners())
        ]
        sk = HybridEnsemble(sk_learners)
        t_sk = median_time(lambda: sk.fit_features(sub, y[first]))
        line("ensemble fit (10 RPROP MLPs)", t_ours, t_sk, "10 x sklearn MLPClassifier (adam)", "s")
        print(f"{'':<44} RPROP epochs: {[s.fitted.n_epochs_ for s in ens.learners]}")

        print("\n## teaching one more object (15 views, features included), memory of 10")
        new_rois = [rois[i] for i in new]

        def teach():
            ens.fit_features(sub, y[first])  # back to the memory of 10 (not timed below)
            t0 = clock()
            ens.add_object(new_rois, "obj11")
            return clock() - t0

        t_add = statistics.median(teach() for _ in range(5))

        def refit():
            fresh = HybridEnsemble()
            t0 = clock()
            fresh.extract(new_rois)
            fresh.fit_features(full, y[train])
            return clock() - t0

        t_refit = statistics.median(refit() for _ in range(5))
        line("add_object (warm-started RPROP)", t_add, t_refit, "ensemble refit from scratch", "s")
        print(f"{'':<44} target <= 1 s: {'met' if t_add <= 1.0 else 'NOT met'}")

        print("\n## classifying one RoI (median of 5 x 50 RoIs)")
        probe = [rois[i] for i in test[:50]]
        t_one = median_time(lambda: [ens.classify(r) for r in probe]) / len(probe)
        one_feats = [{k: v[i : i + 1] for k, v in feats.items()} for i in test[:50]]
        t_vote = median_time(
            lambda: [ens.predict_proba_features(f) for f in one_feats]) / len(probe)
        raw = np.stack([read_image(data / "coil-100" / v.file).reshape(-1)
                        for v in views]).astype(np.float32)
        knn = KNeighborsClassifier(n_neighbors=1).fit(raw[train], y[train])
        t_knn = median_time(lambda: [knn.predict(raw[i : i + 1]) for i in test[:50]]) / 50
        raw_train, y_train = raw[train], y[train]
        sq_train = (raw_train**2).sum(axis=1)

        def numpy_1nn(x):
            return y_train[np.argmin(sq_train - 2.0 * (raw_train @ x))]

        t_np = median_time(lambda: [numpy_1nn(raw[i]) for i in test[:50]]) / 50
        sk.fit_features(full, y[train])
        t_sk_vote = median_time(
            lambda: [sk.predict_proba_features(f) for f in one_feats]) / len(probe)
        line("classify (features + 10 learners + vote)", t_one, t_knn, "sklearn 1-NN raw pixels")
        line("classify (features + 10 learners + vote)", t_one, t_np, "numpy 1-NN raw pixels")
        line("vote only (10 learners, from features)", t_vote, t_knn, "sklearn 1-NN raw pixels")
        line("vote only (10 learners, from features)", t_vote, t_sk_vote,
             "10 x sklearn MLPClassifier vote")
        print(f"{'':<44} target <= 2 ms: end to end "
              f"{'met' if t_one <= 2e-3 else 'NOT met'}, from features "
              f"{'met' if t_vote <= 2e-3 else 'NOT met'}")
        print('\n## the calibrated "unknown", 10 objects x 15 views (median of 5)')
        params = NoveltyParams(weights=(("colour_texture", 1.0), ("tiny_pic", 1.0)))
        t_cal = median_time(lambda: NoveltyModel(params).fit(sub, y[first]))
        x_lof = np.hstack([sub["colour_texture"], sub["tiny_pic"]])

        def lof_fit():
            return {c: LocalOutlierFactor(n_neighbors=5, novelty=True).fit(x_lof[y[first] == c])
                    for c in np.unique(y[first])}

        t_lof = median_time(lof_fit)
        line("NoveltyModel.fit (leave-one-out radii)", t_cal, t_lof,
             "LocalOutlierFactor fit per label")
        model, lofs = NoveltyModel(params).fit(sub, y[first]), lof_fit()
        t_score = median_time(lambda: [model.scores(f) for f in one_feats]) / len(one_feats)
        q_lof = [np.hstack([f["colour_texture"], f["tiny_pic"]]) for f in one_feats]
        t_lof_q = median_time(
            lambda: [[m.decision_function(q) for m in lofs.values()] for q in q_lof]) / len(q_lof)
        line("novelty scores of one RoI (all labels)", t_score, t_lof_q,
             "LocalOutlierFactor per label, one query")
    wall, cpu = time.perf_counter() - wall0, time.process_time() - cpu0
    print(f"\nwhole run: wall {wall:.1f} s, CPU {cpu:.1f} s (wall/CPU {wall / cpu:.2f}: "
          "above 1 means the machine was shared)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
