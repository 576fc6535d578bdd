"""Guided Q-learning in the simulator: a scripted person's words teach the
policy for the camera as it is mounted (issue 10 §7)."""

from __future__ import annotations

from teachbot.control.guidance import optimal_actions
from teachbot.control.qlearning import Action
from teachbot.robot.sim.guided import GuidedSimConfig, greedy_catch_rate, make_env, train_guided

DIAGONAL = {k: Action(k) for k in range(1, 6)}


def test_the_default_arm_camera_needs_the_diagonal_and_a_turned_one_does_not():
    for roll, diagonal in ((0, True), (90, False)):
        env = make_env(GuidedSimConfig(camera_roll=roll, arm_size=(64, 48)))
        try:
            _, info = env.reset(seed=5)
            right = optimal_actions(env.action_effects())
            assert (right == DIAGONAL) == diagonal
            if info["state"] != 5:  # the env's own reward names moves by their effect too
                assert env.step(int(right[info["state"]]))[1] == 1.0
        finally:
            env.close()


def test_arabic_words_teach_a_turned_camera_in_the_simulator_and_the_policy_catches():
    config = GuidedSimConfig(camera_roll=90, budget=20, language="ar", max_episodes=25,
                             arm_size=(64, 48))
    run = train_guided(config, seed=1)
    assert run.optimal and run.guidance > 0
    assert len(run.history) == run.episodes and run.history[-1]["optimal"]
    assert sum(h["steps"] for h in run.history) == run.steps
    assert {"جيد", "سيء"} & set(run.words) and not {"good", "bad"} & set(run.words)
    greedy = {s: run.learner.greedy(s) for s in range(1, 6)}
    assert greedy == run.right_action != DIAGONAL
    held_out = greedy_catch_rate(run.learner, config, [7001, 7002])
    assert held_out["catch_rate"] == 1.0
    table = run.learner.to_table()
    assert len(table) == 5 and all(len(row) == 5 for row in table)
