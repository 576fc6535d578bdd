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

import numpy as np
from tqdm import tqdm

from teachbot.config import Settings
from teachbot.control.qlearning import (
    Action,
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
from teachbot.evaluation.control import strict_json


def handle_sim(args: argparse.Namespace, settings: Settings) -> int:
    """``--sim``: guided Q-learning in the simulator, words as guidance and reward."""
    from teachbot.control.guidance import (
        MountedStateModel,
        WordTeacher,
        interpret,
        run_guided_episode,
    )
    from teachbot.robot.sim.guided import GuidedSimConfig, greedy_catch_rate, make_env

    if args.states != "seed":
        raise ValueError("--sim learns the seed's 5 states only")
    config = GuidedSimConfig(camera_roll=args.camera_roll, budget=args.budget,
                             language=args.language, threshold=args.threshold,
                             alpha=args.alpha, max_steps=args.max_steps)
    learner = (_load(args, 5) if args.load
               else QLearner(5, alpha=args.alpha, gamma=config.gamma, seed=args.seed))
    if learner is None:
        return 2
    teacher = (WordTeacher(threshold=args.threshold, budget=args.budget, language=args.language,
                           seed=args.seed + 1)
               if args.teacher != "none" else WordTeacher(threshold=args.threshold, budget=0,
                                                          language=args.language))
    hear = _prompt_person(interpret) if args.teacher == "prompt" else None
    env = make_env(config)
    model = MountedStateModel(args.threshold, {k: Action(k) for k in range(1, 6)})
    outcomes: dict[str, int] = {}
    first_optimal, words = None, 0
    try:
        for episode in tqdm(range(1, args.episodes + 1), desc="training", file=sys.stderr,
                            disable=args.quiet or args.teacher == "prompt"):
            log = run_guided_episode(env, learner, model, teacher, hear=hear,
                                     seed=args.seed * 100_003 + episode)
            model = MountedStateModel(args.threshold, log.right_action)
            outcomes[log.outcome] = outcomes.get(log.outcome, 0) + 1
            words += len(log.words)
            if first_optimal is None and greedy_is_optimal(learner, model):
                first_optimal = episode
            if log.stopped:
                break
        tests = list(range(900_000, 900_000 + (args.test_episodes or 3)))
        scores = greedy_catch_rate(learner, config, tests, env=env)
    finally:
        env.close()
    saved = _save(args, settings, learner, {"camera_roll": args.camera_roll, "states": "seed",
                                            "trained_in": "sim"})
    if saved is False:
        return 2
    result = {"sim": True, "camera_roll": args.camera_roll, "teacher": args.teacher,
              "language": args.language, "episodes": sum(outcomes.values()),
              "training_outcomes": outcomes, "words_heard": words,
              "first_optimal_episode": first_optimal,
              "greedy_optimal": greedy_is_optimal(learner, model),
              "right_action": {k: v.name for k, v in model.right_action.items()},
              "test": scores, "q": np.round(learner.q, 3).tolist(), "saved": saved}
    if args.json:
        json.dump(strict_json(result), sys.stdout, indent=1, allow_nan=False)
        print()
        return 0
    print(f"trained {result['episodes']} episodes in the simulator (camera roll "
          f"{args.camera_roll:g} deg), {words} words heard; outcomes {outcomes}")
    print(f"greedy policy optimal for this mounting: {result['greedy_optimal']} "
          f"(first at episode {first_optimal}); right actions {result['right_action']}")
    print(f"greedy test on {len(tests)} new scenes: catch rate {scores['catch_rate']:.2f}")
    for st, row in enumerate(learner.q, start=1):
        print(f"  S{st} " + " ".join(f"{v:6.2f}" for v in row)
              + f"   greedy {learner.greedy(st).name}")
    if saved:
        print(f"saved {saved}")
    return 0


def _prompt_person(interpret):
    """A person at the terminal: each answer goes through the guidance words."""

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
                interpret(line)
            except ValueError as exc:
                print(exc, file=sys.stderr)
                continue
            return line.strip()

    return hear


def _load(args: argparse.Namespace, n_states: int) -> QLearner | None:
    try:
        learner = QLearner.load(args.load, seed=args.seed)
    except (OSError, ValueError, KeyError) as exc:
        print(f"teachbot train-tracking: cannot load {args.load}: {exc}", file=sys.stderr)
        return None
    if learner.n_states != n_states:
        print(f"teachbot train-tracking: {args.load} has {learner.n_states} states, the "
              f"'{args.states}' model has {n_states}", file=sys.stderr)
        return None
    return learner


def _save(args: argparse.Namespace, settings: Settings, learner: QLearner,
          meta: dict) -> str | bool | None:
    """Write the table where asked; the place written, None for nowhere, False on error."""
    places = []
    if args.out:
        try:
            learner.save(args.out)
        except (OSError, ValueError) as exc:
            print(f"teachbot train-tracking: cannot save {args.out}: {exc}", file=sys.stderr)
            return False
        places.append(args.out)
    if args.memory:
        from teachbot.knowledge.store import KnowledgeStore

        url = args.db or settings.knowledge.db_url
        try:
            with KnowledgeStore(url) as store:
                store.save_policy(args.memory, learner.to_table(),
                                  {**learner.options(), **meta})
        except Exception as exc:  # the store names what was wrong
            print(f"teachbot train-tracking: cannot keep the table in {url}: {exc}",
                  file=sys.stderr)
            return False
        places.append(f"{url} policy {args.memory!r}")
    return ", ".join(places) or None


def handle(args: argparse.Namespace, settings: Settings) -> int:
    if args.sim:
        return handle_sim(args, settings)
    if args.test_episodes is None:
        args.test_episodes = 100
    model = (SeedStateModel(threshold=args.threshold) if args.states == "seed"
             else FineStateModel(threshold=args.threshold))
    if args.load:
        learner = _load(args, model.n_states)
        if learner is None:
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
    saved = _save(args, settings, learner, {"states": args.states, "trained_in": "abstract"})
    if saved is False:
        return 2
    result = {
        "states": args.states, "teacher": args.teacher,
        "episodes": sum(outcomes.values()), "training_outcomes": outcomes,
        "guidance_given": getattr(teacher, "given", 0),
        "first_optimal_episode": first_optimal,
        "greedy_optimal": greedy_is_optimal(learner, model),
        "test": scores, "q": np.round(learner.q, 3).tolist(), "saved": saved,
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
    if saved:
        print(f"saved {saved}")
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
    if args.episodes < 1 or (args.test_episodes or 1) < 1 or args.max_steps < 1:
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

