"""``teachbot evaluate grasp``: the find-approach-grip skill over seeded random scenes.

For scenes ``--first`` .. ``--first + --scenes - 1`` (default 0-49) it runs one
task on a random object of the scene (grip / put on the table / put in the
tray / bring to the user, in turn) and judges it by the simulator's ground
truth; failure causes are counted. It also measures the RoI quality ``q``
(seed 002 eq. 2, :func:`teachbot.vision.metrics.roi_quality`) of the vision
pipeline on each scene's first head-camera frame: for every object with at
least ``--min-pixels`` visible pixels, the best region of its colour against
the box of its visible pixels from the simulator's segmentation. Goal: grasp
success >= 95 %; the seed's best average q is 0.960.
"""

from __future__ import annotations

import time
from collections import Counter, defaultdict
from dataclasses import dataclass
from typing import Any

import numpy as np

from teachbot.config import Settings
from teachbot.evaluation.progress import Progress, Steps, tracked

# evaluate_grasp measures and returns a GraspReport; teachbot.interfaces.evaluate.grasp
# parses the options and prints (issue 11 §1).

SEED_BEST_Q = 0.960
GOAL_SUCCESS = 0.95


def roi_quality_of_scene(world, *, min_pixels: int = 30) -> list[dict]:
    """q of the vision pipeline's regions against ground truth in the head camera now.

    Two modes per visible object: ``q`` asks the pipeline for the object's
    colour (as the robot does when it looks for "the red cube"; the best
    region of that colour counts), ``q_all`` takes the best region of that
    colour from one all-colour extraction (touching objects of different
    colours may merge there).
    """
    from teachbot.vision.metrics import roi_quality
    from teachbot.vision.segment import extract_regions

    frame = world.frame("scene", depth=False)
    truth = world.truth.boxes("scene", min_pixels=min_pixels)
    all_regions = extract_regions(frame.rgb)
    rows = []
    for name, box in truth.items():
        obj = world.scene.get(name)
        asked = extract_regions(frame.rgb, colour=obj.colour)
        q = max((roi_quality(r.bbox, box) for r in asked), default=0.0)
        own = [r for r in all_regions if r.colour == obj.colour]
        q_all = max((roi_quality(r.bbox, box) for r in own), default=0.0)
        rows.append({"object": name, "kind": obj.kind, "colour": obj.colour, "q": q,
                     "q_all": q_all if obj.colour not in ("black", "white") else q,
                     "found": bool(asked), "pixels": int(box[2] * box[3])})
    return rows


def evaluate(first: int, n_scenes: int, *, settings: Settings, min_pixels: int = 30,
             layout: str = "front", mono: bool = False, n_objects: int | None = None,
             spacing: float = 0.13, progress: Progress | None = None) -> dict:
    from teachbot.evaluation.episodes import run_episode
    from teachbot.robot.sim.scenes import random_scene
    from teachbot.robot.sim.world import SimWorld

    episodes = []
    q_rows: list[dict] = []
    t0 = time.perf_counter()
    for seed in tracked(range(first, first + n_scenes), "grasp", progress):
        size = (settings.sim.width, settings.sim.height)
        scene = random_scene(seed, layout=layout, n_objects=n_objects, min_spacing=spacing)
        with SimWorld(scene, scene_size=size,
                      gl_backend=settings.sim.gl_backend or None) as world:
            world.wait(0.2)
            for row in roi_quality_of_scene(world, min_pixels=min_pixels):
                q_rows.append({"seed": seed, **row})
        ep = run_episode(seed, settings=settings, layout=layout, mono=mono,
                         n_objects=n_objects, spacing=spacing)
        episodes.append({
            "seed": seed,
            "task": ep.outcome["task"],
            "success": ep.truth_success,
            "cause": ep.truth_cause,
            "believed": ep.outcome["success"],
            "sim_seconds": ep.outcome["sim_seconds"],
            "wall_seconds": ep.outcome["wall_seconds"],
            "centring_steps": ep.outcome["centring_steps"],
            "displaced": ep.displaced,
            "others": len(scene.objects) - 1,
            "position_error": (
                float(np.linalg.norm(np.subtract(ep.outcome["final_object_position"],
                                                 ep.true_final_position)))
                if ep.outcome["final_object_position"] and ep.true_final_position else None),
        })
    wall = time.perf_counter() - t0
    successes = sum(e["success"] for e in episodes)
    errors = [e["position_error"] for e in episodes if e["position_error"] is not None]
    causes = Counter(e["cause"] for e in episodes if not e["success"])
    by_verb: dict[str, list[bool]] = defaultdict(list)
    for e in episodes:
        by_verb[e["task"].split()[0]].append(e["success"])
    by_kind: dict[str, list[float]] = defaultdict(list)
    by_colour: dict[str, list[float]] = defaultdict(list)
    for r in q_rows:
        by_kind[r["kind"]].append(r["q"])
        by_colour[r["colour"]].append(r["q"])
    big = [r["q"] for r in q_rows if r["pixels"] >= 400]
    qs = [r["q"] for r in q_rows]
    return {
        "scenes": n_scenes,
        "first_seed": first,
        "layout": layout,
        "mono": mono,
        "objects": n_objects,
        "spacing": spacing,
        "success_rate": successes / max(n_scenes, 1),
        "goal_success_rate": GOAL_SUCCESS,
        "failures": dict(causes),
        "success_by_task": {v: sum(s) / len(s) for v, s in sorted(by_verb.items())},
        "false_beliefs": sum(e["believed"] != e["success"] for e in episodes),
        # other objects moved > 2 cm by a task (ground truth), per object and per task
        "displaced_objects": sum(len(e["displaced"]) for e in episodes),
        "displaced_object_rate": sum(len(e["displaced"]) for e in episodes)
        / max(sum(e["others"] for e in episodes), 1),
        "tasks_displacing": sum(bool(e["displaced"]) for e in episodes) / max(n_scenes, 1),
        "mean_sim_seconds": float(np.mean([e["sim_seconds"] for e in episodes])),
        "mean_wall_seconds": float(np.mean([e["wall_seconds"] for e in episodes])),
        "mean_centring_steps": float(np.mean([e["centring_steps"] for e in episodes])),
        "mean_position_error_m": float(np.mean(errors)) if errors else float("nan"),
        "max_position_error_m": float(np.max(errors)) if errors else float("nan"),
        "roi_q_mean": float(np.mean(qs)) if qs else float("nan"),
        "roi_q_median": float(np.median(qs)) if qs else float("nan"),
        "roi_q_all_colours_mean": float(np.mean([r["q_all"] for r in q_rows])) if q_rows
        else float("nan"),
        "roi_objects": len(qs),
        "roi_found_rate": float(np.mean([r["found"] for r in q_rows])) if q_rows else 0.0,
        "roi_q_by_kind": {k: float(np.mean(v)) for k, v in sorted(by_kind.items())},
        "roi_q_by_colour": {k: float(np.mean(v)) for k, v in sorted(by_colour.items())},
        "roi_q_mean_boxes_400px_up": float(np.mean(big)) if big else float("nan"),
        "roi_objects_400px_up": len(big),
        "seed_best_q": SEED_BEST_Q,
        "wall_seconds": wall,
        "episodes": episodes,
    }


