"""``teachbot evaluate perception``: every object, its 3-D kind and its RoI, from
the simulator's head camera (issue 10 §3).

For each seeded scene (``random_scene(seed)``, objects in front of the robot)
the head camera's RGB-D frame goes through
:func:`teachbot.vision.rgbd.regions_from_rgbd`. Every object with at least
``--min-pixels`` visible pixels in the simulator's segmentation is matched to
the region that covers most of its pixels. Reported, by ground truth:

* detection recall (an object is found when its region's mask has IoU >= 0.5
  with its visible pixels), for black, white and chromatic objects apart;
* kind accuracy per kind (a missed object counts as wrong), also over the
  objects not cut by the image border;
* colour accuracy of the found objects;
* the RoI quality q of seed 002 eq. 2 (mean, min; a missed object gives 0);
* regions matched to no object (false positives);
* the same recall and q for the chromatic-only extraction
  (:func:`teachbot.vision.segment.extract_regions`) as the baseline, and, with
  ``--mono``, for the RGB-only background-difference path (against a frame of
  the empty floor from the same pose).

The kind rules' thresholds were set on seeds 0-39 (the "tuned" range);
``--seeds`` and ``--held-out`` take ranges like ``0-49`` or ``100-199``, and
both ranges are reported apart. Goals: >= 95 % per kind, q >= 0.97.
"""

from __future__ import annotations

import json
import time
from collections import Counter, defaultdict
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from teachbot.config import Settings
from teachbot.evaluation.progress import Progress, tracked

GOAL_KIND = 0.95
GOAL_Q = 0.97
SEED_BEST_Q = 0.960
TUNED_SEEDS = "0-39"


def parse_seeds(text: str) -> list[int]:
    """``"0-49"``, ``"3"`` or ``"0-9,20-29"`` -> the seeds; ValueError says what is accepted."""
    seeds: list[int] = []
    for part in text.split(","):
        part = part.strip()
        try:
            if "-" in part:
                a, b = (int(x) for x in part.split("-", 1))
                if b < a:
                    raise ValueError
                seeds.extend(range(a, b + 1))
            else:
                seeds.append(int(part))
        except ValueError:
            raise ValueError(
                f"bad seed range {part!r}: use N, A-B (A <= B) or a comma list like 0-9,20-29"
            ) from None
    if any(s < 0 for s in seeds):
        raise ValueError(f"seeds must be >= 0, got {text!r}")
    return seeds


def _box(mask: np.ndarray) -> tuple[int, int, int, int]:
    ys, xs = np.nonzero(mask)
    return int(xs.min()), int(ys.min()), int(xs.max() - xs.min() + 1), int(ys.max() - ys.min() + 1)


def match_regions(truth: dict[str, np.ndarray], masks: list[np.ndarray]
                  ) -> tuple[dict[str, int | None], int]:
    """For each true object the index of the region covering most of its pixels
    (None when no region touches it), and how many regions matched no object."""
    out: dict[str, int | None] = {}
    used: set[int] = set()
    for name, m in truth.items():
        overlaps = [int(np.count_nonzero(m & r)) for r in masks]
        best = int(np.argmax(overlaps)) if overlaps else -1
        out[name] = best if best >= 0 and overlaps[best] > 0 else None
        if out[name] is not None:
            used.add(best)
    return out, len(masks) - len(used)


def score_frame(scene, truth_masks: dict[str, np.ndarray], regions, *, min_pixels: int,
                found_iou: float = 0.5) -> tuple[list[dict], int]:
    """Per-object rows (kind, colour, found, q, border) for one frame's regions."""
    from teachbot.vision.metrics import roi_quality
    from teachbot.vision.rgbd import region_mask_iou

    truth = {n: m for n, m in truth_masks.items() if m.sum() >= min_pixels}
    shape = next(iter(truth_masks.values())).shape if truth_masks else (0, 0)
    masks = [r.mask_in_frame(shape) for r in regions]
    matched, _ = match_regions(truth, masks)
    # a false positive covers no object at all (a sliver under min_pixels is still one)
    _, false_pos = match_regions(truth_masks, masks)
    rows = []
    for name, m in truth.items():
        obj = scene.get(name)
        i = matched[name]
        box = _box(m)
        border = box[0] == 0 or box[1] == 0 or box[0] + box[2] == shape[1] or \
            box[1] + box[3] == shape[0]
        if i is None:
            rows.append({"object": name, "kind": obj.kind, "colour": obj.colour, "found": False,
                         "iou": 0.0, "q": 0.0, "kind_found": None, "colour_found": None,
                         "border": border, "pixels": int(m.sum())})
            continue
        r = regions[i]
        iou = region_mask_iou(m, masks[i])
        rows.append({"object": name, "kind": obj.kind, "colour": obj.colour,
                     "found": iou >= found_iou, "iou": iou, "q": roi_quality(r.bbox, box),
                     "kind_found": r.kind, "kind_confidence": r.kind_confidence,
                     "colour_found": r.colour, "border": border, "pixels": int(m.sum())})
    return rows, false_pos


