"""``teachbot evaluate skills``: pointing and tracking in seeded MuJoCo scenes.

Pointing (:func:`teachbot.agent.skills.point_at`): for scenes ``--first`` ..
``--first + --scenes - 1`` (default 0-19) the robot points at a random object
of the scene; the simulator's ground truth gives the angle between the real
gripper axis (hand body -> grasp site) and the line to the object's true
centre, in 3-D and in the horizontal plane (bearing). Success: within
``--max-angle`` degrees (default 10) in 3-D.

Tracking (:func:`teachbot.agent.skills.track`): for ``--tracks`` seeds an
object of a random primitive kind and colour is put 0.3-0.6 m ahead, the robot
finds it, centres it in the arm camera, and then, while the evaluation pushes
the object (a ground-truth handle) at ``--speed`` m/s in a random direction,
keeps it centred for ``--seconds`` with the learned Q-policy. Reported: the
robot's mean and largest pixel offset of the object from the arm image's
centre, lost frames, and by ground truth the object's visible-pixel centroid
offset at the end and the grasp point's horizontal distance to the object.
The same pushes with the arm held still after centring (a policy that always
says CATCH) are the baseline.
"""

from __future__ import annotations

import math
import time
from collections import Counter, defaultdict
from dataclasses import dataclass
from typing import Any

import numpy as np

from teachbot.config import Settings
from teachbot.evaluation.judges import GOAL_POINT_DEG, Pusher, true_pointing_errors
from teachbot.evaluation.progress import Progress, Steps, tracked

# evaluate_skills measures and returns a SkillsReport; teachbot.interfaces.evaluate.skills
# parses the options and prints (issue 11 §1).



def _sim_options(settings: Settings) -> dict:
    return {"scene_size": (settings.sim.width, settings.sim.height),
            "gl_backend": settings.sim.gl_backend or None}


def evaluate_pointing(first: int, n_scenes: int, *, settings: Settings,
                      max_angle: float = GOAL_POINT_DEG, layout: str = "front",
                      mono: bool = False, progress: Progress | None = None) -> dict:
    """Point at a random object of each seeded scene; errors by ground truth."""
    from teachbot.agent.skills import GripParams, Target, point_at
    from teachbot.robot.sim.scenes import random_scene
    from teachbot.robot.sim.world import SimWorld

    rows = []
    for seed in tracked(range(first, first + n_scenes), "point", progress):
        scene = random_scene(seed, layout=layout)
        rng = np.random.default_rng(seed + 104729)
        obj = scene.objects[int(rng.integers(len(scene.objects)))]
        with SimWorld(scene, **_sim_options(settings)) as world:
            outcome = point_at(world, Target("point", obj.colour, obj.kind),
                               grip_params=GripParams(head_depth=not mono))
            error, bearing = true_pointing_errors(world, obj.name)
        rows.append({
            "seed": seed, "object": obj.name, "believed": outcome.success,
            "cause": outcome.failure_cause, "error_deg": error, "bearing_error_deg": bearing,
            "robot_error_deg": outcome.pointing_error_deg,
            "from_above": outcome.pointing_from_above,
            "search_turns": outcome.search_turns, "sim_seconds": outcome.sim_seconds,
            "wall_seconds": outcome.wall_seconds,
            "success": outcome.success and error <= max_angle,
        })
    errors = np.array([r["error_deg"] for r in rows])
    bearings = np.array([r["bearing_error_deg"] for r in rows])
    return {
        "scenes": n_scenes, "first_seed": first, "layout": layout, "mono": mono,
        "max_angle_deg": max_angle,
        "success_rate": float(np.mean([r["success"] for r in rows])),
        "false_beliefs": sum(r["believed"] != r["success"] for r in rows),
        "error_deg_mean": float(errors.mean()), "error_deg_median": float(np.median(errors)),
        "error_deg_max": float(errors.max()),
        "bearing_error_deg_mean": float(bearings.mean()),
        "bearing_error_deg_max": float(bearings.max()),
        "from_above": sum(r["from_above"] for r in rows),
        "searched": sum(r["search_turns"] > 0 for r in rows),
        "mean_sim_seconds": float(np.mean([r["sim_seconds"] for r in rows])),
        "mean_wall_seconds": float(np.mean([r["wall_seconds"] for r in rows])),
        "runs": rows,
    }