def model_checks(*, configurations: int = 100, seed: int = 0) -> dict:
    """How well the simulator matches its models: each arm joint's open-loop
    step against the plant 400/(s^2+50s), the position loop against its
    closed-loop transfer function (both as the largest error over 0.3 s, in
    % of the response), and seed 001 eq. 1-6 forward kinematics against
    MuJoCo's body positions (largest error, metres, over random poses)."""
    import control as ct
    from teachbot.control.kinematics import ARM_JOINTS, forward_kinematics
    from teachbot.robot.sim.world import ServoParams, SimWorld

    out: dict = {"open_loop_error_pct": {}, "closed_loop_error_pct": {}}
    params = ServoParams()
    b, a = params.plant_gain, params.plant_pole
    for joint in ARM_JOINTS[:4]:
        for mode in ("plant", "servo"):
            with SimWorld(mode=mode, scene_size=(32, 24), arm_size=(32, 24)) as w:
                q0 = w.joint_states().positions[joint]
                if mode == "plant":
                    w.set_plant_inputs({joint: 0.05})
                    system = 0.05 * ct.tf([b], [1.0, a, 0.0])
                else:
                    step = 0.2 if q0 + 0.2 <= w.geometry.limit(joint)[1] else -0.2
                    w.set_joint_targets({joint: q0 + step})
                    system = step * ct.tf([b * params.kp], [1.0, a + b * params.kd, b * params.kp])
                t, q = [0.0], [0.0]
                for _ in range(30):
                    w.wait(0.01)
                    t.append(w.time)
                    q.append(w.joint_states().positions[joint] - q0)
            _, y = ct.step_response(system, T=np.array(t))
            err = float(np.max(np.abs(np.array(q) - y)) / np.max(np.abs(y)) * 100)
            key = "open_loop_error_pct" if mode == "plant" else "closed_loop_error_pct"
            out[key][joint] = err
    rng = np.random.default_rng(seed)
    worst = 0.0
    bodies = {"yaw": "turret", "shoulder": "upper_arm", "elbow": "forearm", "wrist": "wrist",
              "roll": "hand"}
    with SimWorld(scene_size=(32, 24), arm_size=(32, 24)) as w:
        for _ in range(configurations):
            q = {j: float(rng.uniform(*w.geometry.limit(j))) for j in ARM_JOINTS}
            for j, v in q.items():
                w.data.qpos[w._qadr[j]] = v
            w._mj.mj_forward(w.model, w.data)
            points = forward_kinematics(q, w.geometry)
            for point, body in bodies.items():
                worst = max(worst, float(np.linalg.norm(points[point] - w.body_position(body))))
            worst = max(worst, float(np.linalg.norm(points["grasp"] - w.grasp_site_position())))
    out["fk_max_error_m"] = worst
    out["fk_configurations"] = configurations
    return out


