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
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from teachbot.config import Settings
from teachbot.interfaces.outputs import folder_problem

if TYPE_CHECKING:
    import numpy as np

# The episode runners (MuJoCo, numpy) are imported when the command runs: the
# parser of every command is built for ``teachbot --help``.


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


def _write_video(out: Path, recorder, keys, fps: float) -> None:
    import cv2

    out.mkdir(parents=True, exist_ok=True)
    if recorder.frames:
        h, w = recorder.frames[0].shape[:2]
        video = out / "sim.mp4"
        writer = cv2.VideoWriter(str(video), cv2.VideoWriter.fourcc(*"mp4v"), fps, (w, h))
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


def run(args: argparse.Namespace, settings: Settings) -> int:
    out = Path(args.out) if args.out else None
    if not (math.isfinite(args.fps) and 0 < args.fps <= MAX_FPS):
        print(f"teachbot sim: --fps {args.fps} is not accepted; a number 0 < fps <= "
              f"{MAX_FPS:g} is", file=sys.stderr)
        return 2
    if out is not None and (problem := folder_problem(out)):
        print(f"teachbot sim: {problem}", file=sys.stderr)
        return 2
    from teachbot.evaluation.episodes import (
        VideoRecorder,
        parse_task,
        run_episode,
        run_skill_episode,
        skill_of,
    )

    recorder = VideoRecorder(args.fps) if out else None
    keys: list[tuple[str, np.ndarray]] = []

    def on_phase(name: str, robot) -> None:
        if recorder is not None:
            keys.append((name, recorder.compose(robot)))
        print(f"[{robot.time:6.2f} s] {name}", file=sys.stderr)

    policy = None
    if args.policy:
        from teachbot.agent.policy_file import load_policy

        try:  # the skill centres with the seed's 5 states x 5 actions
            policy = load_policy(args.policy, n_states=5, n_actions=5)
        except ValueError as exc:
            print(f"teachbot sim: --policy: {exc}", file=sys.stderr)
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