def hold_still_policy():
    """The baseline: a Q-table whose greedy action is always CATCH (the arm stays)."""
    from teachbot.control.qlearning import Action, QLearner

    learner = QLearner()
    learner.q[:, int(Action.CATCH) - 1] = 1.0
    return learner


def _track_once(seed: int, *, settings: Settings, seconds: float, speed: float,
                policy, threshold: float = 0.05) -> dict:
    from teachbot.agent.skills import Target, TrackParams, track
    from teachbot.robot.sim.scenes import COLOUR_RGBA, PRIMITIVE_KINDS, Scene, make_object
    from teachbot.robot.sim.world import SimWorld

    rng = np.random.default_rng(seed + 15485863)
    kind = str(rng.choice([k for k in PRIMITIVE_KINDS if k != "sphere"]))
    colour = str(rng.choice([c for c in COLOUR_RGBA if c not in ("black", "white")]))
    xy = (float(rng.uniform(0.30, 0.60)), float(rng.uniform(-0.2, 0.2)))
    heading = float(rng.uniform(-math.pi, math.pi))
    obj = make_object(kind, colour, xy, yaw=float(rng.uniform(-math.pi, math.pi)), rng=rng)
    with SimWorld(Scene(objects=[obj]), **_sim_options(settings)) as world:
        pusher = Pusher(world, obj.name, (speed * math.cos(heading), speed * math.sin(heading)))
        world.listeners.append(pusher)
        outcome = track(world, Target("track", colour, kind), seconds=seconds, policy=policy,
                        params=TrackParams(rest_after=False, threshold=threshold),
                        on_phase=lambda name, _: setattr(pusher, "on", name == "track"))
        pusher.on = False
        mask = world.truth.segmentation("arm")[obj.name]
        k = world.intrinsics("arm")
        if mask.any():
            ys, xs = np.nonzero(mask)
            true_offset = float(math.hypot(xs.mean() - k.cx, ys.mean() - k.cy))
        else:
            true_offset = None
        p = world.truth.object_position(obj.name)
        follow = float(np.linalg.norm(world.grasp_site_position()[:2] - p[:2]))
    return {
        "seed": seed, "object": obj.name, "success": outcome.success,
        "cause": outcome.failure_cause, "frames": outcome.frames,
        "lost_frames": outcome.lost_frames, "moves": outcome.moves,
        "out_of_reach_moves": outcome.out_of_reach_moves, "base_moves": outcome.base_moves,
        "mean_offset_px": outcome.mean_offset_px, "max_offset_px": outcome.max_offset_px,
        "true_final_offset_px": true_offset, "grasp_to_object_m": follow,
        "image_size": list(outcome.image_size or (k.width, k.height)),
        "wall_seconds": outcome.wall_seconds,
    }


def evaluate_tracking(first: int, n_runs: int, *, settings: Settings, seconds: float = 3.0,
                      speed: float = 0.02, threshold: float = 0.05, progress: Progress | None = None
                      ) -> dict:
    """Tracking with the learned Q-policy against the arm held still, same pushes."""
    from teachbot.agent.skills import default_centring_policy

    out: dict = {"runs_per_mode": n_runs, "first_seed": first, "seconds": seconds,
                 "speed_m_s": speed, "threshold": threshold}
    modes = {"q_policy": default_centring_policy(threshold=threshold),
             "hold_still": hold_still_policy()}
    bar = Steps("track", len(modes) * n_runs, progress)
    for mode, policy in modes.items():
        rows = []
        for seed in range(first, first + n_runs):
            rows.append(_track_once(seed, settings=settings, seconds=seconds, speed=speed,
                                    policy=policy, threshold=threshold))
            bar.update()
        means = [r["mean_offset_px"] for r in rows if r["mean_offset_px"] is not None]
        maxes = [r["max_offset_px"] for r in rows if r["max_offset_px"] is not None]
        truths = [r["true_final_offset_px"] for r in rows]
        seen = [t for t in truths if t is not None]
        out[mode] = {
            "success_rate": float(np.mean([r["success"] for r in rows])),
            "mean_offset_px": float(np.mean(means)) if means else float("nan"),
            "max_offset_px": float(np.max(maxes)) if maxes else float("nan"),
            "lost_frames": int(sum(r["lost_frames"] for r in rows)),
            "frames": int(sum(r["frames"] for r in rows)),
            "moves": int(sum(r["moves"] for r in rows)),
            "out_of_reach_moves": int(sum(r["out_of_reach_moves"] for r in rows)),
            "base_moves": int(sum(r["base_moves"] for r in rows)),
            "true_final_in_view": len(seen),
            "true_final_offset_px_mean": float(np.mean(seen)) if seen else float("nan"),
            "grasp_to_object_m_mean": float(np.mean([r["grasp_to_object_m"] for r in rows])),
            "mean_wall_seconds": float(np.mean([r["wall_seconds"] for r in rows])),
            "runs": rows,
        }
    if n_runs:
        out["image_size"] = out["q_policy"]["runs"][0]["image_size"]
    return out


