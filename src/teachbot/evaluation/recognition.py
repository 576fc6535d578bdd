"""``teachbot evaluate recognition``: the robot learns objects from its own camera.

For each seed a scene is built with four objects on the floor in front of
the robot (:func:`recognition_scene`): two to teach, ``A`` and ``B``, of the
same colour and different kinds; ``U1``, never taught, of that colour too and
a third kind; ``U2``, never taught, of another colour. The person "points" at
an object (the evaluation gives the robot the object's centre pixel in the
head camera, from ground truth: that is the dialogue's choice of object, not
the robot's learning), and the robot does the rest itself
(:mod:`teachbot.agent.recognition`): it finds the object with the head
camera's depth, takes its own views with the arm camera and trains.

Protocol per seed:

1. *two labels*: teach ``A`` and ``B``; the robot then turns and backs off a
   little (new viewpoint), and recognises all four objects from new views
   (other elevations than the teaching ones). Right answers: ``A``, ``B``,
   unknown, unknown.
2. *one label*: a fresh memory taught ``A`` only; right answers ``A`` for
   ``A`` and unknown for ``B``, ``U1`` and ``U2``.

The camera ensemble's parameters
(:data:`teachbot.agent.appearance.CAMERA_NOVELTY` and ``CAMERA_WEIGHTS``)
were chosen on seeds 0-39 (``--first 0 --seeds 40``); seeds 1000-1029 were
looked at during development; seeds 2000-2029 were the first version's
held-out seeds and have been looked at since (they showed the failures the
3-D shape feature addresses); the held-out figures are seeds 3000 onwards
(the default). Ground truth judges the answers and checks that no object
was displaced by more than 2 cm while the robot took its views.

The robot's part of a seed (:func:`collect_views`) does not depend on the
ensemble's answers, so :func:`judge_views` can judge the same views with any
ensemble (how the parameters were tuned).
"""

from __future__ import annotations

import math
import time
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from teachbot.config import Settings
from teachbot.evaluation.progress import Progress, tracked

#: Colours whose objects the evaluation builds (the simulator's colour table).
COLOURS = ("red", "green", "blue", "yellow", "cyan", "magenta", "orange", "black", "white")
#: Tuned on these seeds; seen during development; held-out seeds start at HELD_OUT_FIRST.
TUNE_SEEDS = range(0, 40)
DEVELOPMENT_SEEDS = range(1000, 1030)
#: The first version's held-out seeds, looked at while building the 3-D feature.
LOOKED_AT_SEEDS = range(2000, 2030)
HELD_OUT_FIRST = 3000


def recognition_scene(seed: int):
    """The seeded four-object scene: ``A``, ``B``, ``U1`` of one colour and three
    kinds, ``U2`` of another colour; names ``A_<colour>_<kind>`` etc.

    Objects stand 0.42-0.58 m from the robot at bearings within 34 degrees of
    straight ahead and at least 19 degrees apart, so all are in the head
    camera's view and driving to one does not push another.
    """
    from teachbot.robot.sim.scenes import KINDS, Scene, make_object

    rng = np.random.default_rng(seed)
    colour, other = (str(c) for c in rng.choice(COLOURS, size=2, replace=False))
    k_a, k_b, k_u1 = (str(k) for k in rng.choice(KINDS, size=3, replace=False))
    k_u2 = str(rng.choice(KINDS))
    # four bearings in [-0.6, 0.6] rad, at least 0.33 rad (19 degrees) apart
    gap = 0.33
    slack = np.sort(rng.uniform(0.0, 1.2 - 3 * gap, size=4))
    bearings = -0.6 + slack + gap * np.arange(4)
    bearings = rng.permutation(bearings)
    objects = []
    for role, kind, col, bearing in zip(("A", "B", "U1", "U2"), (k_a, k_b, k_u1, k_u2),
                                        (colour, colour, colour, other), bearings, strict=True):
        r = rng.uniform(0.42, 0.58)
        objects.append(make_object(kind, col, (r * math.cos(bearing), r * math.sin(bearing)),
                                   yaw=float(rng.uniform(-math.pi, math.pi)), rng=rng,
                                   name=f"{role}_{col}_{kind}"))
    return Scene(objects=objects, seed=seed)