def summarise(rows: list[dict], false_pos: int, seeds: list[int], seconds: list[float]) -> dict:
    """Recall, kind accuracy per kind, colour accuracy and q over rows."""
    def recall(sel):
        sel = list(sel)
        return (sum(r["found"] for r in sel) / len(sel)) if sel else None

    per_kind: dict[str, dict] = {}
    confusion: dict[str, Counter] = defaultdict(Counter)
    for r in rows:
        ok = r["found"] and r["kind_found"] == r["kind"]
        d = per_kind.setdefault(r["kind"], {"n": 0, "correct": 0, "n_inside": 0,
                                            "correct_inside": 0})
        d["n"] += 1
        d["correct"] += ok
        if not r["border"]:
            d["n_inside"] += 1
            d["correct_inside"] += ok
        confusion[r["kind"]][r["kind_found"] if r["found"] else "missed"] += 1
    for d in per_kind.values():
        d["accuracy"] = d["correct"] / d["n"]
        d["accuracy_inside"] = d["correct_inside"] / d["n_inside"] if d["n_inside"] else None
    found = [r for r in rows if r["found"]]
    qs = np.array([r["q"] for r in rows]) if rows else np.zeros(1)
    return {
        "seeds": f"{seeds[0]}-{seeds[-1]}" if seeds else "", "scenes": len(seeds),
        "objects": len(rows),
        "recall": recall(rows),
        "recall_black": recall(r for r in rows if r["colour"] == "black"),
        "recall_white": recall(r for r in rows if r["colour"] == "white"),
        "recall_chromatic": recall(r for r in rows if r["colour"] not in ("black", "white")),
        "kind_accuracy": sum(r["found"] and r["kind_found"] == r["kind"] for r in rows)
        / max(1, len(rows)),
        "per_kind": dict(sorted(per_kind.items())),
        "min_kind_accuracy": min((d["accuracy"] for d in per_kind.values()), default=None),
        "confusion": {k: dict(v) for k, v in sorted(confusion.items())},
        "colour_accuracy": sum(r["colour_found"] == r["colour"] for r in found)
        / max(1, len(found)),
        "q_mean": float(qs.mean()), "q_min": float(qs.min()),
        "q_mean_inside": float(np.mean([r["q"] for r in rows if not r["border"]]))
        if any(not r["border"] for r in rows) else None,
        "false_positives": false_pos,
        "ms_per_frame": 1000 * float(np.mean(seconds)) if seconds else None,
    }


VIEWS = ("front", "around", "table")


def view_scene(seed: int, view: str):
    """The scene of one seed for a view, and the object to put on the table (or None).

    ``front``: ``random_scene(seed)``, the robot at its start pose. ``around``:
    objects anywhere around the robot, which is turned towards one of them
    (drawn from the seed). ``table``: the front scene plus one more object of an
    unused colour to stand on the table top, the robot turned to face the table.
    """
    import math

    from teachbot.robot.sim.scenes import COLOUR_RGBA, KINDS, PLACES, make_object, random_scene

    if view not in VIEWS:
        raise ValueError(f"view must be one of {', '.join(VIEWS)}, got {view!r}")
    rng = np.random.default_rng(seed + 7919)
    if view == "front":
        return random_scene(seed), None
    if view == "around":
        scene = random_scene(seed, layout="around")
        target = scene.objects[int(rng.integers(len(scene.objects)))]
        yaw = math.atan2(target.position[1], target.position[0]) + rng.uniform(-0.3, 0.3)
        scene.robot_pose = (0.0, 0.0, float(yaw))
        return scene, None
    scene = random_scene(seed)
    used = {o.colour for o in scene.objects}
    colour = str(rng.choice([c for c in COLOUR_RGBA if c not in used]))
    kind = str(rng.choice(list(KINDS)))
    tx, ty, _ = PLACES["table"]
    extra = make_object(kind, colour, (tx, ty), yaw=float(rng.uniform(-math.pi, math.pi)), rng=rng)
    scene.objects.append(extra)
    scene.robot_pose = (0.0, 0.0, math.atan2(ty, tx))
    return scene, extra


