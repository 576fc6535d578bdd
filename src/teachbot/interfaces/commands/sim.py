"""``teachbot sim``: run the find-approach-grip skill headless in a seeded MuJoCo scene.

Tasks "point at the <colour> <object>" and "track the <colour> <object>" run
the pointing and tracking skills (:mod:`teachbot.agent.skills`) instead; while
tracking, the object is pushed sideways (``--push``) so the arm has something
to follow.

Writes the run as a video (``sim.mp4``, mp4v: the overview camera beside the
head camera, with the arm camera inset) and key images of each phase
(``phase_<n>_<name>.png``) to ``--out``, and prints the outcome.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from teachbot.config import Settings

#: Verbs and places a random task is drawn from (grip, put on table / in tray, bring).
_TASK_FORMS = (("grip", None), ("put", "table"), ("put", "tray"), ("bring", "user"))


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "sim",
        help="find, approach, grip (and carry) an object in the MuJoCo simulation",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("--seed", type=int, default=0, help="scene seed (default 0)")
    p.add_argument(
        "--task",
        help='e.g. "grip the red cube", "put the blue ball on the table", "bring the green '
        'box", "point at the red cube", "track the red cube", or Arabic such as '
        '"أحضر الكرة الحمراء"; default: a task on a random object of the scene',
    )
    p.add_argument("--layout", choices=("front", "around"), default="front",
                   help="objects in view in front of the robot (default) or anywhere around it")
    p.add_argument("--objects", type=int, metavar="N",
                   help="objects in the scene (default: 3-5 drawn from the seed; at most 9)")
    p.add_argument("--spacing", type=float, default=0.13, metavar="M",
                   help="least distance between object centres, metres (default 0.13)")
    p.add_argument("--mono", action="store_true",
                   help="locate the target from the head camera's RGB alone (seed 001 eq. 24-25) "
                   "instead of its depth image")
    p.add_argument("--policy", metavar="FILE",
                   help="centring Q-table saved by QLearner.save (.json or .npz, seed's 5 "
                   "states); default: one learnt on the abstract tracking env at start")
    p.add_argument("--seconds", type=float, default=3.0,
                   help="tracking time for a track task, simulated seconds (default 3)")
    p.add_argument("--push", type=float, default=0.02, metavar="M/S",
                   help="speed the object is pushed to the robot's left while tracked "
                   "(default 0.02; 0 leaves it still)")
    p.add_argument("--out", metavar="DIR", help="write sim.mp4 and key PNGs here")
    p.add_argument("--fps", type=float, default=10.0,
                   help="video frames per simulated second, 0 < FPS <= 30 (default 10)")
    p.add_argument("--json", action="store_true", help="print the outcome as one JSON object")
    p.set_defaults(func=run)


@dataclass
class Episode:
    """One simulated task: the skill's outcome plus the ground-truth verdict."""

    outcome: dict
    truth_success: bool
    truth_cause: str | None
    object_name: str | None
    true_final_position: list[float] | None
    displaced: dict[str, float] = field(default_factory=dict)


def task_for_scene(scene, seed: int):
    """A task (:class:`~teachbot.agent.skills.target.Target`) on a random
    object of ``scene``, reproducible by seed."""
    from teachbot.agent.skills.target import Target

    rng = np.random.default_rng(seed + 7919)
    obj = scene.objects[int(rng.integers(len(scene.objects)))]
    verb, place = _TASK_FORMS[seed % len(_TASK_FORMS)]
    return Target(verb=verb, colour=obj.colour, kind=obj.kind, place=place)


def parse_task(text: str):
    """The task of a sentence, through the language layer (English or Arabic).

    Raises ValueError saying what was missing and what is accepted.
    """
    from teachbot.agent.skills.target import Target
    from teachbot.robot.sim.scenes import PLACES

    return Target.parse(text, places=tuple(PLACES))


def matching_objects(scene, target) -> list:
    """Scene objects (ground truth) the target names: its colour, if said,
    and a kind it accepts."""
    return [o for o in scene.objects if (target.colour is None or o.colour == target.colour)
            and o.kind in target.kinds]


def displaced_objects(before: dict, after: dict, *, but: str | None = None,
                      above: float = 0.02) -> dict[str, float]:
    """Objects (other than ``but``) whose floor position moved more than ``above`` metres."""
    out = {}
    for name, p in after.items():
        if name == but or name not in before:
            continue
        d = float(np.linalg.norm(np.asarray(p)[:2] - np.asarray(before[name])[:2]))
        if d > above:
            out[name] = round(d, 4)
    return out