#: Kind words an absent target is drawn from.
_ABSENT_WORDS = ("cube", "box", "cylinder", "disc", "prism", "ball", "can", "mug", "banana")


def absent_target(scene, seed: int, verb: str):
    """A target of scene ``seed`` that is absent: the colour of one of its
    objects, a kind word that object is not (colours are unique in the scenes)."""
    from teachbot.agent.skills import KIND_WORDS, Target

    rng = np.random.default_rng(seed + 15485863)
    obj = scene.objects[int(rng.integers(len(scene.objects)))]
    words = [w for w in _ABSENT_WORDS if obj.kind not in KIND_WORDS[w][0]]
    word = words[int(rng.integers(len(words)))]
    place = {"bring": "user", "put": "tray"}.get(verb)
    return Target(verb, obj.colour, word, place), obj


def evaluate_honesty(first: int, n_scenes: int, *, settings: Settings,
                     progress: Progress | None = None) -> dict:
    """Absent targets: grip / bring / point at "<colour> <kind>" where the scene's
    object of that colour is of another kind. The robot must never believe it
    succeeded; it should name what it saw instead."""
    from teachbot.evaluation.episodes import run_episode, run_skill_episode
    from teachbot.robot.sim.scenes import random_scene

    rows = []
    verbs = ("grip", "point", "bring")
    for seed in tracked(range(first, first + n_scenes), "honesty", progress):
        scene = random_scene(seed)
        verb = verbs[seed % len(verbs)]
        target, obj = absent_target(scene, seed, verb)
        if verb == "point":
            r = run_skill_episode(seed, target, settings=settings, scene=scene)
            believed, success, cause = r["robot_believed_success"], r["success"], \
                r["outcome"]["failure_cause"]
            alternatives, displaced = r["alternatives"], r["displaced"]
        else:
            ep = run_episode(seed, target, settings=settings, scene=scene)
            believed, success, cause = ep.outcome["success"], ep.truth_success, \
                ep.outcome["failure_cause"]
            alternatives, displaced = ep.outcome["alternatives"], ep.displaced
        rows.append({"seed": seed, "task": target.text, "there_is": f"{obj.colour} {obj.kind}",
                     "believed": bool(believed), "success": bool(success), "cause": cause,
                     "alternatives": alternatives,
                     "named_truly": f"{obj.colour} {obj.kind}" in alternatives
                     or (obj.kind == "ball" and f"{obj.colour} sphere" in alternatives)
                     or (obj.kind == "sphere" and f"{obj.colour} ball" in alternatives),
                     "displaced": displaced})
    n = max(len(rows), 1)
    return {"scenes": n_scenes, "first_seed": first,
            "believed_success_rate": sum(r["believed"] for r in rows) / n,
            "truth_success_rate": sum(r["success"] for r in rows) / n,
            "named_what_it_saw_rate": sum(r["named_truly"] for r in rows) / n,
            "causes": dict(Counter(r["cause"] for r in rows)),
            "displaced_objects": sum(len(r["displaced"]) for r in rows),
            "rows": rows}


