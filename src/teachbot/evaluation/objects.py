"""``teachbot evaluate objects``: object learning on COIL views, seed 002 Table 3 protocol.

Per object, 15 training views and the rest for testing, split by blocks of
angle (three sectors of the turntable circle; in each the first five poses
train, the others test). Precision and recall as seed 002 §5.2 defines them
(tp right class, fp wrong class, fn confidence < 0.45) for each learner type
voting alone, for the hybrid ensemble, and for a plain baseline run on the
same split: 1-nearest-neighbour on the raw pixels of the whole image
(its "confidence" is always 1, so its recall equals its precision).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np
from sklearn.neighbors import KNeighborsClassifier
from threadpoolctl import threadpool_limits
from tqdm import tqdm

from teachbot.config import Settings
from teachbot.learning.datasets import SUBSETS, angle_block_split, load_labelled_dir, read_labels
from teachbot.learning.ensemble import (
    LEARNER_TYPES,
    UNKNOWN,
    VOTES,
    HybridEnsemble,
    seed_learners,
)
from teachbot.learning.metrics import seed_precision_recall
from teachbot.learning.novelty import NoveltyParams
from teachbot.vision.image import read_image

#: Seed 002 Table 3 (left: all ten objects, right: similar objects).
SEED_TABLE_3 = {
    "all": {
        "pixel pattern": (0.590, 0.976),
        "colour & texture": (0.984, 1.000),
        "standardised SURF": (0.391, 0.895),
        "ensemble": (0.979, 0.939),
    },
    "similar": {
        "pixel pattern": (0.644, 1.000),
        "colour & texture": (0.893, 1.000),
        "standardised SURF": (0.621, 1.000),
        "ensemble": (1.000, 1.000),
    },
}


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "objects",
        help="object learning: precision/recall per learner type and for the ensemble",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument(
        "--data",
        metavar="DIR",
        help="directory with images and labels.csv (file,label,pose_deg); "
        "default: <data_dir>/coil-100",
    )
    group = p.add_mutually_exclusive_group()
    group.add_argument(
        "--objects", type=int, metavar="N", help="use the first N objects in labels.csv order"
    )
    group.add_argument(
        "--subset",
        choices=[*SUBSETS, "all"],
        default="all",
        help="named COIL-100 subset (default all)",
    )
    p.add_argument(
        "--pose-step",
        type=float,
        default=15.0,
        metavar="DEG",
        help="keep poses that are multiples of DEG (default 15: COIL-20's 72 poses "
        "become 24 like COIL-100's); 0 keeps all",
    )
    p.add_argument("--train", type=int, default=15, help="training views per object (15)")
    p.add_argument("--blocks", type=int, default=3, help="angle blocks per object (3)")
    p.add_argument(
        "--vote",
        choices=VOTES,
        default="mean",
        help="ensemble vote: weighted mean (default) or seed eq. (1) as printed",
    )
    p.add_argument(
        "--stop",
        choices=("sample", "output"),
        default="sample",
        help="RPROP stop rule: error summed per sample (default) or the seed's mean over outputs",
    )
    p.add_argument(
        "--keypoints",
        choices=("sift", "orb"),
        default="orb",
        help="detector of the keypoint hash learners (default orb)",
    )
    p.add_argument(
        "--outputs",
        choices=("normalised", "raw"),
        default="normalised",
        help="what RPROP learners vote with: outputs divided by their sum (default) or "
        "the raw sigmoid outputs (the seed's o)",
    )
    p.add_argument(
        "--unseen",
        type=int,
        default=0,
        metavar="K",
        help="never teach the last K selected objects; report how many of their views "
        'come out "unknown" (open set)',
    )
    p.add_argument("--zernike", type=int, default=0, metavar="K",
                   help="add K neuro-Zernike shape learners (not in the seed; slow features)")
    p.add_argument("--weights", default="", metavar="F=G,...",
                   help="learner weights g per feature type, e.g. keypoint_orb=0.5 "
                        "(default 1 for all)")
    p.add_argument("--novelty", type=float, default=0.0, metavar="MARGIN",
                   help='add a row for the ensemble with the calibrated "unknown" '
                   "(teachbot.learning.novelty, colour & texture and TinyPic distances, "
                   "MARGIN times the leave-one-out radius; not in the seed; default off)")
    p.add_argument("--seed", type=int, default=0, help="random seed of the learners")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def _select_labels(directory: Path, args: argparse.Namespace) -> list[str] | None:
    if args.objects:
        if args.objects < 2:
            raise ValueError(f"--objects must be at least 2, got {args.objects}")
        order = list(dict.fromkeys(r[1] for r in read_labels(directory)))
        if args.objects > len(order):
            raise ValueError(f"--objects {args.objects}: {directory} has only {len(order)}")
        return order[: args.objects]
    if args.subset != "all":
        return list(SUBSETS[args.subset])
    return None


def _parse_weights(text: str) -> dict[str, float]:
    weights = {}
    for item in filter(None, (t.strip() for t in text.split(","))):
        name, sep, value = item.partition("=")
        try:
            weights[name.strip()] = float(value)
        except ValueError:
            sep = ""
        if not sep:
            raise ValueError(f"--weights item {item!r} is not FEATURE=NUMBER")
    return weights


def _novelty_params(margin: float) -> NoveltyParams:
    if not margin > 0:
        raise ValueError(f"--novelty must be a margin > 0, got {margin}")
    return NoveltyParams(combine="max", margin=margin,
                         weights=(("colour_texture", 1.0), ("tiny_pic", 1.0)))


def raw_pixel_baseline(
    directory: Path, files: list[str], y: np.ndarray, train: np.ndarray, test: np.ndarray
) -> dict:
    """1-NN on the whole image's raw pixels (no segmentation, no features)."""
    raw = np.stack([read_image(directory / f).reshape(-1) for f in files]).astype(np.float32)
    t0 = time.perf_counter()
    knn = KNeighborsClassifier(n_neighbors=1).fit(raw[train], y[train])
    pred = knn.predict(raw[test])
    pr = seed_precision_recall(y[test], pred, np.ones(test.size))
    return {**pr.to_dict(), "seconds": time.perf_counter() - t0}


