"""``teachbot evaluate qlearning``: options -> :class:`QlearningParams` -> the report, printed."""

from __future__ import annotations

import argparse
from typing import Any

import numpy as np

from teachbot.config import Settings
from teachbot.evaluation.qlearning import (
    Action,
    QlearningParams,
    QlearningReport,
    evaluate_qlearning,
)
from teachbot.interfaces.evaluate.options import add_output_options, positive_int, run_quiet


def register(subparsers: argparse._SubParsersAction) -> None:
    q = subparsers.add_parser(
        "qlearning",
        help="interactive Q-learning: episodes to an optimal policy, guided vs unguided",
        description="Seed 000 §2D on the abstract tracking environment: episodes (and steps, "
        "i.e. rewards a trainer gives) until the greedy policy is optimal in all five states, "
        "guided by a simulated teacher with a budget against unguided Q-learning, over many "
        "seeds; the learned Q tables beside the seed's; and the seed's five-state model "
        "against a finer one (offset bins and distance).",
    )
    q.add_argument("--seeds", type=positive_int, default=None,
                   help="random seeds (default 20; with --sim 5 dev + 5 held-out learners)")
    q.add_argument("--sim", action="store_true",
                   help="in the MuJoCo simulator, with a scripted person's words as guidance "
                   "and reward, per camera mounting (slow: minutes)")
    q.add_argument("--rolls", type=float, nargs="+", default=[0.0, 90.0], metavar="DEG",
                   help="--sim: arm camera mountings, degrees about its axis (default 0 90)")
    q.add_argument("--max-episodes", type=positive_int, default=40,
                   help="--sim: training episodes per learner before giving up (default 40)")
    q.add_argument("--test-scenes", type=positive_int, default=4,
                   help="--sim: held-out scenes each learned policy is tested on (default 4)")
    q.add_argument("--budget", type=int, default=20,
                   help="teacher's suggestions per training run (default 20)")
    q.add_argument("--alpha", type=float, default=0.1, help="learning rate (default 0.1)")
    q.add_argument("--threshold", type=float, default=0.1,
                   help="dead band, fraction of the half image (default 0.1)")
    q.add_argument("--max-steps", type=positive_int, default=50,
                   help="steps per episode before it is cut (default 50)")
    q.add_argument("--horizon", type=positive_int, default=100,
                   help="training episodes per run; first/for-good optimal are measured "
                   "within it (default 100)")
    q.add_argument("--train-episodes", type=positive_int, nargs="+", default=[5, 20, 50, 100],
                   metavar="N", help="training lengths for the state-model comparison")
    q.add_argument("--test-episodes", type=positive_int, default=100,
                   help="greedy test episodes per learner (default 100)")
    add_output_options(q)
    q.set_defaults(func=run)


def params_from(args: argparse.Namespace) -> QlearningParams:
    """The parameters the options ask for."""
    return QlearningParams(
        seeds=args.seeds, sim=args.sim, rolls=tuple(args.rolls), max_episodes=args.max_episodes,
        test_scenes=args.test_scenes, budget=args.budget, alpha=args.alpha,
        threshold=args.threshold, max_steps=args.max_steps, horizon=args.horizon,
        train_episodes=tuple(args.train_episodes), test_episodes=args.test_episodes)


def run(args: argparse.Namespace, settings: Settings) -> int:
    return run_quiet(args, settings, params_from=params_from, evaluate=evaluate_qlearning,
                     show=print_tables)


def print_tables(report: QlearningReport) -> None:
    if report.sim:
        _print_sim_qlearning(report.figures)
    else:
        _print_qlearning(report.figures)


