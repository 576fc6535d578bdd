"""Bad input at the command line: one clear line, a non-zero exit, never a traceback.

Each case runs the real CLI in-process (``teachbot.interfaces.cli.main``);
the message must say what was wrong and what is accepted.
"""

from __future__ import annotations

import io
import struct
import wave
from pathlib import Path

import pytest

from teachbot.interfaces.cli import main, mask_secrets


def run(argv, capsys, monkeypatch, stdin: str = "", env: dict | None = None):
    for key, value in (env or {}).items():
        monkeypatch.setenv(key, value)
    monkeypatch.setattr("sys.stdin", io.StringIO(stdin))
    code = main(argv)
    out, err = capsys.readouterr()
    return code, out, err


def assert_clear(code, err, *needles):
    assert code != 0
    assert "Traceback" not in err
    lines = [line for line in err.strip().splitlines() if not line.startswith("\t")]
    assert len(lines) >= 1 and lines[-1].startswith("teachbot"), err
    for needle in needles:
        assert needle in err, (needle, err)


@pytest.mark.parametrize("url", ["notaurl", ":memory:", "sqlite:"])
def test_chat_with_a_url_that_is_not_one(url, capsys, monkeypatch):
    code, _, err = run(["chat", "--db", url, "--script", "-"], capsys, monkeypatch, "hello\n")
    assert_clear(code, err, "not a database URL", "sqlite:///")


def test_chat_db_in_an_uncreatable_folder(tmp_path, capsys, monkeypatch):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    code, _, err = run(["chat", "--db", f"sqlite:///{blocker}/sub/m.db", "--script", "-"],
                       capsys, monkeypatch, "hello\n")
    assert_clear(code, err, "cannot create its folder")


def test_a_password_in_a_database_url_is_masked(capsys, monkeypatch):
    url = "postgresql+psycopg://robot:s3cret-pw@127.0.0.1:1/db"
    code, _, err = run(["chat", "--db", url, "--script", "-"], capsys, monkeypatch, "hi\n")
    assert_clear(code, err, "***")
    assert "s3cret-pw" not in err


def test_mask_secrets_leaves_urls_without_a_password_alone():
    assert mask_secrets("sqlite:////tmp/a.db") == "sqlite:////tmp/a.db"
    assert mask_secrets("x postgresql://u:p@h/d y") == "x postgresql://u:***@h/d y"
    assert mask_secrets("postgresql://u@h/d") == "postgresql://u@h/d"


def test_say_into_a_missing_folder(tmp_path, capsys, monkeypatch):
    code, _, err = run(["say", "hello", "--out", str(tmp_path / "no" / "x.wav")],
                       capsys, monkeypatch)
    assert_clear(code, err, "does not exist")
    assert not (tmp_path / "no").exists()


def _wav(path: Path, *, channels: int = 1, rate: int = 16000, frames: int = 1600) -> Path:
    with wave.open(str(path), "wb") as w:
        w.setnchannels(1)
        w.setsampwidth(2)
        w.setframerate(16000)
        w.writeframes(b"\0\0" * frames)
    data = bytearray(path.read_bytes())
    # patch the fmt chunk's channel count and rate (offsets 22 and 24 of a canonical WAV)
    data[22:24] = struct.pack("<H", channels)
    data[24:28] = struct.pack("<I", rate)
    path.write_bytes(bytes(data))
    return path


@pytest.mark.parametrize(
    ("make", "needle"),
    [
        (lambda p: p.write_bytes(_wav(p).read_bytes()[:30]), "cut short"),
        (lambda p: _wav(p, channels=0), "0 channels"),
        (lambda p: _wav(p, rate=0), "sample rate 0 Hz"),
        (lambda p: p.write_bytes(b""), "not a RIFF/WAVE"),
    ],
    ids=["30-bytes", "0-channels", "rate-0", "empty"],
)
def test_listen_on_a_broken_wav(make, needle, tmp_path, capsys, monkeypatch):
    path = tmp_path / "x.wav"
    make(path)
    code, _, err = run(["listen", str(path)], capsys, monkeypatch)
    assert_clear(code, err, needle)


