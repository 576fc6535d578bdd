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


def test_the_default_memory_is_in_the_users_data_folder(tmp_path):
    from teachbot.config import default_db_path

    xdg = load_settings(environ={"XDG_DATA_HOME": str(tmp_path), "HOME": "/nowhere"})
    assert xdg.knowledge.db_url == f"sqlite:///{tmp_path}/teachbot/teachbot.db"
    home = load_settings(environ={"HOME": str(tmp_path), "XDG_DATA_HOME": "relative/ignored"})
    assert home.knowledge.db_url == f"sqlite:///{tmp_path}/.local/share/teachbot/teachbot.db"
    assert default_db_path({"HOME": "/h"}).is_absolute()


def test_settings_values_are_checked_for_type_and_range(tmp_path):
    import pytest

    path = tmp_path / "s.toml"
    for text, needle in [
        ('[vision]\nmin_area_fraction = "lots"\n', "a number is accepted"),
        ("[vision]\nmedian_ksize = 4\n", "odd integer"),
        ("[vision]\nmedian_ksize = true\n", "an integer is accepted"),
        ("[sim]\nwidth = 10\n", "16..4096"),
        ("[learning]\nunknown_threshold = nan\n", "not finite"),
        ("vision = 3\n", "must be a table"),
    ]:
        path.write_text(text)
        with pytest.raises(ValueError, match=needle):
            load_settings(path)
    path.write_text("[vision]\nmin_area_fraction = 0\nmedian_ksize = 5\n[nodes]\nanything = 1\n")
    settings = load_settings(path)
    assert settings.vision.median_ksize == 5
    assert isinstance(settings.vision.min_area_fraction, float)


def test_unknown_teachbot_variables_are_errors_like_unknown_toml_keys():
    import pytest

    with pytest.raises(ValueError, match="TEACHBOT_SIM_WIDTH"):
        load_settings(environ={"TEACHBOT_SIM_WIDHT": "3"})
    # variables other parts read are not settings and pass
    ok = load_settings(environ={"TEACHBOT_DEBUG": "1", "TEACHBOT_NODES_RATE": "2",
                                "TEACHBOT_SIM_WIDTH": "64"})
    assert ok.sim.width == 64


def test_hardware_sections_come_from_toml_and_environment(tmp_path):
    """[camera], [arm], [base]: the drivers' settings are sections of the one settings object."""
    from teachbot.config import load_settings

    path = tmp_path / "robot.toml"
    path.write_text('[camera]\ndevice = "clip.mp4"\nwidth = 320\n'
                    '[arm]\nport = "/dev/ttyUSB1"\nservo_ids = [7, 8, 9, 10, 11]\n',
                    encoding="utf-8")
    settings = load_settings(path, environ={"TEACHBOT_BASE_PORT": "/dev/ttyACM1"})
    assert settings.camera.device == "clip.mp4" and settings.camera.width == 320
    assert settings.arm.port == "/dev/ttyUSB1" and settings.arm.servo_ids == (7, 8, 9, 10, 11)
    assert settings.base.port == "/dev/ttyACM1"
    path.write_text('[arm]\nmax_speed = "fast"\n', encoding="utf-8")
    with pytest.raises(ValueError, match="max_speed"):
        load_settings(path, environ={})
