"""The training facades of the commands (issue 11 §1): tracking Q-learning and the
shape model's refusals."""

from __future__ import annotations

from pathlib import Path

import pytest

from teachbot.evaluation.shape_training import ShapeTraining, refusal
from teachbot.evaluation.tracking_training import (
    TrackingTraining,
    keep_learner,
    train_tracking,
)


@pytest.mark.parametrize("options, said", [
    ({"episodes": 0}, "must be positive"),
    ({"teacher": "robot"}, "prompt, simulated, none"),
    ({"states": "many"}, "seed, fine"),
    ({"sim": True, "states": "fine"}, "5 states only"),
    ({"language": "fr"}, "en or ar"),
])
def test_bad_training_options_say_what_is_accepted(options, said):
    with pytest.raises(ValueError, match=said):
        TrackingTraining(**options)


def test_a_short_guided_run_learns_and_is_kept(tmp_path: Path):
    config = TrackingTraining(episodes=20, test_episodes=20, seed=1)
    run = train_tracking(config, quiet=True)
    result = run.result
    assert result["episodes"] == 20 and sum(result["training_outcomes"].values()) == 20
    assert result["guidance_given"] > 0 and run.learner.q.shape == (5, 5)
    assert 0.0 <= result["test"]["success_rate"] <= 1.0
    places = keep_learner(run.learner, out=str(tmp_path / "q.json"), memory="centre",
                          db_url=f"sqlite:///{tmp_path / 'm.db'}", meta={"states": "seed"})
    assert places[0].endswith("q.json") and "policy 'centre'" in places[1]
    with pytest.raises(ValueError, match="needs the memory's URL"):
        keep_learner(run.learner, memory="centre")


def test_the_prompt_teacher_needs_a_person():
    with pytest.raises(ValueError, match="needs a person"):
        train_tracking(TrackingTraining(teacher="prompt", episodes=1), quiet=True)


def test_shape_training_refuses_a_partial_shipped_model_and_rules(tmp_path: Path):
    assert "partial" in refusal(ShapeTraining(only=("raw_nn",)))
    assert refusal(ShapeTraining(only=("raw_nn",), out=str(tmp_path / "m.npz"))) is None
    assert "does not exist" in refusal(ShapeTraining(merge=True, out=str(tmp_path / "x.npz")))
    assert "nothing to train" in refusal(ShapeTraining(only=("contour",),
                                                       out=str(tmp_path / "m.npz")))


def test_shape_training_says_what_the_default_is_made_of(tmp_path: Path):
    said = refusal(ShapeTraining(only=("default",), out=str(tmp_path / "m.npz")))
    assert "assembled from neuro_contour" in said and "drawn_contour" in said