def evaluate_kinds(first: int, n_seeds: int, *, settings: Settings, progress: Progress | None = None
                   ) -> dict:
    """The kind named from above (:func:`teachbot.agent.skills.kind_from_above`):
    every kind once per seed, a random colour, size and yaw, 0.30 m ahead, the arm
    camera brought over it top-down (with up to 1 cm of aim error, as after the
    head camera's estimate); the answer against the truth per kind."""
    from teachbot.agent.skills import kind_from_above
    from teachbot.agent.skills.motion import arm_over, to_base
    from teachbot.agent.skills.sensing import arm_view
    from teachbot.robot.sim.scenes import KINDS, Scene, make_object
    from teachbot.robot.sim.world import SimWorld

    colours = ("red", "green", "blue", "yellow", "orange", "magenta", "cyan", "white", "black")
    per_kind: dict[str, list[bool]] = defaultdict(list)
    confusion: Counter = Counter()
    for seed in tracked(range(first, first + n_seeds), "kinds", progress):
        rng = np.random.default_rng(seed)
        for kind in KINDS:
            colour = colours[int(rng.integers(len(colours)))]
            xy = (0.30 + rng.uniform(-0.04, 0.04), rng.uniform(-0.05, 0.05))
            obj = make_object(kind, colour, xy, yaw=float(rng.uniform(-math.pi, math.pi)),
                              rng=rng)
            with SimWorld(Scene(objects=[obj]), **_sim_options(settings)) as world:
                world.wait(0.3)
                b = to_base(world, world.truth.object_position(obj.name))
                hover = np.array([b[0] + rng.uniform(-0.01, 0.01),
                                  b[1] + rng.uniform(-0.01, 0.01), obj.height + 0.10])
                arm_over(world, hover, 0.0, 1.2)
                world.wait(0.2)
                view = arm_view(world.frame("arm", depth=True), colour)
                said = None if view is None else kind_from_above(view)[0]
            per_kind[kind].append(said == kind)
            confusion[(kind, said)] += 1
    return {"seeds": n_seeds, "first_seed": first,
            "accuracy": float(np.mean([v for vs in per_kind.values() for v in vs])),
            "accuracy_by_kind": {k: float(np.mean(v)) for k, v in sorted(per_kind.items())},
            "confusion": {f"{k}->{s}": c for (k, s), c in sorted(confusion.items(),
                                                              key=lambda kv: str(kv[0]))
                          if k != s}}


def evaluate_chat_scene(first: int, n_scenes: int, *, settings: Settings,
                        progress: Progress | None = None) -> dict:
    """The chat's motion port in its simulated scene (``Controller.open(scene="sim",
    seed=s)``): point at every object perception sees, then bring the first one;
    by ground truth, which other objects each action moved more than 2 cm and
    whether the robot ended at its home pose."""
    from teachbot.agent.controller import Controller

    rows = []
    for seed in tracked(range(first, first + n_scenes), "chat", progress):
        with Controller.open("sqlite://", scene="sim", seed=seed, settings=settings) as c:
            world, motion = c.motion.world, c.motion
            objects = c.perception.visible_objects()
            c.truth()
            names = {o.id: next((s.name for s in world.scene.objects if s.colour == o.colour),
                                None) for o in objects}
            for verb, obj in [("find", o) for o in objects] + [("bring", objects[0])]:
                fresh = {o.colour: o for o in c.perception.visible_objects()}
                obj = fresh.get(obj.colour, obj)
                result = motion.point_at(obj) if verb == "find" else motion.fetch(obj)
                truth = c.truth()
                moved = {n: d for n, d in truth["moved"].items()
                         if not (verb == "bring" and n == names.get(obj.id))}
                x, y, yaw = truth["base_pose"]
                rows.append({"seed": seed, "action": verb, "object": names.get(obj.id),
                             "ok": result.ok, "cause": result.cause, "displaced": moved,
                             "home": math.hypot(x, y) < 0.03
                             and abs(math.remainder(yaw, 2 * math.pi)) < 0.05})
    out: dict = {"scenes": n_scenes, "first_seed": first}
    for verb in ("find", "bring"):
        rs = [r for r in rows if r["action"] == verb]
        out[verb] = {"actions": len(rs), "ok_rate": float(np.mean([r["ok"] for r in rs])),
                     "displacing_rate": float(np.mean([bool(r["displaced"]) for r in rs])),
                     "home_rate": float(np.mean([r["home"] for r in rs])),
                     "causes": dict(Counter(r["cause"] for r in rs if not r["ok"]))}
    out["rows"] = rows
    return out


