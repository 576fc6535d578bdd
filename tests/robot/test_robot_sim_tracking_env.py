"""The MuJoCo tracking env: the gymnasium contract and the learned policy inside it."""

from __future__ import annotations

import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from teachbot.control.qlearning import (
    QLearner,
    SeedStateModel,
    SimulatedTeacher,
    run_episode,
    train_until_optimal,
)
from teachbot.control.tracking_env import action_space, observation_space
from teachbot.robot.sim.tracking_env import ENV_ID, SimTrackingEnv


@pytest.fixture(scope="module")
def env():
    e = SimTrackingEnv(arm_size=(96, 72))
    yield e
    e.close()


def test_passes_gymnasium_check_env_with_the_abstract_envs_spaces(env):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # "no spec" render-mode note
        check_env(env, skip_render_check=True)
    assert env.observation_space == observation_space()
    assert env.action_space == action_space()


def test_registered_and_makeable():
    e = gym.make(ENV_ID, arm_size=(64, 48))
    obs, info = e.reset(seed=3)
    assert e.observation_space.contains(obs)
    assert info["outcome"] == "running"
    e.close()


def test_left_reduces_ex_and_up_reduces_ey_as_the_seed_table_needs(env):
    env.reset(seed=11)
    for action, axis in ((1, 0), (3, 1)):
        before = env.true_offset()[axis]
        env.step(2 if action == 1 else 4)  # the opposite move first, to have room
        mid = env.true_offset()[axis]
        env.step(action)
        after = env.true_offset()[axis]
        assert mid > before and after < mid


def test_guided_learning_in_the_simulator_reaches_an_optimal_greedy_policy(env):
    model = SeedStateModel(threshold=env.threshold)
    learner = QLearner(seed=2)
    teacher = SimulatedTeacher(threshold=env.threshold, budget=200, seed=2)
    result = train_until_optimal(env, learner, model, teacher=teacher, max_episodes=30, seed=2)
    assert result.optimal
    caught = [run_episode(env, learner, model, learn=False, greedy=True, seed=100 + k).outcome
              for k in range(4)]
    assert caught.count("caught") >= 3
    assert np.argmax(learner.q, axis=1).tolist() == [0, 1, 2, 3, 4]


def test_bad_actions_and_options_raise(env):
    env.reset(seed=0)
    with pytest.raises(ValueError, match="action"):
        env.step(9)
    with pytest.raises(ValueError, match="threshold"):
        SimTrackingEnv(threshold=2.0)


def test_a_missed_catch_ends_the_episode_as_in_the_kinematic_env(env):
    # the rule that had drifted between the two envs: now one env, two backends
    from teachbot.control.qlearning import Action
    from teachbot.control.tracking_env import TrackingEnv

    assert isinstance(env, TrackingEnv) and env.missed_catch_ends
    for seed in range(20):
        _, info = env.reset(seed=seed)
        if info["state"] != 5:
            break
    _, reward, terminated, _, info = env.step(int(Action.CATCH))
    assert terminated and info["outcome"] == "missed" and reward == 0.0