def evaluate(directory: Path, args: argparse.Namespace) -> dict:
    labels = _select_labels(directory, args)
    bar = lambda rows: tqdm(rows, desc="read", unit="img", file=sys.stderr, disable=None)  # noqa: E731
    views = load_labelled_dir(
        directory, labels=labels, pose_step_deg=args.pose_step or None, progress=bar
    )
    y = np.array([v.label for v in views])
    poses = np.array([v.pose_deg for v in views])
    train, test = angle_block_split(y, poses, n_train=args.train, n_blocks=args.blocks)
    order = list(dict.fromkeys(y.tolist()))
    if not 0 <= args.unseen <= len(order) - 2:
        raise ValueError(f"--unseen must leave at least 2 objects to teach, got {args.unseen} "
                         f"of {len(order)}")
    unseen_labels = order[len(order) - args.unseen :] if args.unseen else []
    is_unseen = np.isin(y, unseen_labels)
    unseen = np.flatnonzero(is_unseen)
    train, test = train[~is_unseen[train]], test[~is_unseen[test]]
    learners = seed_learners(
        keypoint_feature=f"keypoint_{args.keypoints}",
        zernike=args.zernike,
        weights=_parse_weights(args.weights),
        random_state=args.seed,
        error_per=args.stop,
    )
    ens = HybridEnsemble(learners, vote=args.vote, outputs=args.outputs)
    t0 = time.perf_counter()
    feats = {name: [] for name in ens.feature_names}
    for v in tqdm(views, desc="features", unit="roi", file=sys.stderr, disable=None):
        for name in ens.feature_names:
            feats[name].append(ens.extractors[name](v.roi))
    feats = {k: np.stack(v).astype(np.float32) for k, v in feats.items()}
    t_feat = (time.perf_counter() - t0) / len(views)
    t0 = time.perf_counter()
    ens.fit_features({k: v[train] for k, v in feats.items()}, y[train])
    t_fit = time.perf_counter() - t0
    test_feats = {k: v[test] for k, v in feats.items()}
    rows = {}
    for feature in ens.feature_names:
        pred, conf = ens.decide(
            ens.predict_proba_features(test_feats, members=ens.members_of_type(feature))
        )
        rows[LEARNER_TYPES.get(feature, feature)] = {
            **seed_precision_recall(y[test], pred, conf).to_dict(),
            "learners": len(ens.members_of_type(feature)),
        }
    t0 = time.perf_counter()
    pred, conf = ens.decide(ens.predict_proba_features(test_feats))
    t_pred = (time.perf_counter() - t0) / test.size
    rows["ensemble"] = {
        **seed_precision_recall(y[test], pred, conf).to_dict(),
        "learners": len(ens.learners),
    }
    # Every test view the ensemble did not get right and confident (fp or fn).
    misses = [
        {"file": views[i].file, "label": str(y[i]), "predicted": str(p), "confidence": float(c)}
        for i, p, c in zip(test, pred, conf, strict=True)
        if p != y[i] or c < ens.threshold
    ]
    novel_name = "ensemble + calibrated unknown"
    if args.novelty:
        ens.set_novelty(_novelty_params(args.novelty))
        pred_n, conf_n = ens.decide(ens.predict_proba_features(test_feats),
                                    novelty=ens.novelty_scores(test_feats))
        rows[novel_name] = {**seed_precision_recall(y[test], pred_n, conf_n).to_dict(),
                            "learners": len(ens.learners), "margin": args.novelty}
    open_set = None
    if unseen.size:
        # Views of objects never taught: the right answer is "unknown".
        unseen_feats = {k: v[unseen] for k, v in feats.items()}
        open_set = {"objects": unseen_labels, "views": int(unseen.size)}
        for name, members in [
            *((LEARNER_TYPES.get(f, f), ens.members_of_type(f)) for f in ens.feature_names),
            ("ensemble", None),
        ]:
            u_pred, _ = ens.decide(ens.predict_proba_features(unseen_feats, members=members))
            open_set[name] = {"unknown_rate": float(np.mean(u_pred == UNKNOWN))}
        if args.novelty:
            u_pred, _ = ens.decide(ens.predict_proba_features(unseen_feats),
                                   novelty=ens.novelty_scores(unseen_feats))
            open_set[novel_name] = {"unknown_rate": float(np.mean(u_pred == UNKNOWN))}
    baseline = raw_pixel_baseline(directory, [v.file for v in views], y, train, test)
    per_block = args.train // args.blocks
    return {
        "data": str(directory),
        "objects": int(np.unique(y).size) - len(unseen_labels),
        "views": len(views),
        "train_views": int(train.size),
        "test_views": int(test.size),
        "split": (
            f"per object, poses sorted by angle and cut into {args.blocks} equal "
            f"sectors; the first {per_block} poses of each sector train, the rest "
            f"test ({args.train} training views per object)"
        ),
        "vote": args.vote,
        "outputs": args.outputs,
        "stop_rule": args.stop,
        "keypoints": args.keypoints,
        "weights": {s.name: s.weight for s in ens.learners},
        "threshold": ens.threshold,
        "results": rows,
        "baseline_1nn_raw_pixels": baseline,
        "seconds": {"features_per_roi": t_feat, "fit": t_fit, "classify_per_roi": t_pred},
        "ensemble_misses": misses,
        "unseen_objects": open_set,
    }


