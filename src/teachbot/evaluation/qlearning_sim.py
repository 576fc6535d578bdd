"""``evaluate qlearning --sim``: seed 000 §2D in the MuJoCo simulator with a scripted
person's words (English or Arabic) as guidance and reward, per arm camera mounting,
dev and held-out learner seeds, tested on scenes never trained on."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from teachbot.control.qlearning import Action
from teachbot.evaluation.control_common import summary
from teachbot.evaluation.progress import Progress, Steps

if TYPE_CHECKING:
    from teachbot.evaluation.qlearning import QlearningParams

HELD_OUT_LEARNER_SEEDS = 100
"""Learner (and training-scene) seeds from here on are held out: never run while building."""
HELD_OUT_SCENES = 900_000
"""Greedy test scenes: seeds never trained on."""


def run_sim_qlearning(args: QlearningParams,
                      progress: Progress | None = None) -> dict[str, Any]:
    """Seed 000 §2D in the simulator with a scripted person's words (issue 10 §7).

    For each camera mounting and each variant (unguided: the person only says
    good / bad; guided: also directions, within a budget), learners of the dev
    seeds 0..S-1 and of the held-out seeds 100..100+S-1 train until their
    greedy policy is optimal for that mounting; each learned policy then runs
    greedily on ``--test-scenes`` scenes never trained on. The seed's diagonal
    rule runs on the same scenes for comparison.
    """
    from teachbot.robot.sim.guided import (
        GuidedSimConfig,
        greedy_catch_rate,
        make_env,
        train_guided,
    )

    n = args.seeds or 5
    blocks = {"dev": list(range(n)),
              "held_out": list(range(HELD_OUT_LEARNER_SEEDS, HELD_OUT_LEARNER_SEEDS + n))}
    variants = {"unguided (good/bad only)": {"budget": 0},
                f"guided, {args.budget} direction words": {"budget": args.budget}}
    tests = list(range(HELD_OUT_SCENES, HELD_OUT_SCENES + args.test_scenes))
    total = len(args.rolls) * (len(variants) * 2 * n + 1) + n
    bar = Steps("qlearning --sim", total, progress)
    rows: list[dict[str, Any]] = []
    rules: dict[str, Any] = {}
    for roll in args.rolls:
        base = GuidedSimConfig(camera_roll=roll, threshold=args.threshold, alpha=args.alpha,
                               max_episodes=args.max_episodes)
        env = make_env(base)
        rules[str(roll)] = greedy_catch_rate({k: Action(k) for k in range(1, 6)}, base, tests,
                                             env=env)
        bar.update()
        todo = [(name, spec, block) for name, spec in variants.items() for block in blocks]
        if roll == args.rolls[-1]:
            todo.append((f"guided, {args.budget} direction words in Arabic",
                         {"budget": args.budget, "language": "ar"}, "dev"))
        for name, spec, block in todo:
            config = GuidedSimConfig(**{**base.__dict__, **spec})
            runs = []
            for seed in blocks[block]:
                run = train_guided(config, seed, env=env)
                score = greedy_catch_rate(run.learner, config, tests, env=env)
                runs.append((run, score))
                bar.update()
            first = runs[0][0]
            rows.append({
                "camera_roll": roll, "variant": name, "seeds": block,
                "learner_seeds": blocks[block],
                "episodes": summary([r.episodes for r, _ in runs]),
                "optimal": sum(r.optimal for r, _ in runs), "runs": len(runs),
                "steps": summary([r.steps for r, _ in runs]),
                "guidance": summary([r.guidance for r, _ in runs]),
                "test_catch_rate": summary([s["catch_rate"] for _, s in runs]),
                "right_action": {k: v.name for k, v in first.right_action.items()},
                "q_table_first_seed": np.round(first.learner.q, 2).tolist(),
                "greedy_first_seed": [first.learner.greedy(k).name for k in range(1, 6)],
                "words_first_seed": first.words[:12],
            })
        env.close()
    return {"sim": True, "threshold": args.threshold, "alpha": args.alpha, "gamma": 0.8,
            "budget": args.budget, "max_episodes": args.max_episodes,
            "test_scenes": tests, "diagonal_rule": rules, "rows": rows}
