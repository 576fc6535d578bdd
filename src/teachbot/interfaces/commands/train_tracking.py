"""``teachbot train-tracking``: teach the arm to centre and catch an object (seed 000 §2D).

Interactive Q-learning on the abstract tracking environment, with a person at
the prompt or a simulated teacher giving guidance; prints the learned Q table
and how well the greedy policy tracks, and saves the table if asked.

With ``--sim`` the robot learns in the MuJoCo simulator and the person's
*words* are the guidance and the reward (:mod:`teachbot.control.guidance`):
at the prompt a person types "left", "right", "up", "down", "catch" (or
يسار يمين فوق تحت امسك) before a move and "good" / "bad" (جيد / سيء) after it,
"stop" (توقف) to end; ``--teacher simulated`` is a scripted person.
``--memory NAME`` keeps the learned table in the knowledge store
(``KnowledgeStore.save_policy``), where the skills can load it.
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from teachbot.config import Settings

# The learning (numpy, the tracking env, MuJoCo for --sim) is in
# teachbot.evaluation.tracking_training, imported when the command runs.


def _prompt_person(check: Any):
    """A person at the terminal in the simulator: each answer must be guidance words."""

    def hear(kind: str, context: dict) -> str | None:
        ex, ey = context["offset"] if kind == "suggest" else context["after"]
        if kind == "suggest":
            question = (f"object at ex={ex:+.2f} ey={ey:+.2f}: which way? "
                        "[left/right/up/down/catch, يسار/يمين/فوق/تحت, empty=none, stop] ")
        else:
            question = (f"{context['action'].name} -> ex={ex:+.2f} ey={ey:+.2f} "
                        f"({context['outcome']}): good or bad? [good/bad, جيد/سيء, "
                        "empty=none, stop] ")
        while True:
            print(question, file=sys.stderr, end="", flush=True)
            line = sys.stdin.readline()
            if not line:
                return "stop"
            if not line.strip():
                return None
            try:
                check(line)
            except ValueError as exc:
                print(exc, file=sys.stderr)
                continue
            return line.strip()

    return hear


def _ask(prompt: str) -> str:
    """A person at the terminal on the abstract env; all of the dialogue goes to
    stderr so --json output stays clean."""
    print(prompt, file=sys.stderr, end="", flush=True)
    line = sys.stdin.readline()
    if not line:
        raise EOFError
    return line.rstrip("\n")


def handle(args: argparse.Namespace, settings: Settings) -> int:
    from teachbot.agent.policy_file import load_policy
    from teachbot.evaluation.control import strict_json
    from teachbot.evaluation.tracking_training import (
        TrackingTraining,
        check_guidance,
        keep_learner,
        train_tracking,
    )

    config = TrackingTraining(
        teacher=args.teacher, episodes=args.episodes, budget=args.budget,
        probability=args.probability, states=args.states, alpha=args.alpha,
        threshold=args.threshold, max_steps=args.max_steps, test_episodes=args.test_episodes,
        sim=args.sim, camera_roll=args.camera_roll, language=args.language, seed=args.seed)
    learner = None
    if args.load:
        try:
            learner = load_policy(args.load, n_states=config.n_states, seed=args.seed)
        except ValueError as exc:
            print(f"teachbot train-tracking: --load: {exc}", file=sys.stderr)
            return 2
    run = train_tracking(config, learner, ask=_ask, hear=_prompt_person(check_guidance),
                         output=sys.stderr, quiet=args.quiet)
    meta = ({"camera_roll": args.camera_roll, "states": "seed", "trained_in": "sim"} if args.sim
            else {"states": args.states, "trained_in": "abstract"})
    try:
        places = keep_learner(run.learner, out=args.out, memory=args.memory,
                              db_url=args.db or settings.knowledge.db_url, meta=meta)
    except ValueError as exc:
        print(f"teachbot train-tracking: {exc}", file=sys.stderr)
        return 2
    result = dict(run.result)
    result["saved"] = ", ".join(places) or None
    if args.json:
        shown = {k: v for k, v in result.items() if k not in ("test_episodes", "test_scenes")}
        json.dump(strict_json(shown), sys.stdout, indent=1, allow_nan=False)
        print()
        return 0
    print(_summary(result, run.learner, args))
    return 0


def _summary(result: dict, learner: Any, args: argparse.Namespace) -> str:
    lines = []
    scores = result["test"]
    if args.sim:
        lines += [f"trained {result['episodes']} episodes in the simulator (camera roll "
                  f"{args.camera_roll:g} deg), {result['words_heard']} words heard; outcomes "
                  f"{result['training_outcomes']}",
                  f"greedy policy optimal for this mounting: {result['greedy_optimal']} "
                  f"(first at episode {result['first_optimal_episode']}); right actions "
                  f"{result['right_action']}",
                  f"greedy test on {result['test_scenes']} new scenes: catch rate "
                  f"{scores['catch_rate']:.2f}"]
    else:
        lines += [f"trained {result['episodes']} episodes with teacher '{args.teacher}' "
                  f"({result['guidance_given']} suggestions); outcomes "
                  f"{result['training_outcomes']}",
                  f"greedy policy optimal: {result['greedy_optimal']} "
                  f"(first at episode {result['first_optimal_episode']})",
                  f"greedy test over {result['test_episodes']} episodes: success "
                  f"{scores['success_rate']:.3f}, mean steps {scores['mean_steps']:.1f}"]
        if args.states == "seed":
            lines.append("Q table (rows states 1-5, columns L R U D C):")
    if args.sim or args.states == "seed":
        for s, row in enumerate(learner.q, start=1):
            lines.append(f"  S{s} " + " ".join(f"{v:6.2f}" for v in row)
                         + f"   greedy {learner.greedy(s).name}")
    if result["saved"]:
        lines.append(f"saved {result['saved']}")
    return "\n".join(lines)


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
    parser.add_argument("--test-episodes", type=int, default=None,
                        help="greedy test episodes after training (100; --sim: 3 scenes)")
    parser.add_argument("--sim", action="store_true",
                        help="learn in the MuJoCo simulator; the teacher's words are guidance "
                        "and reward")
    parser.add_argument("--camera-roll", type=float, default=0.0, metavar="DEG",
                        help="--sim: arm camera turned about its axis (default 0)")
    parser.add_argument("--language", choices=("en", "ar"), default="en",
                        help="--sim: the simulated teacher's language (default en)")
    parser.add_argument("--memory", metavar="NAME",
                        help="keep the learned table in the knowledge store under NAME")
    parser.add_argument("--db", metavar="URL",
                        help="knowledge store for --memory (default: settings knowledge.db_url)")
    parser.add_argument("--load", metavar="FILE", help="start from a saved Q table (.json/.npz)")
    parser.add_argument("--out", metavar="FILE", help="save the Q table (.json or .npz)")
    parser.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    parser.add_argument("--json", action="store_true", help="print the result as JSON")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    parser.set_defaults(func=_checked)


def _checked(args: argparse.Namespace, settings: Settings) -> int:
    if args.budget < 0:
        args.budget = None
    try:
        return handle(args, settings)
    except ValueError as exc:
        print(f"teachbot train-tracking: {exc}", file=sys.stderr)
        return 2