def pointed_object(world, name: str):
    """The SeenObject the person means: the object's centre pixel in the head camera
    (ground truth stands in for the dialogue's choice of object)."""
    from teachbot.dialogue.ports import SeenObject

    frame = world.frame("scene", depth=False)
    k = frame.intrinsics
    mask = world.truth.segmentation("scene")[name]
    if mask.sum() == 0:
        return None
    ys, xs = np.nonzero(mask)
    obj = world.scene.get(name)
    return SeenObject(id=name, colour=obj.colour, shape=None,
                      position=(float(xs.mean()) / k.width, float(ys.mean()) / k.height))


def move_a_little(world, rng: np.random.Generator) -> None:
    """Turn by up to 0.12 rad and back off 3-8 cm: the robot has moved."""
    from teachbot.agent.recognition import drive_by, turn_by

    turn_by(world, float(rng.uniform(-0.12, 0.12)), 1.0)
    drive_by(world, -float(rng.uniform(0.03, 0.08)), 0.2)
    world.wait(0.2)


def collect_views(seed: int, *, gl_backend: str | None = None,
                  params: object | None = None) -> dict:
    """Run one seed's robot part: teach views of ``A`` and ``B``, the move, and
    the recognition views of all four objects, as the robot takes them
    (:func:`teachbot.agent.recognition.locate` and ``take_views``).

    The views do not depend on what the ensemble answers, so one collection
    serves every ensemble (:func:`judge_views`).

    Returns
    -------
    dict
        ``seed``, ``objects`` (names A, B, U1, U2), ``colours`` (the pointed
        objects' colours), ``teach`` and ``look`` (name -> list of RoiPic),
        ``displaced_max_m`` and ``sim_seconds``.
    """
    from teachbot.agent.recognition import ViewParams, locate
    from teachbot.agent.skills.views import take_views
    from teachbot.robot.sim.world import SimWorld

    views = params if isinstance(params, ViewParams) else ViewParams()
    scene = recognition_scene(seed)
    names = [o.name for o in scene.objects]
    out: dict = {"seed": seed, "objects": names, "colours": {}, "teach": {}, "look": {}}

    def look(world, name: str, recognise: bool) -> list:
        seen = pointed_object(world, name)
        if seen is None:
            return []
        out["colours"][name] = seen.colour
        centre = locate(world, seen, params=views)
        if centre is None:
            return []
        return take_views(world, centre, params=views, recognise=recognise).rois

    with SimWorld(scene, gl_backend=gl_backend) as world:
        start = {n: world.truth.object_position(n)[:2].copy() for n in names}
        for name in names[:2]:
            out["teach"][name] = look(world, name, False)
        move_a_little(world, np.random.default_rng(seed + 7))
        for name in names:
            out["look"][name] = look(world, name, True)
        out["displaced_max_m"] = max(
            float(np.linalg.norm(world.truth.object_position(n)[:2] - p))
            for n, p in start.items())
        out["sim_seconds"] = world.time
    return out


def judge_views(collected: dict, ensemble_factory=None) -> dict:
    """One seed's answers (module docstring) from :func:`collect_views`' views,
    through :class:`~teachbot.agent.appearance.CameraAppearance` (its
    ``learn_views`` / ``recognise_views``) with ``ensemble_factory``
    (default :func:`~teachbot.agent.appearance.camera_ensemble`)."""
    from teachbot.agent.appearance import CameraAppearance, camera_ensemble

    factory = ensemble_factory or camera_ensemble
    names = collected["objects"]
    a, b = names[0], names[1]
    colours = collected["colours"]
    two = CameraAppearance(ensemble_factory=factory)
    one = CameraAppearance(ensemble_factory=factory)
    row: dict = {"seed": collected["seed"], "objects": names, "two": {}, "one": {},
                 "views": {n: len(collected["teach"][n]) for n in (a, b)}}
    for name in (a, b):
        rois = collected["teach"][name]
        if rois:
            two.learn_views(rois, name, colour=colours.get(name))
            if name == a:
                one.learn_views(rois, a, colour=colours.get(name))
    for name in names:
        rois = collected["look"][name]
        for setting, app in (("two", two), ("one", one)):
            answer = app.recognise_views(rois, colour=colours.get(name))
            row[setting][name] = None if answer is None else answer[0]
    row["displaced_max_m"] = collected["displaced_max_m"]
    row["sim_seconds"] = collected["sim_seconds"]
    taught = {"two": {a, b}, "one": {a}}
    for setting in ("two", "one"):
        row[f"{setting}_right"] = {
            n: (row[setting][n] == n) if n in taught[setting] else (row[setting][n] is None)
            for n in names
        }
    return row


