"""A person's words guide and reward the tracking Q-learning (pure parts)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from teachbot.control.guidance import (
    Guidance,
    MountedStateModel,
    WordTeacher,
    interpret,
    optimal_actions,
    run_guided_episode,
)
from teachbot.control.qlearning import Action, QLearner, greedy_is_optimal
from teachbot.control.tracking_env import TrackingEnv


@pytest.mark.parametrize("text, expected", [
    ("left", Guidance(action=Action.LEFT)),
    ("Go RIGHT!", Guidance(action=Action.RIGHT)),
    ("up", Guidance(action=Action.UP)),
    ("down.", Guidance(action=Action.DOWN)),
    ("good", Guidance(reward=1.0)),
    ("bad, left", Guidance(action=Action.LEFT, reward=-1.0)),
    ("stop", Guidance(stop=True)),
    ("يسار", Guidance(action=Action.LEFT)),
    ("إلى اليسار", Guidance(action=Action.LEFT)),
    ("يساراً", Guidance(action=Action.LEFT)),
    ("يمين", Guidance(action=Action.RIGHT)),
    ("فوق", Guidance(action=Action.UP)),
    ("تحت", Guidance(action=Action.DOWN)),
    ("جيد", Guidance(reward=1.0)),
    ("جيّد!", Guidance(reward=1.0)),
    ("سيء", Guidance(reward=-1.0)),
    ("سيئ", Guidance(reward=-1.0)),
    ("توقف", Guidance(stop=True)),
])
def test_words_in_both_languages_map_to_actions_rewards_and_stop(text, expected):
    assert interpret(text) == expected


def test_unknown_or_contradictory_words_are_refused_with_the_accepted_list():
    with pytest.raises(ValueError, match="accepted words: left"):
        interpret("banana")
    with pytest.raises(ValueError, match="two different actions"):
        interpret("left right")
    with pytest.raises(ValueError, match="two different rewards"):
        interpret("جيد سيء")
    with pytest.raises(ValueError, match="text"):
        interpret(3)


@settings(max_examples=200, deadline=None)
@given(st.text(max_size=40))
def test_any_text_gives_guidance_or_a_clear_error(text):
    try:
        g = interpret(text)
    except ValueError as exc:
        assert "accepted words" in str(exc) or "say one of" in str(exc)
    else:
        assert g.action is not None or g.reward is not None or g.stop


def test_right_actions_follow_the_camera_mounting():
    diagonal = {k: Action(k) for k in range(1, 6)}
    assert optimal_actions(TrackingEnv().action_effects()) == diagonal
    turned = optimal_actions(TrackingEnv(camera_roll=180).action_effects())
    assert turned == {1: Action.RIGHT, 2: Action.LEFT, 3: Action.DOWN, 4: Action.UP,
                      5: Action.CATCH}
    quarter = optimal_actions(TrackingEnv(camera_roll=90).action_effects())
    assert quarter != diagonal and sorted(quarter.values()) == list(Action)
    with pytest.raises(ValueError, match="four moves"):
        optimal_actions({Action.LEFT: (1.0, 0.0)})


def test_the_teacher_judges_by_what_happened():
    t = WordTeacher(language="ar")
    assert t.judge((0.5, 0.1), (0.4, 0.1), Action.LEFT, "running") == "جيد"
    assert t.judge((0.5, 0.1), (0.5, 0.0), Action.UP, "running") == "سيء"  # not the worst axis
    assert t.judge((0.05, 0.0), (0.05, 0.0), Action.CATCH, "caught") == "جيد"
    assert t.judge((0.5, 0.0), (0.5, 0.0), Action.CATCH, "missed") == "سيء"
    assert t.judge((0.05, 0.0), (0.15, 0.0), Action.RIGHT, "running") == "سيء"
    t = WordTeacher(budget=1)
    right = {k: Action(k) for k in range(1, 6)}
    assert t.suggest((0.5, 0.0), right) == "left" and t.suggest((0.5, 0.0), right) is None


@pytest.mark.parametrize("roll", [0, 90])
def test_words_teach_the_mountings_policy_not_the_diagonal(roll):
    env = TrackingEnv(camera_roll=roll)
    learner = QLearner(seed=1)
    teacher = WordTeacher(budget=20, seed=1)
    model = None
    for episode in range(1, 61):
        log = run_guided_episode(env, learner, model or MountedStateModel(0.1, {}), teacher,
                                 seed=episode)
        model = MountedStateModel(0.1, log.right_action)
        if greedy_is_optimal(learner, model):
            break
    assert greedy_is_optimal(learner, model), learner.q
    greedy = [learner.greedy(s) for s in range(1, 6)]
    assert greedy == [model.right_action[s] for s in range(1, 6)]
    assert (greedy == list(Action)) == (roll == 0)  # the diagonal only where it is right


def test_stop_ends_the_episode_and_a_person_can_replace_the_script():
    env = TrackingEnv()
    heard = []

    def person(kind, context):
        heard.append(kind)
        return "good" if kind == "judge" and len(heard) < 4 else ("توقف" if len(heard) >= 4
                                                                  else None)

    log = run_guided_episode(env, QLearner(seed=0), MountedStateModel(0.1, {}), hear=person,
                             seed=3)
    assert log.stopped and log.outcome == "stopped" and log.words[-1] == "توقف"
    assert log.total_reward == 1.0 and log.steps == 2  # the second judgement was "stop"


def test_q_table_round_trips_through_plain_lists():
    learner = QLearner(alpha=0.3, temperature=0.7, seed=0)
    learner.q[0, 1] = 2.5
    table, options = learner.to_table(), learner.options()
    assert isinstance(table, list) and all(isinstance(v, float) for row in table for v in row)
    again = QLearner.from_table(table, options)
    np.testing.assert_array_equal(again.q, learner.q)
    assert again.alpha == 0.3 and again.temperature == 0.7
    with pytest.raises(ValueError, match="finite"):
        QLearner.from_table([[1.0, float("nan")]])
    with pytest.raises(ValueError, match="rows of numbers"):
        QLearner.from_table([["a", 1]])
    with pytest.raises(ValueError, match="unknown Q-learner option"):
        QLearner.from_table(table, {"speed": 1})
