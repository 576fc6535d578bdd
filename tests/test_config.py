from pathlib import Path

import pytest

from teachbot.config import load_settings


def test_defaults():
    s = load_settings()
    assert s.vision.min_area_fraction > 0
    assert s.knowledge.db_url.startswith("sqlite:///")


def test_toml_and_env_override(tmp_path: Path):
    f = tmp_path / "s.toml"
    f.write_text('data_dir = "d"\n[vision]\nmedian_ksize = 5\n')
    s = load_settings(f, environ={"TEACHBOT_VISION_MORPH_KSIZE": "7", "TEACHBOT_DATA_DIR": "e"})
    assert s.vision.median_ksize == 5
    assert s.vision.morph_ksize == 7
    assert s.data_dir == "e"


def test_unknown_key_is_reported(tmp_path: Path):
    f = tmp_path / "s.toml"
    f.write_text("[vision]\nbogus = 1\n")
    with pytest.raises(ValueError, match="bogus"):
        load_settings(f)


def test_bad_toml(tmp_path: Path):
    f = tmp_path / "s.toml"
    f.write_text("[vision\n")
    with pytest.raises(ValueError, match="not valid TOML"):
        load_settings(f)


def test_skill_sections_from_toml_and_env(tmp_path: Path):
    f = tmp_path / "s.toml"
    f.write_text("[grip]\nlift = 0.2\n[track]\nseconds = 2.0\n[qlearning]\nalpha = 0.3\n")
    s = load_settings(f, environ={"TEACHBOT_SIM_WIDTH": "160", "TEACHBOT_SIM_SEED": "7",
                                  "TEACHBOT_GRIP_VERIFY_KIND": "false",
                                  "TEACHBOT_POINT_SUCCESS_ANGLE_DEG": "5"})
    assert (s.grip.lift, s.track.seconds, s.qlearning.alpha) == (0.2, 2.0, 0.3)
    assert (s.sim.width, s.sim.seed, s.grip.verify_kind) == (160, 7, False)
    assert s.point.success_angle_deg == 5.0
    with pytest.raises(ValueError, match="bogus"):
        f.write_text("[track]\nbogus = 1\n")
        load_settings(f)
