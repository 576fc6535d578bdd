"""``teachbot train-tracking``: teach the arm to centre and catch an object (seed 000 §2D).

Interactive Q-learning on the abstract tracking environment, with a person at
the prompt or a simulated teacher giving guidance; prints the learned Q table
and how well the greedy policy tracks, and saves the table if asked.
"""

from __future__ import annotations

import argparse
import json
import sys

import numpy as np
from tqdm import tqdm

from teachbot.config import Settings
from teachbot.control.qlearning import (
    FineStateModel,
    PromptTeacher,
    QLearner,
    SeedStateModel,
    SimulatedTeacher,
    evaluate_policy,
    greedy_is_optimal,
    run_episode,
)
from teachbot.control.tracking_env import TrackingEnv
from teachbot.interfaces.evaluations.control import strict_json


def handle(args: argparse.Namespace, settings: Settings) -> int:
    model = (SeedStateModel(threshold=args.threshold) if args.states == "seed"
             else FineStateModel(threshold=args.threshold))
    if args.load:
        try:
            learner = QLearner.load(args.load, seed=args.seed)
        except (OSError, ValueError, KeyError) as exc:
            print(f"teachbot train-tracking: cannot load {args.load}: {exc}", file=sys.stderr)
            return 2
        if learner.n_states != model.n_states:
            print(f"teachbot train-tracking: {args.load} has {learner.n_states} states, the "
                  f"'{args.states}' model has {model.n_states}", file=sys.stderr)
            return 2
    else:
        learner = QLearner(model.n_states, alpha=args.alpha, seed=args.seed)
    env = TrackingEnv(threshold=args.threshold, max_steps=args.max_steps,
                      render_mode="ansi" if args.teacher == "prompt" else None)
    if args.teacher == "prompt":

        def ask(prompt: str) -> str:
            # Show where the object is in the arm camera before each question; all
            # of the dialogue goes to stderr so --json output stays clean.
            print(env.render() + prompt, file=sys.stderr, end="", flush=True)
            line = sys.stdin.readline()
            if not line:
                raise EOFError
            return line.rstrip("\n")

        teacher = PromptTeacher(input_fn=ask, output=sys.stderr, budget=args.budget)
    elif args.teacher == "simulated":
        teacher = SimulatedTeacher(threshold=args.threshold, budget=args.budget,
                                   probability=args.probability, seed=args.seed + 1)
    else:
        teacher = None
    outcomes: dict[str, int] = {}
    first_optimal = None
    episodes = range(1, args.episodes + 1)
    for episode in tqdm(episodes, desc="training", file=sys.stderr,
                        disable=args.quiet or args.teacher == "prompt"):
        if args.teacher == "prompt":
            print(f"--- episode {episode} ---", file=sys.stderr)
        log = run_episode(env, learner, model, teacher=teacher, seed=args.seed * 100_003 + episode)
        outcomes[log.outcome] = outcomes.get(log.outcome, 0) + 1
        if args.teacher == "prompt":
            print(f"episode {episode}: {log.outcome} after {log.steps} steps", file=sys.stderr)
        if first_optimal is None and greedy_is_optimal(learner, model):
            first_optimal = episode
        if isinstance(teacher, PromptTeacher) and teacher.stopped:
            break
    scores = evaluate_policy(TrackingEnv(threshold=args.threshold, max_steps=args.max_steps),
                             learner, model, episodes=args.test_episodes)
    if args.out:
        try:
            learner.save(args.out)
        except (OSError, ValueError) as exc:
            print(f"teachbot train-tracking: cannot save {args.out}: {exc}", file=sys.stderr)
            return 2
    result = {
        "states": args.states, "teacher": args.teacher,
        "episodes": sum(outcomes.values()), "training_outcomes": outcomes,
        "guidance_given": getattr(teacher, "given", 0),
        "first_optimal_episode": first_optimal,
        "greedy_optimal": greedy_is_optimal(learner, model),
        "test": scores, "q": np.round(learner.q, 3).tolist(), "saved": args.out,
    }
    if args.json:
        json.dump(strict_json(result), sys.stdout, indent=1, allow_nan=False)
        print()
        return 0
    print(f"trained {result['episodes']} episodes with teacher '{args.teacher}' "
          f"({result['guidance_given']} suggestions); outcomes {outcomes}")
    print(f"greedy policy optimal: {result['greedy_optimal']} "
          f"(first at episode {first_optimal})")
    print(f"greedy test over {args.test_episodes} episodes: success "
          f"{scores['success_rate']:.3f}, mean steps {scores['mean_steps']:.1f}")
    if args.states == "seed":
        print("Q table (rows states 1-5, columns L R U D C):")
        for s, row in enumerate(learner.q, start=1):
            print(f"  S{s} " + " ".join(f"{v:6.2f}" for v in row)
                  + f"   greedy {learner.greedy(s).name}")
    if args.out:
        print(f"saved {args.out}")
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "train-tracking",
        help="teach the arm to centre and catch an object (interactive Q-learning)",
        description="Interactive Q-learning (seed 000 §2D) on the abstract tracking "
        "environment. With --teacher prompt you guide each step: answer l, r, u, d or c "
        "(left, right, up, down, catch; several for a choice), empty for no guidance, q to "
        "stop guiding. Actions: LEFT reduces the object's offset ex, RIGHT increases it, UP "
        "reduces ey, DOWN increases it.",
    )
    parser.add_argument("--teacher", choices=("prompt", "simulated", "none"),
                        default="simulated", help="who guides (default simulated)")
    parser.add_argument("--episodes", type=int, default=30, help="training episodes (30)")
    parser.add_argument("--budget", type=int, default=20,
                        help="most suggestions the teacher gives (default 20; -1 unlimited)")
    parser.add_argument("--probability", type=float, default=1.0,
                        help="simulated teacher: chance of guiding a step (default 1)")
    parser.add_argument("--states", choices=("seed", "fine"), default="seed",
                        help="state model: the seed's 5 states or 5x5 offset x 2 distance bins")
    parser.add_argument("--alpha", type=float, default=0.1, help="learning rate (default 0.1)")
    parser.add_argument("--threshold", type=float, default=0.1,
                        help="dead band, fraction of the half image (default 0.1)")
    parser.add_argument("--max-steps", type=int, default=50, help="steps per episode (50)")
    parser.add_argument("--test-episodes", type=int, default=100,
                        help="greedy test episodes after training (100)")
    parser.add_argument("--load", metavar="FILE", help="start from a saved Q table (.json/.npz)")
    parser.add_argument("--out", metavar="FILE", help="save the Q table (.json or .npz)")
    parser.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    parser.add_argument("--json", action="store_true", help="print the result as JSON")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    parser.set_defaults(func=_checked)


def _checked(args: argparse.Namespace, settings: Settings) -> int:
    if args.episodes < 1 or args.test_episodes < 1 or args.max_steps < 1:
        print("teachbot train-tracking: --episodes, --test-episodes and --max-steps must be "
              "positive", file=sys.stderr)
        return 2
    if args.budget < 0:
        args.budget = None
    try:
        return handle(args, settings)
    except ValueError as exc:
        print(f"teachbot train-tracking: {exc}", file=sys.stderr)
        return 2