def stand_on_table(world, obj) -> None:
    """Lift ``obj`` onto the table top by its free joint and let it settle
    (ground-truth handle of the evaluation, like the skills evaluation's pusher)."""
    from teachbot.robot.sim.scenes import PLACES

    mj = world._mj
    joint = mj.mj_name2id(world.model, mj.mjtObj.mjOBJ_JOINT, f"{obj.name}_free")
    adr = int(world.model.jnt_qposadr[joint])
    world.data.qpos[adr + 2] = PLACES["table"][2] + obj.height / 2 + 0.002
    mj.mj_forward(world.model, world.data)
    world.wait(0.3)


def evaluate_range(seeds: list[int], *, settings: Settings, min_pixels: int = 30,
                   mono: bool = False, progress: Progress | None = None,
                   desc: str = "perception", view: str = "front") -> dict:
    """Run the RGB-D pipeline, the chromatic baseline (and the mono path) over ``seeds``."""
    from teachbot.robot.sim.scenes import Scene
    from teachbot.robot.sim.world import SimWorld
    from teachbot.vision.rgbd import regions_from_background, regions_from_rgbd
    from teachbot.vision.segment import extract_regions

    size = (settings.sim.width, settings.sim.height)
    gl = settings.sim.gl_backend or None
    rows, base_rows, mono_rows = [], [], []
    fp = base_fp = mono_fp = 0
    seconds, base_seconds = [], []
    backgrounds: dict[tuple, np.ndarray] = {}
    for seed in tracked(seeds, desc, progress):
        scene, on_table = view_scene(seed, view)
        with SimWorld(scene, scene_size=size, gl_backend=gl) as world:
            if on_table is not None:
                stand_on_table(world, on_table)
            frame = world.frame("scene", depth=True)
            truth = world.truth.segmentation("scene")
        if mono and scene.robot_pose not in backgrounds:
            # the empty floor (and table) from the same pose
            with SimWorld(Scene(robot_pose=scene.robot_pose), scene_size=size,
                          gl_backend=gl) as empty:
                backgrounds[scene.robot_pose] = empty.frame("scene", depth=False).rgb
        background = backgrounds.get(scene.robot_pose)
        t0 = time.perf_counter()
        regions = regions_from_rgbd(frame.rgb, frame.depth, frame.intrinsics, frame.pose)
        seconds.append(time.perf_counter() - t0)
        r, f = score_frame(scene, truth, regions, min_pixels=min_pixels)
        rows += [dict(x, seed=seed) for x in r]
        fp += f
        t0 = time.perf_counter()
        base = extract_regions(frame.rgb)
        base_seconds.append(time.perf_counter() - t0)
        r, f = score_frame(scene, truth, base, min_pixels=min_pixels)
        base_rows += r
        base_fp += f
        if background is not None:
            r, f = score_frame(scene, truth, regions_from_background(frame.rgb, background),
                               min_pixels=min_pixels)
            mono_rows += r
            mono_fp += f
    out = summarise(rows, fp, seeds, seconds)
    out["view"] = view
    base = summarise(base_rows, base_fp, seeds, base_seconds)
    out["chromatic_baseline"] = {k: base[k] for k in (
        "recall", "recall_black", "recall_white", "recall_chromatic", "q_mean", "false_positives",
        "ms_per_frame")}
    if mono:
        m = summarise(mono_rows, mono_fp, seeds, [])
        out["mono_background"] = {k: m[k] for k in (
            "recall", "recall_black", "recall_white", "recall_chromatic", "q_mean",
            "colour_accuracy", "false_positives")}
    out["misses"] = [
        {k: x[k] for k in ("seed", "object", "kind", "kind_found", "found", "iou", "border")}
        for x in rows if not (x["found"] and x["kind_found"] == x["kind"])
    ]
    return out