def evaluate_tracking(n_seeds: int, *, max_episodes: int = 80, budget: int = 20,
                      progress: Progress | None = None) -> dict:
    """Seed 000 §2D inside the simulator: episodes until the greedy policy is
    optimal, guided (simulated teacher, ``budget`` suggestions) vs unguided,
    and the shipped (abstract-env trained) policy's catch rate in the simulator."""
    from teachbot.agent.skills import default_centring_policy
    from teachbot.control.qlearning import (
        QLearner,
        SeedStateModel,
        SimulatedTeacher,
        evaluate_policy,
        train_until_optimal,
    )
    from teachbot.robot.sim.tracking_env import SimTrackingEnv

    env = SimTrackingEnv()
    model = SeedStateModel(threshold=env.threshold)
    runs: dict[str, list[int]] = {"guided": [], "unguided": []}
    optimal: dict[str, int] = {"guided": 0, "unguided": 0}
    bar = Steps("sim tracking", 2 * n_seeds, progress)
    for seed in range(n_seeds):
        for mode in ("guided", "unguided"):
            teacher = (SimulatedTeacher(threshold=env.threshold, budget=budget, seed=seed)
                       if mode == "guided" else None)
            learner = QLearner(seed=seed)
            result = train_until_optimal(env, learner, model, teacher=teacher,
                                         max_episodes=max_episodes, seed=seed)
            runs[mode].append(result.episodes)
            optimal[mode] += result.optimal
            bar.update()
    shipped = evaluate_policy(env, default_centring_policy(), model, episodes=30)
    env.close()
    return {
        "seeds": n_seeds,
        "max_episodes": max_episodes,
        "teacher_budget": budget,
        **{f"{m}_episodes_mean": float(np.mean(v)) for m, v in runs.items()},
        **{f"{m}_episodes_std": float(np.std(v)) for m, v in runs.items()},
        **{f"{m}_optimal": optimal[m] for m in runs},
        "episodes": runs,
        "shipped_policy_in_sim": shipped,
    }


LAYOUTS = ("front", "around")


@dataclass(frozen=True)
class GraspParams:
    """What ``evaluate grasp`` measures.

    Parameters
    ----------
    scenes : int
        Number of scenes (>= 1), seeds ``first`` .. ``first + scenes - 1``.
    first : int
        First scene seed.
    min_pixels : int
        Smallest visible object counted for q.
    layout : str
        ``front`` (objects in front of the robot) or ``around``.
    objects : int or None
        Objects per scene; None: 3-5 drawn from each seed.
    spacing : float
        Least distance between object centres, metres.
    mono : bool
        Head camera without depth (locate from RGB).
    tracking : int
        Seeds of centring learnt in the simulator's tracking env (0: skip).
    """

    scenes: int = 50
    first: int = 0
    min_pixels: int = 30
    layout: str = "front"
    objects: int | None = None
    spacing: float = 0.13
    mono: bool = False
    tracking: int = 0

    def __post_init__(self) -> None:
        if isinstance(self.scenes, bool) or not isinstance(self.scenes, int) or self.scenes < 1:
            raise ValueError(f"--scenes must be >= 1, got {self.scenes}")
        whole = [self.first, self.min_pixels, self.tracking]
        if self.objects is not None:
            whole.append(self.objects)
        if any(isinstance(v, bool) or not isinstance(v, int) for v in whole):
            raise ValueError("--first, --min-pixels, --objects and --tracking must be whole "
                             "numbers")
        if isinstance(self.spacing, bool) or not isinstance(self.spacing, int | float):
            raise ValueError(f"--spacing must be a number of metres, got {self.spacing!r}")
        if self.layout not in LAYOUTS:
            raise ValueError(f"layout must be one of {', '.join(LAYOUTS)}, got {self.layout!r}")


@dataclass(frozen=True)
class GraspReport:
    """The figures of :func:`evaluate` plus ``model_checks`` (and ``tracking`` when
    asked), keyed as in the ``--json`` object."""

    figures: dict[str, Any]

    def to_dict(self) -> dict[str, Any]:
        """The ``--json`` object."""
        return dict(self.figures)


def evaluate_grasp(params: GraspParams, settings: Settings, *,
                   progress: Progress | None = None) -> GraspReport:
    """Grasp episodes over seeded scenes, RoI quality, model checks (and tracking).

    Parameters
    ----------
    params : GraspParams
        Scenes, layout and options.
    settings : Settings
        Simulator size and GL backend.
    progress : callable, optional
        ``progress(stage, done, total)`` for ``"grasp"`` and ``"sim tracking"``.

    Returns
    -------
    GraspReport
    """
    result = evaluate(params.first, params.scenes, settings=settings,
                      min_pixels=params.min_pixels, layout=params.layout, mono=params.mono,
                      n_objects=params.objects, spacing=params.spacing, progress=progress)
    if params.tracking > 0:
        result["tracking"] = evaluate_tracking(params.tracking, progress=progress)
    result["model_checks"] = model_checks()
    return GraspReport(result)
