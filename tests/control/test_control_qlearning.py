"""Interactive Q-learning (seed 000 §2D): states, rewards, guided selection, teachers."""

from __future__ import annotations

import io

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from teachbot.control.qlearning import (
    SEED_REWARD,
    SEED_TRAINER_Q,
    Action,
    FineStateModel,
    PromptTeacher,
    QLearner,
    SeedStateModel,
    SimulatedTeacher,
    correct_action,
    evaluate_policy,
    greedy_is_optimal,
    offset_state,
    run_episode,
    train_until_optimal,
)
from teachbot.control.tracking_env import TrackingEnv


def test_actions_are_numbered_as_in_the_seed():
    assert [a.value for a in Action] == [1, 2, 3, 4, 5]
    assert Action(1) is Action.LEFT and Action(5) is Action.CATCH


def test_seed_reward_table():
    assert SEED_REWARD.shape == (5, 5)
    np.testing.assert_array_equal(np.diag(SEED_REWARD), [1, 1, 1, 1, 1])
    np.testing.assert_array_equal(SEED_REWARD[:4, 4], [0, 0, 0, 0])
    assert (SEED_REWARD[~np.eye(5, dtype=bool) & (np.arange(5) < 4)] == -1).all()
    with pytest.raises(ValueError):
        SEED_REWARD[0, 0] = 5


def test_seed_trainer_tables_have_the_right_greedy_policy():
    for q in SEED_TRAINER_Q.values():
        assert (np.argmax(q, axis=1) == np.arange(5)).all()


@pytest.mark.parametrize(
    ("ex", "ey", "state"),
    [(0.5, 0.0, 1), (-0.5, 0.0, 2), (0.0, 0.5, 3), (0.0, -0.5, 4), (0.05, -0.1, 5),
     (0.5, 0.4, 1), (0.3, -0.6, 4), (0.4, 0.4, 1), (-0.2, 0.25, 3)],
)
def test_offset_state_resolves_overlaps_by_dominant_axis(ex, ey, state):
    assert offset_state(ex, ey, threshold=0.1) == state


@settings(max_examples=50, deadline=None)
@given(ex=st.floats(-1e6, 1e6), ey=st.floats(-1e6, 1e6), th=st.floats(1e-6, 1e3))
def test_offset_state_is_always_one_of_five_and_matches_its_reward(ex, ey, th):
    state = offset_state(ex, ey, threshold=th)
    assert state in {1, 2, 3, 4, 5}
    assert SEED_REWARD[state - 1, correct_action(ex, ey, threshold=th) - 1] == 1


def test_offset_state_rejects_bad_input():
    with pytest.raises(ValueError, match="threshold"):
        offset_state(0, 0, threshold=0)
    with pytest.raises(ValueError, match="finite"):
        offset_state(float("nan"), 0, threshold=0.1)


def test_update_is_the_seed_rule():
    learner = QLearner(alpha=0.5, gamma=0.8)
    learner.q[2] = [0, 0, 2.0, 0, 0]
    td = learner.update(1, Action.LEFT, 1.0, 3, terminal=False)
    assert td == pytest.approx(1.0 + 0.8 * 2.0)
    assert learner.q[0, 0] == pytest.approx(0.5 * (1 + 1.6))
    learner.update(5, Action.CATCH, 1.0, 5, terminal=True)
    assert learner.q[4, 4] == pytest.approx(0.5)


def test_guided_selection_stays_inside_the_guidance():
    learner = QLearner(seed=1)
    learner.q[0] = [0, 10, 0, 0, 0]  # Q strongly prefers RIGHT...
    picks = {learner.select(1, {Action.LEFT, Action.UP}) for _ in range(100)}
    assert picks == {Action.LEFT, Action.UP}  # ...but guidance wins, both options drawn
    assert learner.select(1, Action.DOWN) is Action.DOWN


def test_unguided_selection_is_weighted_by_q():
    learner = QLearner(seed=2, temperature=0.5)
    learner.q[0] = [2.0, 0, 0, 0, 0]
    picks = np.array([learner.select(1) for _ in range(2000)])
    share = np.mean(picks == Action.LEFT)
    expected = np.exp(4) / (np.exp(4) + 4)
    assert share == pytest.approx(expected, abs=0.03)


def test_epsilon_greedy_variant():
    learner = QLearner(seed=3, selection="epsilon_greedy", epsilon=0.0)
    learner.q[1] = [0, 0, 0, 3, 0]
    assert {learner.select(2) for _ in range(20)} == {Action.DOWN}


def test_learner_rejects_bad_arguments():
    with pytest.raises(ValueError, match="alpha"):
        QLearner(alpha=0)
    with pytest.raises(ValueError, match="selection"):
        QLearner(selection="greedy")
    with pytest.raises(ValueError, match="state"):
        QLearner().greedy(6)
    with pytest.raises(ValueError, match="guidance"):
        QLearner().select(1, set())