def _plain(value):
    """numpy scalars as Python numbers for JSON."""
    if isinstance(value, np.generic):
        return value.item()
    raise TypeError(f"not JSON serialisable: {type(value).__name__}")


@dataclass(frozen=True)
class PerceptionParams:
    """What ``evaluate perception`` measures on.

    Parameters
    ----------
    seeds : tuple of int
        Scene seeds of the main range (default 0-49).
    held_out : tuple of int
        A second range reported apart (default 100-199; empty to skip).
    min_pixels : int
        Smallest visible object counted, in pixels (>= 1).
    view : str
        One of :data:`VIEWS`: ``front``, ``around`` or ``table``.
    mono : bool
        Also evaluate the RGB-only background-difference path.
    """

    seeds: tuple[int, ...] = tuple(range(50))
    held_out: tuple[int, ...] = tuple(range(100, 200))
    min_pixels: int = 30
    view: str = "front"
    mono: bool = False

    def __post_init__(self) -> None:
        if not isinstance(self.seeds, tuple) or not isinstance(self.held_out, tuple):
            raise ValueError("seeds and held_out must be tuples of scene seeds")
        if not self.seeds:
            raise ValueError("seeds must name at least one scene seed")
        if any(isinstance(s, bool) or not isinstance(s, int) or s < 0
               for s in (*self.seeds, *self.held_out)):
            raise ValueError("seeds must be whole numbers >= 0")
        if isinstance(self.min_pixels, bool) or not isinstance(self.min_pixels, int) \
                or self.min_pixels < 1:
            raise ValueError("--min-pixels must be >= 1")
        if self.view not in VIEWS:
            raise ValueError(f"view must be one of {', '.join(VIEWS)}, got {self.view!r}")


@dataclass(frozen=True)
class PerceptionReport:
    """The figures of each seed range (:func:`evaluate_range`'s dicts: recall by colour
    class, kind accuracy per kind, q, false positives, misses, the baselines)."""

    tuned_on: str
    min_pixels: int
    main: dict[str, Any]
    held_out: dict[str, Any] | None = None
    wall_seconds: float = 0.0
    ranges: dict[str, dict[str, Any]] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        ranges = {"main": self.main}
        if self.held_out is not None:
            ranges["held_out"] = self.held_out
        object.__setattr__(self, "ranges", ranges)

    def to_dict(self) -> dict[str, Any]:
        """The ``--json`` object (numpy numbers as Python ones)."""
        out: dict[str, Any] = {"tuned_on": self.tuned_on, "min_pixels": self.min_pixels,
                               **self.ranges, "wall_seconds": self.wall_seconds}
        return json.loads(json.dumps(out, default=_plain))


def evaluate_perception(params: PerceptionParams, settings: Settings, *,
                        progress: Progress | None = None) -> PerceptionReport:
    """Run the RGB-D pipeline and its baselines over the main and held-out seeds.

    Parameters
    ----------
    params : PerceptionParams
        Seed ranges, smallest object, view and whether to run the mono path.
    settings : Settings
        The simulator's image size and GL backend.
    progress : callable, optional
        ``progress(stage, done, total)`` per scene, stages ``"seeds"`` and ``"held-out"``.

    Returns
    -------
    PerceptionReport
    """
    t0 = time.perf_counter()
    tuned = set(parse_seeds(TUNED_SEEDS))
    ranges = {}
    for key, seeds, desc in (("main", params.seeds, "seeds"),
                             ("held_out", params.held_out, "held-out")):
        if not seeds:
            continue
        ranges[key] = evaluate_range(list(seeds), settings=settings,
                                     min_pixels=params.min_pixels, mono=params.mono,
                                     progress=progress, desc=desc, view=params.view)
        ranges[key]["overlaps_tuning"] = bool(tuned & set(seeds))
    return PerceptionReport(tuned_on=TUNED_SEEDS, min_pixels=params.min_pixels,
                            main=ranges["main"], held_out=ranges.get("held_out"),
                            wall_seconds=time.perf_counter() - t0)