def evaluate_seed(seed: int, *, gl_backend: str | None = None) -> dict:
    """One seed's protocol (module docstring); answers per object and setting."""
    return judge_views(collect_views(seed, gl_backend=gl_backend))


def summarise(rows: list[dict]) -> dict:
    """Shares of right answers: taught objects told apart, untaught ones unknown."""
    def share(setting: str, roles: tuple[str, ...]) -> float:
        hits = [r[f"{setting}_right"][n] for r in rows for n in r["objects"]
                if n.split("_", 1)[0] in roles]
        return float(np.mean(hits)) if hits else float("nan")

    return {
        "two_labels": {
            "taught_told_apart": share("two", ("A", "B")),
            "untaught_unknown": share("two", ("U1", "U2")),
            "untaught_same_colour_unknown": share("two", ("U1",)),
            "untaught_other_colour_unknown": share("two", ("U2",)),
        },
        "one_label": {
            "taught_recognised": share("one", ("A",)),
            "others_unknown": share("one", ("B", "U1", "U2")),
        },
        "displaced_over_2cm": int(sum(r["displaced_max_m"] > 0.02 for r in rows)),
    }


# evaluate_recognition measures and returns a RecognitionReport;
# teachbot.interfaces.evaluate.recognition parses the options and prints (issue 11 §1).


@dataclass(frozen=True)
class RecognitionParams:
    """Which seeds ``evaluate recognition`` runs (defaults = the command's defaults).

    Parameters
    ----------
    first : int
        First seed (default: the first held-out seed).
    seeds : int
        Number of seeds, >= 1.
    """

    first: int = HELD_OUT_FIRST
    seeds: int = 30

    def __post_init__(self) -> None:
        if isinstance(self.first, bool) or not isinstance(self.first, int) or self.first < 0:
            raise ValueError(f"--first must be a whole number >= 0, got {self.first!r}")
        if isinstance(self.seeds, bool) or not isinstance(self.seeds, int) or self.seeds < 1:
            raise ValueError(f"--seeds must be >= 1, got {self.seeds!r}")


@dataclass(frozen=True)
class RecognitionReport:
    """Shares of right answers (:func:`summarise`) and one row per seed
    (:func:`judge_views`); ``held_out``: no seed was used in tuning or development."""

    seeds: list[int]
    held_out: bool
    two_labels: dict[str, float]
    one_label: dict[str, float]
    displaced_over_2cm: int
    wall_seconds: float
    rows: list[dict[str, Any]]

    def to_dict(self) -> dict[str, Any]:
        """The ``--json`` object."""
        return asdict(self)


def evaluate_recognition(params: RecognitionParams, settings: Settings, *,
                         progress: Progress | None = None) -> RecognitionReport:
    """Run the protocol (module docstring) on seeds ``first`` .. ``first + seeds - 1``.

    Parameters
    ----------
    params : RecognitionParams
        The seeds.
    settings : Settings
        Gives the simulator's ``gl_backend``.
    progress : callable, optional
        ``progress("recognition", done, total)`` after each scene.

    Returns
    -------
    RecognitionReport
    """
    gl = getattr(getattr(settings, "sim", None), "gl_backend", None)
    t0 = time.perf_counter()
    seeds = range(params.first, params.first + params.seeds)
    rows = [evaluate_seed(seed, gl_backend=gl)
            for seed in tracked(seeds, "recognition", progress)]
    seen = set(TUNE_SEEDS) | set(DEVELOPMENT_SEEDS) | set(LOOKED_AT_SEEDS)
    return RecognitionReport(
        seeds=[seeds.start, seeds.stop - 1],
        held_out=not seen & set(seeds),
        **summarise(rows),
        wall_seconds=time.perf_counter() - t0,
        rows=rows,
    )
