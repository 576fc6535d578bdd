"""The abstract tracking environment and its gymnasium contract."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from hypothesis import given, settings
from hypothesis import strategies as st

from teachbot.control.qlearning import Action, correct_action
from teachbot.control.tracking_env import (
    ENV_ID,
    TrackingEnv,
    action_space,
    make_observation,
    observation_space,
    offset_from_pixels,
    score_action,
    train_policy,
)


def test_registered_env_passes_check_env():
    env = gym.make(ENV_ID)
    check_env(env.unwrapped, skip_render_check=True)
    env.close()


def test_make_with_module_prefix_registers_and_builds():
    env = gym.make("teachbot.control.tracking_env:teachbot/Tracking-v0", max_steps=7)
    assert env.spec.id == ENV_ID and env.unwrapped.max_steps == 7


def test_noisy_drifting_env_with_render_passes_check_env():
    env = gym.make(ENV_ID, drift=0.02, observation_noise=0.02, render_mode="ansi")
    check_env(env.unwrapped)
    assert "O" in env.unwrapped.render()


def test_spaces_are_the_documented_contract():
    env = TrackingEnv()
    assert env.observation_space == observation_space()
    assert env.action_space == action_space()
    assert env.observation_space.shape == (3,) and env.observation_space.dtype == np.float32
    assert [int(a) for a in Action] == list(range(env.action_space.start,
                                                   env.action_space.start + env.action_space.n))


def test_moves_shift_the_offset_in_the_documented_directions():
    env = TrackingEnv(step_size=0.1, reference_distance=0.5)
    obs, _ = env.reset(seed=0, options={"offset": (0.5, 0.5), "distance": 0.5})
    moves = {Action.LEFT: (-0.1, 0), Action.RIGHT: (0.1, 0), Action.UP: (0, -0.1),
             Action.DOWN: (0, 0.1)}
    for action, (dx, dy) in moves.items():
        before = obs
        obs, *_ = env.step(int(action))
        np.testing.assert_allclose(obs[:2] - before[:2], (dx, dy), atol=1e-6)


def test_near_objects_move_further_per_step():
    env = TrackingEnv(step_size=0.1, reference_distance=0.5)
    env.reset(seed=0, options={"offset": (0.5, 0.0), "distance": 0.25})
    obs, *_ = env.step(int(Action.LEFT))
    assert obs[0] == pytest.approx(0.3, abs=1e-6)


def test_rewards_follow_seed_table_and_catch_ends_in_centre():
    env = TrackingEnv()
    env.reset(seed=0, options={"offset": (0.5, 0.0), "distance": 0.5})
    _, reward, terminated, _, info = env.step(int(Action.UP))
    assert reward == -1 and not terminated
    _, reward, terminated, _, info = env.step(int(Action.CATCH))
    assert reward == 0 and terminated and info["outcome"] == "missed"  # gripped air
    env.reset(seed=0, options={"offset": (0.05, 0.0), "distance": 0.5})
    _, reward, terminated, _, info = env.step(int(Action.CATCH))
    assert reward == 1 and terminated and info["outcome"] == "caught"


def test_missed_catch_can_leave_the_episode_running():
    env = TrackingEnv(missed_catch_ends=False)
    obs, _ = env.reset(seed=0, options={"offset": (0.5, 0.0), "distance": 0.5})
    after, reward, terminated, _, _ = env.step(int(Action.CATCH))
    assert reward == 0 and not terminated
    np.testing.assert_array_equal(after, obs)


def test_object_pushed_out_of_view_is_lost():
    env = TrackingEnv()
    env.reset(seed=0, options={"offset": (0.95, 0.0), "distance": 0.5})
    _, _, terminated, truncated, info = env.step(int(Action.RIGHT))
    assert terminated and not truncated and info["outcome"] == "lost"


def test_episode_truncates_after_max_steps():
    env = TrackingEnv(max_steps=3)
    env.reset(seed=0, options={"offset": (0.5, 0.0), "distance": 0.5})
    moves = [Action.UP, Action.DOWN, Action.UP]
    ends = [env.step(int(a))[3] for a in moves]
    assert ends == [False, False, True]


def test_teacher_policy_always_catches():
    env = TrackingEnv(max_steps=60)
    for seed in range(30):
        _, info = env.reset(seed=seed)
        while True:
            ex, ey = info["offset"]
            action = correct_action(ex, ey, threshold=0.1)
            _, _, terminated, truncated, info = env.step(int(action))
            if terminated or truncated:
                break
        assert info["outcome"] == "caught"


@settings(max_examples=50, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), actions=st.lists(st.integers(1, 5), max_size=60),
       drift=st.sampled_from([0.0, 0.05]), noise=st.sampled_from([0.0, 0.05]))
def test_observations_always_inside_the_space(seed, actions, drift, noise):
    env = TrackingEnv(drift=drift, observation_noise=noise)
    obs, _ = env.reset(seed=seed)
    assert env.observation_space.contains(obs)
    for action in actions:
        obs, reward, terminated, truncated, _ = env.step(action)
        assert env.observation_space.contains(obs) and reward in (-1.0, 0.0, 1.0)
        if terminated or truncated:
            break


def test_bad_arguments_raise():
    with pytest.raises(ValueError, match="action"):
        env = TrackingEnv()
        env.reset(seed=0)
        env.step(0)
    with pytest.raises(ValueError, match="threshold"):
        TrackingEnv(threshold=0)
    with pytest.raises(ValueError, match="offset"):
        TrackingEnv().reset(options={"offset": (2.0, 0.0)})


def test_reward_table_can_be_replaced():
    table = np.zeros((5, 5))
    table[4, 4] = 5.0
    env = TrackingEnv(reward_table=table)
    env.reset(seed=0, options={"offset": (0.0, 0.05), "distance": 0.5})
    assert env.step(int(Action.CATCH))[1] == 5.0
    with pytest.raises(ValueError, match="5x5"):
        TrackingEnv(reward_table=np.zeros((4, 5)))


def test_helpers_for_robot_backed_envs():
    assert offset_from_pixels(160, 120, width=320, height=240) == (0.0, 0.0)
    assert offset_from_pixels(320, 0, width=320, height=240) == (1.0, -1.0)
    obs = make_observation(0.5, -2.0, 1.5, max_distance=1.0)
    assert observation_space().contains(obs)
    np.testing.assert_allclose(obs, [0.5, -1.0, 1.0])
    assert score_action(0.5, 0.0, Action.LEFT, threshold=0.1) == (1.0, "running")
    assert score_action(0.5, 0.0, Action.CATCH, threshold=0.1) == (0.0, "missed")
    assert score_action(0.0, 0.05, Action.CATCH, threshold=0.1) == (1.0, "caught")
    assert score_action(0.0, 0.5, Action.LEFT, threshold=0.1) == (-1.0, "running")
    with pytest.raises(ValueError, match="image size"):
        offset_from_pixels(0, 0, width=0, height=10)
    with pytest.raises(ValueError, match="finite"):
        make_observation(float("nan"), 0.0, 0.5)


def test_train_policy_is_repeatable_and_optimal():
    from teachbot.control.qlearning import SeedStateModel, greedy_is_optimal

    a, b = train_policy(seed=3), train_policy(seed=3)
    np.testing.assert_array_equal(a.q, b.q)
    assert greedy_is_optimal(a, SeedStateModel())


class _StubBackend:
    """A backend at the seam: a fixed true offset, a scripted view, a scripted reach."""

    render_modes = ("ansi",)

    def __init__(self, offset, *, seen=True, reachable=True):
        self.offset, self.seen, self.reachable = offset, seen, reachable
        self.actions = []

    def reset(self, rng, options, *, threshold):
        self.actions.clear()

    def act(self, action):
        self.actions.append(action)
        return self.reachable

    def observe(self, rng):
        return make_observation(*self.offset, 0.5), self.seen

    def true_offset(self):
        return self.offset

    def action_effects(self):
        return {Action.LEFT: (-1.0, 0.0), Action.RIGHT: (1.0, 0.0), Action.UP: (0.0, -1.0),
                Action.DOWN: (0.0, 1.0)}

    def info(self):
        return {"stub": True}

    def render(self, mode):
        return "stub\n"

    def close(self):
        pass


@pytest.mark.parametrize("missed_catch_ends", [True, False])
def test_the_rules_are_the_envs_whatever_the_backend(missed_catch_ends):
    backend = _StubBackend((0.5, 0.0))
    env = TrackingEnv(backend, missed_catch_ends=missed_catch_ends, max_steps=3)
    env.reset(seed=0)
    _, reward, terminated, _, info = env.step(int(Action.CATCH))
    assert reward == 0.0 and info["stub"] and info["state"] == 1
    assert terminated == missed_catch_ends
    assert info["outcome"] == ("missed" if missed_catch_ends else "running")
    # an ended catch moves nothing; a continued one is passed to the backend
    assert backend.actions == ([] if missed_catch_ends else [Action.CATCH])
    _, reward, terminated, _, info = env.step(int(Action.LEFT))
    assert reward == 1.0 and info["outcome"] in ("running", "truncated")
    backend.offset = (0.0, 0.05)
    env.reset(seed=1)
    _, reward, terminated, _, info = env.step(int(Action.CATCH))
    assert reward == 1.0 and terminated and info["outcome"] == "caught"


@pytest.mark.parametrize("seen, reachable", [(False, True), (True, False)])
def test_an_object_out_of_view_or_out_of_reach_is_lost(seen, reachable):
    env = TrackingEnv(_StubBackend((0.5, 0.0), seen=seen, reachable=reachable))
    env.reset(seed=0)
    _, _, terminated, truncated, info = env.step(int(Action.RIGHT))
    assert terminated and not truncated and info["outcome"] == "lost"


def test_backend_and_kinematic_options_do_not_mix():
    with pytest.raises(ValueError, match="default backend"):
        TrackingEnv(_StubBackend((0.5, 0.0)), drift=0.1)
    with pytest.raises(ValueError, match="unknown tracking env option"):
        TrackingEnv(speed=3)
    with pytest.raises(ValueError, match="render_mode"):
        TrackingEnv(_StubBackend((0.5, 0.0)), render_mode="rgb_array")


def test_rewards_name_each_move_by_its_effect_on_the_camera():
    # a camera turned half round: RIGHT now does LEFT's job, so it earns LEFT's reward
    env = TrackingEnv(camera_roll=180)
    env.reset(seed=0, options={"offset": (0.5, 0.0), "distance": 0.5})
    _, reward, *_ = env.step(int(Action.RIGHT))
    assert reward == 1.0 and env.true_offset()[0] < 0.5
    _, reward, *_ = env.step(int(Action.LEFT))
    assert reward == -1.0