@pytest.mark.parametrize(
    ("toml", "needles"),
    [
        ('[vision]\nmin_area_fraction = "lots"\n', ("min_area_fraction", "a number is accepted")),
        ("vision = 3\n", ("must be a table [vision]", "median_ksize")),
        ("[vision]\nmedian_ksize = 4\n", ("median_ksize = 4", "odd integer")),
        ("[vision]\nshiny = 1\n", ("unknown setting", "known:", "median_ksize")),
        ("[nosuch]\nx = 1\n", ("unknown settings section [nosuch]", "known:", "vision")),
        ("[sim]\ngl_backend = 'nosuch'\n", ("'nosuch' is not known", "osmesa")),
        ("= broken", ("not valid TOML",)),
    ],
    ids=["wrong-type", "section-not-table", "even-ksize", "unknown-key", "unknown-section",
         "gl-backend", "not-toml"],
)
def test_bad_settings_files(toml, needles, tmp_path, capsys, monkeypatch):
    path = tmp_path / "s.toml"
    path.write_text(toml)
    code, _, err = run(["--config", str(path), "chat", "--db", "sqlite://", "--script", "-"],
                       capsys, monkeypatch, "hello\n")
    assert code == 2
    assert_clear(code, err, *needles)


@pytest.mark.parametrize(
    ("env", "needles"),
    [
        ({"TEACHBOT_SIM_GL_BACKEND": "nosuch"}, ("TEACHBOT_SIM_GL_BACKEND", "osmesa")),
        ({"TEACHBOT_VISOIN_MEDIAN_KSIZE": "5"}, ("unknown environment variable", "known:",
                                                 "TEACHBOT_VISION_MEDIAN_KSIZE")),
        ({"TEACHBOT_SIM_WIDTH": "wide"}, ("TEACHBOT_SIM_WIDTH", "an integer is accepted")),
        ({"TEACHBOT_GRIP_VERIFY_KIND": "perhaps"}, ("not a truth value",)),
    ],
    ids=["gl-backend", "unknown-variable", "not-an-int", "not-a-bool"],
)
def test_bad_environment(env, needles, capsys, monkeypatch):
    code, _, err = run(["sim", "--fps", "5"], capsys, monkeypatch, env=env)
    assert code == 2
    assert_clear(code, err, *needles)


@pytest.mark.parametrize("fps", ["inf", "nan", "0", "-1", "1e9"])
def test_sim_refuses_an_fps_it_cannot_write(fps, tmp_path, capsys, monkeypatch):
    code, out, err = run(["sim", "--fps", fps, "--out", str(tmp_path / "v")], capsys, monkeypatch)
    assert_clear(code, err, "--fps", "accepted")
    assert "video" not in out and not (tmp_path / "v").exists()


def test_sim_out_that_is_a_file_is_refused_before_the_run(tmp_path, capsys, monkeypatch):
    target = tmp_path / "f"
    target.write_text("keep")
    code, out, err = run(["sim", "--out", str(target)], capsys, monkeypatch)
    assert_clear(code, err, "is a file", "a folder")
    assert out == "" and "[" not in err  # no phase was run
    assert target.read_text() == "keep"


def test_the_default_memory_is_the_users_data_folder_and_is_named(tmp_path, capsys, monkeypatch):
    monkeypatch.delenv("TEACHBOT_KNOWLEDGE_DB_URL", raising=False)
    monkeypatch.chdir(tmp_path)  # not where the memory goes
    code, _, err = run(["chat", "--script", "-"], capsys, monkeypatch, "this is a ball\n",
                       env={"XDG_DATA_HOME": str(tmp_path / "xdg")})
    memory = tmp_path / "xdg" / "teachbot" / "teachbot.db"
    assert code == 0 and memory.is_file()
    assert f"using the memory in {memory} (default" in err
    assert not (tmp_path / "var").exists()
    code, _, err = run(["chat", "--db", "sqlite://", "--script", "-"], capsys, monkeypatch, "hi\n")
    assert "using a throw-away memory (lost at exit) (--db)" in err