def run_episode(
    seed: int,
    task_text=None,
    *,
    settings: Settings | None = None,
    layout: str = "front",
    mono: bool = False,
    n_objects: int | None = None,
    spacing: float = 0.13,
    policy=None,
    recorder=None,
    on_phase=None,
    scene=None,
) -> Episode:
    """Build scene ``seed`` (or use ``scene``), run the grip skill on the task
    (text, a Target, or None for a random one), judge it by ground truth:
    the object must be one the task names (colour and kind).

    Raises ValueError for a task that cannot be parsed.
    """
    from dataclasses import replace

    from teachbot.agent.skills.config import SkillParams
    from teachbot.agent.skills.grip import find_approach_grip
    from teachbot.agent.skills.target import Target
    from teachbot.robot.sim.scenes import PLACES, random_scene
    from teachbot.robot.sim.world import SimWorld

    settings = settings or Settings()
    params = SkillParams.from_settings(settings)
    if scene is None:
        scene = random_scene(seed, layout=layout, n_objects=n_objects, min_spacing=spacing)
    if task_text is None:
        task = task_for_scene(scene, seed)
    elif isinstance(task_text, Target):
        task = task_text
    else:
        task = parse_task(task_text)
    if task.verb not in ("grip", "bring", "put"):
        task = task.but(verb="grip", place=None)
    matches = matching_objects(scene, task)
    backend = settings.sim.gl_backend or None
    with SimWorld(scene, scene_size=(settings.sim.width, settings.sim.height),
                  gl_backend=backend) as world:
        if recorder is not None:
            world.listeners.append(recorder)
        before = world.truth.object_positions()
        outcome = find_approach_grip(world, task, places=PLACES, on_phase=on_phase,
                                     policy=policy or params.grip_policy(),
                                     params=replace(params.grip, head_depth=not mono))
        world.wait(0.5)  # let a released object settle before judging
        after = world.truth.object_positions()
        name = matches[0].name if matches else None
        displaced = displaced_objects(before, after, but=name)
        if not matches:  # the robot searched for something the scene lacks
            return Episode(outcome.to_dict(), False, outcome.failure_cause or "no_such_object",
                           None, None, displaced)
        ok, cause = world.truth.judge(name, place=task.place)
        final = world.truth.object_position(name).round(4).tolist()
    if not ok and outcome.failure_cause:
        cause = outcome.failure_cause
    return Episode(outcome.to_dict(), ok, cause, name, final, displaced)


class _Recorder:
    """Renders the overview and head cameras every ``1/fps`` simulated seconds."""

    def __init__(self, fps: float) -> None:
        self.period = 1.0 / fps
        self.next = 0.0
        self.frames: list[np.ndarray] = []

    def compose(self, world) -> np.ndarray:
        over = world.frame("overview", depth=False).rgb
        head = world.frame("scene", depth=False).rgb
        arm = world.frame("arm", depth=False).rgb
        h, w = arm.shape[:2]
        head = head.copy()
        head[-h:, -w:] = arm  # arm camera inset, bottom right
        return np.hstack([over, head])

    def __call__(self, world) -> None:
        if world.time + 1e-9 >= self.next:
            self.next += self.period
            self.frames.append(self.compose(world))


def skill_of(text: str) -> str | None:
    """``"point"`` or ``"track"`` if the task (through the language layer) asks
    for that skill, else None (also for text that does not parse)."""
    try:
        verb = parse_task(text).verb
    except ValueError:
        return None
    return verb if verb in ("point", "track") else None


