"""The ``[views]`` section of the settings: the view-taking planner's clearance
(issue 10 §1: skill parameters are sections of the one Settings)."""

from __future__ import annotations

from dataclasses import asdict
from pathlib import Path

import pytest

from teachbot.agent.skills.config import SkillParams
from teachbot.agent.skills.views import ClearanceParams
from teachbot.config import ViewsSettings, known_environment, load_settings


def test_the_section_has_the_planners_names_and_defaults():
    assert asdict(ViewsSettings()) == asdict(ClearanceParams())
    assert SkillParams.from_settings(load_settings()).views == ClearanceParams()
    assert "TEACHBOT_VIEWS_CLEARANCE" in known_environment()


def test_toml_and_environment_reach_the_planners_parameters(tmp_path: Path):
    f = tmp_path / "s.toml"
    f.write_text("[views]\nclearance = 0.07\nheadings_deg = [0, 20, -20]\n"
                 "stand_off_steps = [0.0, 0.02]\n", encoding="utf-8")
    s = load_settings(f, environ={"TEACHBOT_VIEWS_SLOW_SPEED": "0.05",
                                  "TEACHBOT_VIEWS_HAND_RADIUS": "0.07"})
    views = SkillParams.from_settings(s).views
    assert isinstance(views, ClearanceParams)
    assert (views.clearance, views.slow_speed, views.hand_radius) == (0.07, 0.05, 0.07)
    assert views.headings_deg == (0, 20, -20) and views.stand_off_steps == (0.0, 0.02)
    # the environment wins over the file, as for every section
    s = load_settings(f, environ={"TEACHBOT_VIEWS_CLEARANCE": "0.1"})
    assert SkillParams.from_settings(s).views.clearance == 0.1


def test_an_array_is_set_by_comma_separated_numbers_in_the_environment():
    s = load_settings(environ={"TEACHBOT_VIEWS_HEADINGS_DEG": "0, 30,-30"})
    assert s.views.headings_deg == (0.0, 30.0, -30.0)
    assert SkillParams.from_settings(s).views.headings_deg == (0.0, 30.0, -30.0)


@pytest.mark.parametrize(("text", "words"), [
    ("[views]\nclearance = 0.5\n", "metres 0..0.3"),
    ("[views]\nclearance = -0.01\n", "out of range"),
    ("[views]\nslow_speed = 0\n", "0 < x <= 1"),
    ("[views]\nheadings_deg = []\n", "non-empty array of degrees"),
    ("[views]\nheadings_deg = [0, 150]\n", "within +-120"),
    ("[views]\nheadings_deg = ['left']\n", "non-empty array of degrees"),
    ("[views]\nheadings_deg = 3\n", "an array is accepted"),
    ("[views]\nstand_off_steps = [0.5]\n", "within +-0.2"),
    ("[views]\nclearance = 'wide'\n", "wrong type"),
    ("[views]\nbogus = 1\n", "bogus"),
    ("views = 3\n", "must be a table [views]"),
])
def test_a_bad_value_in_the_file_is_refused_with_what_is_accepted(tmp_path: Path, text, words):
    f = tmp_path / "s.toml"
    f.write_text(text, encoding="utf-8")
    with pytest.raises(ValueError, match="views") as caught:
        load_settings(f)
    assert words in str(caught.value)


@pytest.mark.parametrize(("env", "words"), [
    ({"TEACHBOT_VIEWS_CLEARANCE": "x"}, "is not a number"),
    ({"TEACHBOT_VIEWS_CLEARANCE": "0.9"}, "out of range"),
    ({"TEACHBOT_VIEWS_HEADINGS_DEG": "0,,15"}, "separated by commas"),
    ({"TEACHBOT_VIEWS_HEADINGS_DEG": ""}, "non-empty"),
    ({"TEACHBOT_VIEWS_HEADINGS_DEG": "nan"}, "non-empty array of degrees"),
    ({"TEACHBOT_VIEWS_BOGUS": "1"}, "unknown environment variable"),
])
def test_a_bad_environment_value_is_refused_with_what_is_accepted(env, words):
    with pytest.raises(ValueError, match="TEACHBOT_VIEWS_") as caught:
        load_settings(environ=env)
    assert words in str(caught.value)