def _print_qlearning(result: dict[str, Any]) -> None:
    print(f"episodes until the greedy policy is optimal in all 5 states (first time, and for "
          f"good within {result['horizon']} episodes), {result['seeds']} seeds, alpha "
          f"{result['alpha']}, gamma {result['gamma']}, threshold {result['threshold']}")
    print(f"{'variant':58} {'first: mean±sd (min-max)':>25} {'for good: mean±sd':>18} "
          f"{'steps(horizon)':>14} {'guidance':>8} {'optimal@end':>11}")
    for name, r in result["variants"].items():
        print(f"{name:58} {_fmt(r['episodes'], True):>25} {_fmt(r['settled']):>18} "
              f"{r['steps']['mean']:14.0f} {r['guidance']['mean']:8.1f} "
              f"{r['optimal_at_horizon']:>6}/{result['seeds']}")
    ratio = result["guided_over_unguided"]
    print(f"guided / unguided (budget {result['budget']}): first optimal {ratio['episodes']:.2f}, "
          f"optimal for good {ratio['settled']:.2f} (goal <= {result['goal_ratio']:.2f})")
    print("\nlearning rate: episodes to first optimal (and for good), guided vs unguided")
    for r in result["alpha_sweep"]:
        kind = f"guided, budget {result['budget']}" if r["guided"] else "unguided"
        print(f"  alpha {r['alpha']:<4} {kind:20} first {_fmt(r['episodes']):>14}   "
              f"for good {_fmt(r['settled']):>14}")
    print("\nlearned Q tables (seed 0; rows states 1-5, columns L R U D C):")
    named = dict(result["q_tables_seed0"])
    named.update({f"seed 000 {k}": v for k, v in result["seed_q_tables"].items()})
    for name, table in named.items():
        print(f"  {name}")
        for s, row in enumerate(table, start=1):
            best = Action(int(np.argmax(row)) + 1).name
            print(f"    S{s} " + " ".join(f"{v:6.2f}" for v in row) + f"   greedy {best}")
    print("\nstate models: greedy tracking after N training episodes "
          "(success rate mean±sd, mean steps to catch)")
    print(f"{'model':44} {'condition':24} {'guided':>6} {'N':>4} {'success':>14} {'steps':>6}")
    for r in result["state_models"]:
        s = r["success_rate"]
        print(f"{r['model']:44} {r['condition']:24} {('yes' if r['guided'] else 'no'):>6} "
              f"{r['train_episodes']:>4} {s['mean']:7.3f}±{s['std']:5.3f} {r['mean_steps']:6.1f}")


def _fmt(summary: dict[str, float], with_range: bool = False) -> str:
    text = f"{summary['mean']:.2f} ± {summary['std']:.2f}"
    if with_range:
        text += f" ({summary['min']:.0f}-{summary['max']:.0f})"
    return text


def _print_sim_qlearning(result: dict[str, Any]) -> None:
    print(f"guided Q-learning in the simulator (seed 000 §2D): episodes until the greedy "
          f"policy is optimal for the camera as mounted (cap {result['max_episodes']}), and the "
          f"learned policy's catch rate on {len(result['test_scenes'])} scenes never trained on")
    print(f"{'roll':>4} {'variant':44} {'seeds':9} {'episodes mean±sd (min-max)':>27} "
          f"{'optimal':>7} {'steps':>6} {'words':>6} {'test catch':>10}")
    for r in result["rows"]:
        print(f"{r['camera_roll']:>4g} {r['variant']:44} {r['seeds']:9} "
              f"{_fmt(r['episodes'], True):>27} {r['optimal']:>3}/{r['runs']:<3} "
              f"{r['steps']['mean']:6.1f} {r['guidance']['mean']:6.1f} "
              f"{r['test_catch_rate']['mean']:10.2f}")
    print("\nthe seed's diagonal rule (state k -> action k) on the same test scenes:")
    for roll, score in result["diagonal_rule"].items():
        print(f"  camera roll {roll:>4} deg: catch rate {score['catch_rate']:.2f}")
    print("\nlearned greedy policy (first seed) per mounting:")
    seen = set()
    for r in result["rows"]:
        if r["camera_roll"] in seen:
            continue
        seen.add(r["camera_roll"])
        print(f"  roll {r['camera_roll']:>4g}: right {list(r['right_action'].values())}, "
              f"learned {r['greedy_first_seed']}")
