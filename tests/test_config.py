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