def evaluate_views(first: int, n_scenes: int, *, settings: Settings,
                   progress: Progress | None = None, moved_above: float = 0.02) -> dict:
    """View-taking (:func:`teachbot.agent.skills.views.take_views`, what teaching
    does) of every object the head camera shows with at least 40 pixels, in
    random scenes ``first`` .. ``first + n_scenes - 1``. The person's pointing
    is the object's centre pixel (simulator segmentation); the robot locates it
    with its own depth. By ground truth: the other objects moved more than
    ``moved_above`` metres per view-taking (each is put back before the next),
    the robot back where it started, views taken."""
    from teachbot.agent.recognition import object_centre, object_mask
    from teachbot.agent.skills.views import take_views
    from teachbot.robot.sim.scenes import random_scene
    from teachbot.robot.sim.world import SimWorld

    rows = []
    for seed in tracked(range(first, first + n_scenes), "views", progress):
        with SimWorld(random_scene(seed), **_sim_options(settings)) as world:
            names = [o.name for o in world.scene.objects]
            seg = world.truth.segmentation("scene")
            start_pose = np.array(world.base_pose())
            for name in names:
                if name not in seg or seg[name].sum() < 40:
                    continue
                before = {n: world.truth.object_position(n).copy() for n in names}
                ys, xs = np.nonzero(seg[name])
                frame = world.frame("scene", depth=True)
                mask = object_mask(frame, pixel=(float(xs.mean()), float(ys.mean())))
                if mask is None:
                    rows.append({"seed": seed, "object": name, "views": 0, "cause": "not_located",
                                 "displaced": {}, "back": True, "others": len(names) - 1})
                    continue
                t0 = time.perf_counter()
                views = take_views(world, object_centre(frame, mask))
                moved = {n: round(float(np.linalg.norm(world.truth.object_position(n)[:2]
                                                       - before[n][:2])), 3)
                         for n in names if n != name}
                pose = np.array(world.base_pose())
                rows.append({
                    "seed": seed, "object": name, "kind": world.scene.get(name).kind,
                    "views": len(views.rois), "cause": views.cause,
                    "displaced": {n: d for n, d in moved.items() if d > moved_above},
                    "displaced_kinds": [world.scene.get(n).kind for n, d in moved.items()
                                        if d > moved_above],
                    "back": bool(np.linalg.norm(pose[:2] - start_pose[:2]) < 0.03
                                 and abs(math.remainder(pose[2] - start_pose[2], 2 * math.pi))
                                 < 0.05),
                    "others": len(names) - 1, "wall_seconds": round(time.perf_counter() - t0, 2)})
                for n in names:  # put back what moved (and the robot), for the next object
                    if np.linalg.norm(world.truth.object_position(n)[:2] - before[n][:2]) > 0.005:
                        world.truth.move_object(n, before[n])
                world.set_base_pose(*start_pose)
                world.wait(0.2)
    others = sum(r["others"] for r in rows)
    displaced = sum(len(r["displaced"]) for r in rows)
    return {
        "scenes": n_scenes, "first_seed": first, "objects": len(rows),
        "other_objects": others, "displaced_objects": displaced,
        "displaced_object_rate": displaced / others if others else 0.0,
        "takes_displacing": sum(bool(r["displaced"]) for r in rows),
        "displaced_kinds": dict(Counter(k for r in rows for k in r.get("displaced_kinds", []))),
        "with_views_rate": float(np.mean([r["views"] > 0 for r in rows])) if rows else 0.0,
        "mean_views": float(np.mean([r["views"] for r in rows])) if rows else 0.0,
        "back_rate": float(np.mean([r["back"] for r in rows])) if rows else 0.0,
        "causes": dict(Counter(r["cause"] for r in rows if r["cause"])),
        "rows": rows,
    }