def run_skill_episode(
    seed: int,
    task_text,
    *,
    settings: Settings | None = None,
    layout: str = "front",
    mono: bool = False,
    n_objects: int | None = None,
    spacing: float = 0.13,
    seconds: float = 3.0,
    push: float = 0.02,
    policy=None,
    recorder=None,
    on_phase=None,
    scene=None,
) -> dict:
    """Point at or track the object the task names in scene ``seed``; judge by ground truth.

    Pointing succeeds when the scene has an object the task names (colour and
    kind) and the real gripper axis is within 10 degrees of its true centre;
    tracking when the robot kept such an object and it is in the arm camera's
    view at the end. Raises ValueError for an unreadable task.
    """
    from dataclasses import replace

    from teachbot.agent.skills.config import SkillParams
    from teachbot.agent.skills.point import point_at
    from teachbot.agent.skills.target import Target
    from teachbot.agent.skills.track import track
    from teachbot.interfaces.evaluations.skills import GOAL_POINT_DEG, Pusher, true_pointing_errors
    from teachbot.robot.sim.scenes import random_scene
    from teachbot.robot.sim.world import SimWorld

    settings = settings or Settings()
    params = SkillParams.from_settings(settings)
    task = task_text if isinstance(task_text, Target) else parse_task(task_text)
    skill = task.verb
    if skill not in ("point", "track"):
        raise ValueError(f"task {task.text!r} is not a point or track task")
    if scene is None:
        scene = random_scene(seed, layout=layout, n_objects=n_objects, min_spacing=spacing)
    matches = matching_objects(scene, task)
    name = matches[0].name if matches else None
    # the object pushed while tracking: the one the task names, else the one of its colour
    pushed = name or next((o.name for o in scene.objects if o.colour == task.colour), None)
    grip_params = replace(params.grip, head_depth=not mono)
    ok = False
    with SimWorld(scene, scene_size=(settings.sim.width, settings.sim.height),
                  gl_backend=settings.sim.gl_backend or None) as world:
        if recorder is not None:
            world.listeners.append(recorder)
        before = world.truth.object_positions()
        truth: dict = {}
        if skill == "point":
            outcome = point_at(world, task, params=params.point, grip_params=grip_params,
                               on_phase=on_phase)
            if name is not None:
                error, bearing = true_pointing_errors(world, name)
                truth = {"true_error_deg": round(error, 3), "true_bearing_error_deg":
                         round(bearing, 3)}
                ok = outcome.success and error <= GOAL_POINT_DEG
        else:
            pusher = None
            if pushed is not None and push > 0:
                pusher = Pusher(world, pushed, (0.0, push))
                world.listeners.append(pusher)

            def phases(phase: str, robot) -> None:
                if pusher is not None:
                    pusher.on = phase == "track"
                if on_phase is not None:
                    on_phase(phase, robot)

            outcome = track(world, task, seconds=seconds,
                            policy=policy or params.track_policy(), grip_params=grip_params,
                            params=replace(params.track, rest_after=False), on_phase=phases)
            if pusher is not None:
                pusher.on = False
            if name is not None:
                in_view = bool(world.truth.segmentation("arm")[name].any())
                truth = {"true_in_arm_view_at_end": in_view}
                ok = outcome.success and in_view
        after = world.truth.object_positions()
        final = None if name is None else world.truth.object_position(name).round(4).tolist()
    moved_but = name if skill == "point" else pushed
    o = outcome.to_dict()
    o.pop("offsets_px", None)
    cause = None if ok else (outcome.failure_cause or ("no_such_object" if name is None
                                                       else "off_target"))
    return {"task": task.text, "skill": skill, "seed": seed, "layout": layout, "mono": mono,
            "success": ok, "target": task.target, "final_object_position": final,
            "sim_seconds": outcome.sim_seconds, "wall_seconds": outcome.wall_seconds,
            "failure_cause": cause, "robot_believed_success": outcome.success,
            "alternatives": outcome.alternatives, "candidates": outcome.candidates,
            "seen_kind": outcome.seen_kind,
            "displaced": displaced_objects(before, after, but=moved_but), **truth,
            "outcome": o, "phases": outcome.phases}


def _write_video(out: Path, recorder, keys, fps: float) -> None:
    import cv2

    out.mkdir(parents=True, exist_ok=True)
    if recorder.frames:
        h, w = recorder.frames[0].shape[:2]
        video = out / "sim.mp4"
        writer = cv2.VideoWriter(str(video), cv2.VideoWriter_fourcc(*"mp4v"), fps, (w, h))
        if not writer.isOpened():
            raise OSError(f"the video writer could not open {video}")
        for f in recorder.frames:
            writer.write(cv2.cvtColor(f, cv2.COLOR_RGB2BGR))
        writer.release()
        if not video.is_file() or video.stat().st_size == 0:
            raise OSError(f"the video writer wrote nothing to {video}")
    for i, (name, img) in enumerate(keys):
        png = out / f"phase_{i}_{name}.png"
        if not cv2.imwrite(str(png), cv2.cvtColor(img, cv2.COLOR_RGB2BGR)):
            raise OSError(f"could not write {png}")


MAX_FPS = 30.0  # frames are kept in memory until the run ends (0.5 MB each)


def check_out_dir(out: Path) -> str | None:
    """Why ``out`` cannot take the video and key images, or None when it can.

    Checked before the run, so a long simulation is not wasted on a bad folder.
    """
    if out.exists() and not out.is_dir():
        return f"--out {out} is a file; a folder (new or existing) is accepted"
    parent = out
    while not parent.exists():
        parent = parent.parent
    if not parent.is_dir():
        return f"--out {out}: {parent} is a file, so the folder cannot be created"
    if not os.access(parent, os.W_OK | os.X_OK):
        return f"--out {out}: folder {parent} is not writable"
    return None


