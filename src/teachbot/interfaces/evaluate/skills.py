"""``teachbot evaluate skills``: options -> :class:`SkillsParams` -> the report, printed."""

from __future__ import annotations

import argparse

from teachbot.config import Settings
from teachbot.evaluation import skills
from teachbot.evaluation.skills import (
    GOAL_POINT_DEG,
    SKILLS,
    SkillsParams,
    SkillsReport,
    evaluate_skills,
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
        "skills",
        help="pointing error and tracking offset over seeded MuJoCo scenes (ground truth)",
        description=skills.__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("--skill",
                   choices=SKILLS,
                   default="both",
                   help="which skill to evaluate (default both: point and track); honesty: "
                   "grip / point at an absent target in --scenes seeded scenes (an object of "
                   "its colour but another kind is there); kinds: the kind named from above "
                   "by the arm camera, every kind once per seed; chat: in the chat's simulated "
                   "scene of --scenes seeds, find (point at) every object seen, then bring "
                   "one, as the chat's motion port does it (home pose after each); views: the arm "
                   "camera's views of every object of --scenes seeded scenes (teaching), "
                   "counting the other objects moved more than 2 cm")
    add_scene_options(p, scenes=20, scenes_help="pointing scenes (default 20)",
                      first_help="first seed (default 0)")
    add_layout_option(p, "pointing scenes: objects in front (default) or anywhere around the "
                      "robot (it must search by turning)")
    add_mono_option(p)
    p.add_argument("--max-angle", type=float, default=GOAL_POINT_DEG,
                   help="pointing success threshold, degrees (default 10)")
    p.add_argument("--tracks", type=int, default=10, help="tracking runs (default 10)")
    p.add_argument("--seconds", type=float, default=3.0,
                   help="tracking time per run, simulated seconds (default 3)")
    p.add_argument("--speed", type=float, default=0.02,
                   help="speed the object is pushed at while tracked, m/s (default 0.02)")
    p.add_argument("--threshold", type=float, default=0.05,
                   help="tracking dead band of the seed's state 5, normalised offset (default "
                   "0.05, the skill's; grip uses 0.1); the Q-policy is learnt for it")
    add_json_option(p, "print one JSON object")
    p.set_defaults(func=run)


def params_from(args: argparse.Namespace) -> SkillsParams:
    """The parameters the options ask for (ValueError on a bad value)."""
    return SkillsParams(skill=args.skill, scenes=args.scenes, first=args.first,
                        layout=args.layout, mono=args.mono, max_angle=args.max_angle,
                        tracks=args.tracks, seconds=args.seconds, speed=args.speed,
                        threshold=args.threshold)


def run(args: argparse.Namespace, settings: Settings) -> int:
    return run_scenes("skills", args, settings, params_from=params_from,
                      evaluate=evaluate_skills, show=lambda report, _params: print_table(report))


def print_table(report: SkillsReport) -> None:
    result = report.figures
    if "pointing" in result:
        r = result["pointing"]
        head = "RGB-only head camera; " if r["mono"] else ""
        print(f"pointing over {r['scenes']} {r['layout']} scenes ({head}seeds {r['first_seed']}-"
              f"{r['first_seed'] + r['scenes'] - 1}): success {r['success_rate']:.0%} "
              f"(error <= {r['max_angle_deg']:g} deg by ground truth)")
        print(f"  error mean {r['error_deg_mean']:.2f} deg, median {r['error_deg_median']:.2f}, "
              f"max {r['error_deg_max']:.2f}; bearing mean {r['bearing_error_deg_mean']:.2f}, "
              f"max {r['bearing_error_deg_max']:.2f}; pointed from above {r['from_above']}, had "
              f"to search {r['searched']}; "
              f"false beliefs {r['false_beliefs']}")
    if "tracking" in result:
        r = result["tracking"]
        w, h = r.get("image_size", ("?", "?"))
        print(f"tracking {r['runs_per_mode']} runs, {r['seconds']:g} s at {r['speed_m_s']:g} m/s, "
              f"dead band {r['threshold']:g}, arm camera {w}x{h}:")
        for mode in ("q_policy", "hold_still"):
            m = r[mode]
            print(f"  {mode:10s} success {m['success_rate']:.0%}, offset mean "
                  f"{m['mean_offset_px']:.1f} px, max {m['max_offset_px']:.1f} px, lost "
                  f"{m['lost_frames']}/{m['frames']} frames, {m['moves']} arm moves, "
                  f"{m['base_moves']} base moves, {m['out_of_reach_moves']} refused (out of "
                  "reach); at the end (truth) "
                  f"{m['true_final_in_view']} in view, offset {m['true_final_offset_px_mean']:.1f}"
                  f" px, grasp-object {m['grasp_to_object_m_mean'] * 100:.1f} cm")
    if "honesty" in result:
        r = result["honesty"]
        print(f"absent targets over {r['scenes']} scenes (seeds {r['first_seed']}-"
              f"{r['first_seed'] + r['scenes'] - 1}): robot believed success "
              f"{r['believed_success_rate']:.0%}, success by ground truth "
              f"{r['truth_success_rate']:.0%}, named what it saw instead "
              f"{r['named_what_it_saw_rate']:.0%}; causes "
              + ", ".join(f"{k} {v}" for k, v in r["causes"].items())
              + f"; other objects displaced {r['displaced_objects']}")
    if "chat" in result:
        r = result["chat"]
        for verb in ("find", "bring"):
            m = r[verb]
            print(f"chat scene, {verb}: {m['actions']} actions over {r['scenes']} scenes, ok "
                  f"{m['ok_rate']:.0%}, another object moved > 2 cm in {m['displacing_rate']:.0%}"
                  f", back home {m['home_rate']:.0%}")
    if "views" in result:
        r = result["views"]
        print(f"view-taking of {r['objects']} objects over {r['scenes']} scenes (seeds "
              f"{r['first_seed']}-{r['first_seed'] + r['scenes'] - 1}): other objects moved "
              f"> 2 cm {r['displaced_objects']}/{r['other_objects']} "
              f"({r['displaced_object_rate']:.1%}), in {r['takes_displacing']} takes; views "
              f"taken {r['with_views_rate']:.0%} (mean {r['mean_views']:.1f}), back at the "
              f"start {r['back_rate']:.0%}")
    if "kinds" in result:
        r = result["kinds"]
        print(f"kind from above over {r['seeds']} seeds x {len(r['accuracy_by_kind'])} kinds: "
              f"{r['accuracy']:.1%}; " + ", ".join(f"{k} {v:.0%}" for k, v in
                                                    r["accuracy_by_kind"].items()))
        if r["confusion"]:
            print("  confusions: " + ", ".join(f"{k} {v}" for k, v in r["confusion"].items()))
    print(f"  {result['wall_seconds']:.1f} s wall")