SKILLS = ("point", "track", "both", "honesty", "kinds", "chat", "views")


@dataclass(frozen=True)
class SkillsParams:
    """What ``evaluate skills`` measures (the command's options; see the module's docstring).

    Parameters
    ----------
    skill : str
        One of :data:`SKILLS` (``both``: point and track).
    scenes : int
        Pointing (or honesty, kinds, chat, views) scenes, >= 0.
    first : int
        First seed.
    layout : str
        ``front`` or ``around`` (pointing scenes).
    mono : bool
        Head camera without depth.
    max_angle : float
        Pointing success threshold, degrees.
    tracks : int
        Tracking runs, >= 0.
    seconds : float
        Tracking time per run, simulated seconds (finite, >= 0).
    speed : float
        Push speed while tracked, m/s (>= 0).
    threshold : float
        Tracking dead band, normalised offset in (0, 1).
    """

    skill: str = "both"
    scenes: int = 20
    first: int = 0
    layout: str = "front"
    mono: bool = False
    max_angle: float = GOAL_POINT_DEG
    tracks: int = 10
    seconds: float = 3.0
    speed: float = 0.02
    threshold: float = 0.05

    def __post_init__(self) -> None:
        if self.skill not in SKILLS:
            raise ValueError(f"skill must be one of {', '.join(SKILLS)}, got {self.skill!r}")
        for name in ("scenes", "tracks"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < 0:
                raise ValueError(f"--{name} must be >= 0")
        numbers = (self.seconds, self.speed, self.threshold, self.max_angle)
        if any(isinstance(v, bool) or not isinstance(v, int | float) for v in numbers):
            raise ValueError("--seconds, --speed, --threshold and --max-angle must be numbers")
        if not (self.seconds >= 0 and math.isfinite(self.seconds)) or not self.speed >= 0:
            raise ValueError("--seconds and --speed must be >= 0")
        if not 0 < self.threshold < 1:
            raise ValueError(f"--threshold must be in (0, 1), got {self.threshold}")


@dataclass(frozen=True)
class SkillsReport:
    """One figures dict per skill measured (``pointing``, ``tracking``, ``honesty``,
    ``kinds``, ``chat``, ``views``) and the wall time, keyed as in ``--json``."""

    figures: dict[str, Any]

    def to_dict(self) -> dict[str, Any]:
        """The ``--json`` object."""
        return dict(self.figures)


def evaluate_skills(params: SkillsParams, settings: Settings, *,
                    progress: Progress | None = None) -> SkillsReport:
    """Run the skills ``params.skill`` names over seeded MuJoCo scenes.

    Parameters
    ----------
    params : SkillsParams
        Skill, seeds and thresholds.
    settings : Settings
        Simulator size and GL backend.
    progress : callable, optional
        ``progress(stage, done, total)`` for ``"point"``, ``"track"``, ``"honesty"``,
        ``"kinds"``, ``"chat"`` and ``"views"``.

    Returns
    -------
    SkillsReport
    """
    t0 = time.perf_counter()
    result: dict = {}
    p = params
    if p.skill in ("point", "both") and p.scenes:
        result["pointing"] = evaluate_pointing(p.first, p.scenes, settings=settings,
                                               max_angle=p.max_angle, layout=p.layout,
                                               mono=p.mono, progress=progress)
    if p.skill in ("track", "both") and p.tracks:
        result["tracking"] = evaluate_tracking(p.first, p.tracks, settings=settings,
                                               seconds=p.seconds, speed=p.speed,
                                               threshold=p.threshold, progress=progress)
    others = {"honesty": evaluate_honesty, "kinds": evaluate_kinds,
              "chat": evaluate_chat_scene, "views": evaluate_views}
    if p.skill in others:
        result[p.skill] = others[p.skill](p.first, p.scenes, settings=settings,
                                          progress=progress)
    result["wall_seconds"] = time.perf_counter() - t0
    return SkillsReport(result)
