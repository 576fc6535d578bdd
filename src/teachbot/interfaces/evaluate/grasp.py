"""``teachbot evaluate grasp``: options -> :class:`GraspParams` -> the report, printed."""

from __future__ import annotations

import argparse

from teachbot.config import Settings
from teachbot.evaluation import grasp
from teachbot.evaluation.grasp import (
    GOAL_SUCCESS,
    SEED_BEST_Q,
    GraspParams,
    GraspReport,
    evaluate_grasp,
)
from teachbot.interfaces.evaluate.options import (
    add_json_option,
    add_layout_option,
    add_mono_option,
    add_scene_options,
    run_scenes,
)


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "grasp",
        help="grasp success over seeded MuJoCo scenes, failure causes, RoI quality q",
        description=grasp.__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    add_scene_options(p, scenes=50, scenes_help="number of scenes (default 50)",
                      first_help="first scene seed (default 0)")
    p.add_argument("--min-pixels", type=int, default=30,
                   help="smallest visible object counted for q (default 30 pixels)")
    add_layout_option(p, "objects in front of the robot (default) or anywhere around it "
                      "(search and longer drives)")
    p.add_argument("--objects", type=int, metavar="N",
                   help="objects per scene (default: 3-5 drawn from each seed; at most 9)")
    p.add_argument("--spacing", type=float, default=0.13, metavar="M",
                   help="least distance between object centres, metres (default 0.13)")
    add_mono_option(p)
    p.add_argument("--tracking", type=int, default=0, metavar="N",
                   help="also learn centring inside the simulator's tracking env over N seeds, "
                   "guided vs unguided, and run the shipped policy there (default 0: skip)")
    add_json_option(p, "print one JSON object")
    p.set_defaults(func=run)


def params_from(args: argparse.Namespace) -> GraspParams:
    """The parameters the options ask for (ValueError on a bad count)."""
    return GraspParams(scenes=args.scenes, first=args.first, min_pixels=args.min_pixels,
                       layout=args.layout, objects=args.objects, spacing=args.spacing,
                       mono=args.mono, tracking=args.tracking)


def run(args: argparse.Namespace, settings: Settings) -> int:
    return run_scenes("grasp", args, settings, params_from=params_from,
                      evaluate=evaluate_grasp, show=print_table)


def print_table(report: GraspReport, params: GraspParams) -> None:
    result = report.figures
    mode = " (head camera RGB only)" if params.mono else ""
    print(f"grasp success {result['success_rate']:.1%} over {params.scenes} {params.layout} scenes"
          f"{mode} "
          f"(goal >= {GOAL_SUCCESS:.0%})")
    for verb, rate in result["success_by_task"].items():
        print(f"  {verb:6s} {rate:.1%}")
    if result["failures"]:
        print("failure causes: " + ", ".join(f"{k} {v}" for k, v in result["failures"].items()))
    print(f"robot's belief wrong in {result['false_beliefs']} episodes")
    print(f"other objects displaced > 2 cm: {result['displaced_objects']} "
          f"({result['displaced_object_rate']:.1%} of the others; "
          f"{result['tasks_displacing']:.1%} of the tasks)")
    print(f"mean {result['mean_sim_seconds']:.1f} s simulated, "
          f"{result['mean_wall_seconds']:.2f} s wall per task, "
          f"{result['mean_centring_steps']:.1f} Q-centring steps")
    print(f"robot's estimate of the final object position: mean error "
          f"{result['mean_position_error_m'] * 100:.1f} cm, largest "
          f"{result['max_position_error_m'] * 100:.1f} cm")
    print(f"RoI quality q: mean {result['roi_q_mean']:.3f}, median {result['roi_q_median']:.3f} "
          f"over {result['roi_objects']} objects (seed's best average {SEED_BEST_Q})")
    print(f"  one all-colour extraction instead of asking for the colour: "
          f"{result['roi_q_all_colours_mean']:.3f}")
    print(f"  boxes of >= 400 px: {result['roi_q_mean_boxes_400px_up']:.3f} "
          f"({result['roi_objects_400px_up']} objects)")
    for kind, q in result["roi_q_by_kind"].items():
        print(f"  {kind:9s} {q:.3f}")
    for colour, q in result["roi_q_by_colour"].items():
        print(f"  {colour:9s} {q:.3f}")
    m = result["model_checks"]
    print("servo match, largest error in % of the response over 0.3 s: open loop "
          + ", ".join(f"{j} {v:.2f}" for j, v in m["open_loop_error_pct"].items())
          + "; closed loop " + ", ".join(f"{j} {v:.2f}" for j, v in
                                         m["closed_loop_error_pct"].items()))
    print(f"forward kinematics vs MuJoCo bodies: largest error {m['fk_max_error_m']:.2e} m "
          f"over {m['fk_configurations']} poses")
    if "tracking" in result:
        t = result["tracking"]
        print(f"centring learnt in the simulator over {t['seeds']} seeds: guided "
              f"{t['guided_episodes_mean']:.1f} +- {t['guided_episodes_std']:.1f} episodes "
              f"({t['guided_optimal']} optimal), unguided {t['unguided_episodes_mean']:.1f} +- "
              f"{t['unguided_episodes_std']:.1f} ({t['unguided_optimal']} optimal)")
        s = t["shipped_policy_in_sim"]
        print(f"shipped policy in the simulator: caught {s['success_rate']:.0%}, "
              f"{s['mean_steps']:.1f} steps")