@pytest.mark.parametrize("suffix", [".json", ".npz"])
def test_save_and_load_round_trip(tmp_path, suffix):
    learner = QLearner(alpha=0.3, temperature=0.7, seed=0)
    learner.q = np.arange(25, dtype=float).reshape(5, 5) / 7
    path = tmp_path / f"q{suffix}"
    learner.save(path)
    again = QLearner.load(path)
    np.testing.assert_array_equal(again.q, learner.q)
    assert (again.alpha, again.temperature) == (0.3, 0.7)
    with pytest.raises(ValueError, match=r"\.json or \.npz"):
        learner.save(tmp_path / "q.txt")


def test_simulated_teacher_respects_budget_and_is_right():
    teacher = SimulatedTeacher(threshold=0.1, budget=3, seed=0)
    obs = np.array([0.5, 0.1, 0.5])
    answers = [teacher.suggest(obs, 1) for _ in range(5)]
    assert answers[:3] == [frozenset({Action.LEFT})] * 3
    assert answers[3:] == [None, None]
    assert teacher.given == 3


def test_simulated_teacher_accuracy_zero_is_always_wrong():
    teacher = SimulatedTeacher(budget=None, accuracy=0.0, seed=0)
    obs = np.array([0.0, 0.0, 0.5])
    assert all(teacher.suggest(obs, 5) != {Action.CATCH} for _ in range(20))


def test_prompt_teacher_parses_answers_and_asks_again():
    answers = iter(["x", "l u", "", "c", "q", "r"])
    out = io.StringIO()
    teacher = PromptTeacher(input_fn=lambda prompt: next(answers), output=out)
    obs = np.array([0.3, -0.4, 0.5])
    assert teacher.suggest(obs, 4) == {Action.LEFT, Action.UP}  # "x" rejected, asked again
    assert "unknown action" in out.getvalue()
    assert teacher.suggest(obs, 4) is None
    assert teacher.suggest(obs, 4) == {Action.CATCH}
    assert teacher.suggest(obs, 4) is None and teacher.stopped
    assert teacher.suggest(obs, 4) is None  # stays stopped, does not read "r"
    assert teacher.given == 2


def test_prompt_teacher_drives_a_real_episode():
    env = TrackingEnv(max_steps=30)
    teacher = PromptTeacher(input_fn=lambda prompt: _answer_from_prompt(prompt))
    learner = QLearner(seed=0)
    log = run_episode(env, learner, SeedStateModel(), teacher=teacher, seed=4)
    assert log.outcome == "caught"
    assert log.guided_steps == log.steps


def _answer_from_prompt(prompt: str) -> str:
    # A person reading the printed offset and answering the right move.
    ex = float(prompt.split("ex=")[1].split()[0])
    ey = float(prompt.split("ey=")[1].split()[0])
    return str(int(correct_action(ex, ey, threshold=0.1)))


def test_guided_training_reaches_the_optimal_policy_and_catches():
    model = SeedStateModel(threshold=0.1)
    learner = QLearner(seed=5)
    result = train_until_optimal(TrackingEnv(), learner, model,
                                 teacher=SimulatedTeacher(budget=20, seed=5), seed=5)
    assert result.optimal and result.guidance <= 20
    assert greedy_is_optimal(learner, model)
    assert [learner.greedy(s) for s in range(1, 6)] == list(Action)
    scores = evaluate_policy(TrackingEnv(), learner, model, episodes=50)
    assert scores["success_rate"] == 1.0


def test_unguided_training_also_learns_but_executes_more_steps():
    model = SeedStateModel()
    steps = {}
    for guided in (False, True):
        totals = []
        for seed in range(6):
            teacher = SimulatedTeacher(budget=None, seed=seed) if guided else None
            result = train_until_optimal(TrackingEnv(), QLearner(seed=seed), model,
                                         teacher=teacher, seed=seed)
            assert result.optimal
            totals.append(result.steps)
        steps[guided] = np.mean(totals)
    assert steps[True] < steps[False]


def test_fine_state_model_numbers_cells_and_acceptable_actions():
    model = FineStateModel(threshold=0.1, bins=5, distance_bins=2)
    assert model.n_states == 50
    states = {model((ex, ey, d)) for ex in np.linspace(-1, 1, 21)
              for ey in np.linspace(-1, 1, 21) for d in (0.1, 0.9)}
    assert states == set(range(1, 51))
    centre = model((0.0, 0.0, 0.2))
    assert model.acceptable_actions(centre) == {Action.CATCH}
    assert model.acceptable_actions(model((0.9, -0.9, 0.2))) == {Action.LEFT, Action.DOWN}
    with pytest.raises(ValueError, match="odd"):
        FineStateModel(bins=4)