def run(args: argparse.Namespace, settings: Settings) -> int:
    out = Path(args.out) if args.out else None
    if not (math.isfinite(args.fps) and 0 < args.fps <= MAX_FPS):
        print(f"teachbot sim: --fps {args.fps} is not accepted; a number 0 < fps <= "
              f"{MAX_FPS:g} is", file=sys.stderr)
        return 2
    if out is not None and (problem := check_out_dir(out)):
        print(f"teachbot sim: {problem}", file=sys.stderr)
        return 2
    recorder = _Recorder(args.fps) if out else None
    keys: list[tuple[str, np.ndarray]] = []

    def on_phase(name: str, robot) -> None:
        if recorder is not None:
            keys.append((name, recorder.compose(robot)))
        print(f"[{robot.time:6.2f} s] {name}", file=sys.stderr)

    policy = None
    if args.policy:
        from teachbot.control.qlearning import QLearner

        try:
            policy = QLearner.load(args.policy)
        except (OSError, ValueError, KeyError) as exc:
            print(f"teachbot sim: cannot load policy {args.policy}: {exc}", file=sys.stderr)
            return 2
        if policy.q.shape != (5, 5):
            print(f"teachbot sim: policy {args.policy} has a {policy.q.shape} Q-table; the "
                  "skill uses the seed's 5 states x 5 actions", file=sys.stderr)
            return 2
    if args.task:
        try:
            parse_task(args.task)
        except ValueError as exc:
            print(f"teachbot sim: {exc}", file=sys.stderr)
            return 2
    if args.task and skill_of(args.task):
        if not (args.seconds >= 0 and args.push >= 0):
            print("teachbot sim: --seconds and --push must be >= 0", file=sys.stderr)
            return 2
        try:
            result = run_skill_episode(args.seed, args.task, settings=settings,
                                       layout=args.layout, mono=args.mono,
                                       n_objects=args.objects, spacing=args.spacing,
                                       seconds=args.seconds, push=args.push, policy=policy,
                                       recorder=recorder, on_phase=on_phase)
        except ValueError as exc:
            print(f"teachbot sim: {exc}", file=sys.stderr)
            return 2
        if out is not None:
            _write_video(out, recorder, keys, args.fps)
            result["video"] = str(out / "sim.mp4")
        if args.json:
            print(json.dumps(result))
        else:
            verdict = "success" if result["success"] else f"FAILED ({result['failure_cause']})"
            print(f"{result['task']}: {verdict}")
            o = result["outcome"]
            if result["skill"] == "point":
                print(f"  pointing error {result.get('true_error_deg')} deg by ground truth "
                      f"(robot's estimate {o['pointing_error_deg']} deg)")
            else:
                print(f"  {o['frames']} arm-camera frames, offset mean {o['mean_offset_px']} px, "
                      f"max {o['max_offset_px']} px, lost {o['lost_frames']}")
            print(f"  {result['sim_seconds']:.2f} s simulated, {result['wall_seconds']:.2f} s wall")
        return 0 if result["success"] else 1
    try:
        episode = run_episode(args.seed, args.task, settings=settings, layout=args.layout,
                              mono=args.mono, n_objects=args.objects, spacing=args.spacing,
                              policy=policy, recorder=recorder, on_phase=on_phase)
    except ValueError as exc:
        print(f"teachbot sim: {exc}", file=sys.stderr)
        return 2
    if out is not None:
        _write_video(out, recorder, keys, args.fps)
    o = episode.outcome
    result = {
        "task": o["task"],
        "seed": args.seed,
        "layout": args.layout,
        "mono": args.mono,
        "success": episode.truth_success,
        "target": o["target"],
        "final_object_position": episode.true_final_position,
        "estimated_final_position": o["final_object_position"],
        "sim_seconds": o["sim_seconds"],
        "wall_seconds": o["wall_seconds"],
        "failure_cause": None if episode.truth_success else episode.truth_cause,
        "robot_believed_success": o["success"],
        "estimated_width": o["estimated_width"],
        "estimated_height": o["estimated_height"],
        "distance_depth": o["distance_depth"],
        "distance_eq24": o["distance_eq24"],
        "centring_steps": o["centring_steps"],
        "seen_kind": o["seen_kind"],
        "alternatives": o["alternatives"],
        "candidates": o["candidates"],
        "displaced": episode.displaced,
        "phases": o["phases"],
    }
    if out is not None:
        result["video"] = str(out / "sim.mp4")
    if args.json:
        print(json.dumps(result))
    else:
        verdict = "success" if result["success"] else f"FAILED ({result['failure_cause']})"
        print(f"{result['task']}: {verdict}")
        if result["alternatives"]:
            print(f"  I see no {result['target']}; there is: {', '.join(result['alternatives'])}")
        if result["candidates"]:
            sides = ", ".join(f"the {c['colour']} one {c['side']}" for c in result["candidates"])
            print(f"  several fit: {sides}")
        print(f"  final object position {result['final_object_position']} (robot's estimate "
              f"{result['estimated_final_position']})")
        print(f"  {result['sim_seconds']:.2f} s simulated, {result['wall_seconds']:.2f} s wall")
        if out is not None:
            print(f"  video and key images in {out}")
    return 0 if result["success"] else 1