def _print_table(report: dict) -> None:
    print(
        f"data: {report['data']}  objects: {report['objects']}  views: {report['views']} "
        f"(train {report['train_views']}, test {report['test_views']})"
    )
    print(f"split: {report['split']}")
    print(
        f"vote: {report['vote']} ({report['outputs']} outputs)  stop rule: "
        f"{report['stop_rule']}  "
        f"unknown below confidence {report['threshold']}"
    )
    print(f"{'classifier':<28}{'precision':>10}{'recall':>8}{'tp':>6}{'fp':>6}{'fn':>6}")
    rows = dict(report["results"])
    rows["baseline: 1-NN raw pixels"] = report["baseline_1nn_raw_pixels"]
    for name, r in rows.items():
        print(
            f"{name:<28}{r['precision']:>10.3f}{r['recall']:>8.3f}"
            f"{r['tp']:>6}{r['fp']:>6}{r['fn']:>6}"
        )
    open_set = report.get("unseen_objects")
    if open_set:
        print(f"never taught: {len(open_set['objects'])} objects, {open_set['views']} views; "
              'share answered "unknown" (higher is better):')
        for name, r in open_set.items():
            if isinstance(r, dict):
                print(f"  {name:<26}{r['unknown_rate']:>10.3f}")
    s = report["seconds"]
    print(
        f"time: features {s['features_per_roi'] * 1e3:.2f} ms/RoI, training "
        f"{s['fit']:.2f} s, ensemble vote {s['classify_per_roi'] * 1e3:.3f} ms/RoI"
    )


def run(args: argparse.Namespace, settings: Settings) -> int:
    directory = Path(args.data) if args.data else Path(settings.data_dir) / "coil-100"
    try:
        # One BLAS thread: the 2 shared cores are faster without oversubscription.
        with threadpool_limits(1):
            report = evaluate(directory, args)
    except ValueError as exc:
        print(f"teachbot evaluate objects: {exc}", file=sys.stderr)
        return 2
    if args.json:
        print(json.dumps(report, indent=2))
    else:
        _print_table(report)
    return 0
