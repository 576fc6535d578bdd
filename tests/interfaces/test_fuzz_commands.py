"""The rest of the command line under arbitrary input (hypothesis): ``shapes
train``, ``evaluate`` (every area), ``serve`` and ``hardware check``.

The property is the one of ``test_cli_fuzz.py``: within a bounded time a
stated exit code (0 done, 1 the task failed, 2 bad input, 74 a file problem),
a message on failure, never a traceback or the CLI's "internal error" (70).
Long runs are out of reach of a test, so the drawn arguments keep the work
small (no or few scenes, tiny synthetic sets); everything else is arbitrary.
``serve`` either refuses its arguments clearly or starts and prints its URL.
"""

from __future__ import annotations

import io
import os
import subprocess
import sys
import time
from contextlib import redirect_stderr, redirect_stdout
from pathlib import Path

from fuzz_support import STATED, assert_stated, bounded, fuzz
from hypothesis import given
from hypothesis import strategies as st

from teachbot.interfaces.cli import main

LIMIT_S = 30


def cli(argv: list[str], env: dict[str, str] | None = None) -> tuple[int, str]:
    """Run ``teachbot argv`` in-process; (exit code, stderr)."""
    saved = {k: v for k, v in os.environ.items() if k.startswith("TEACHBOT_")}
    for key in saved:
        del os.environ[key]
    os.environ.update(env or {})
    out, err = io.StringIO(), io.StringIO()
    try:
        with redirect_stdout(out), redirect_stderr(err), bounded(LIMIT_S):
            try:
                code = main(argv)
            except SystemExit as exc:  # argparse: usage and "error: ..." on stderr
                code = exc.code if isinstance(exc.code, int) else 2
    finally:
        for key in [k for k in os.environ if k.startswith("TEACHBOT_")]:
            del os.environ[key]
        os.environ.update(saved)
    return code, err.getvalue()


words = st.text(st.characters(blacklist_categories=("Cs",), blacklist_characters="\0"),
                max_size=12)
numbers = st.one_of(words, st.integers(-10**12, 10**12).map(str),
                    st.sampled_from(["nan", "inf", "-inf", "1e309", "0", "-1", "0.5", ""]))


def not_a_positive_count(text: str) -> bool:
    try:
        return int(text) <= 0
    except ValueError:
        return True


counts = numbers.filter(not_a_positive_count)  # no scene, seed or image is run


def junk_folder(root: Path, kind: str, payload: bytes, label_text: str) -> Path:
    """A data folder of the given kind: missing, a file, empty, or with junk files."""
    path = root / "data"
    if kind == "missing":
        return path / "nowhere"
    if kind == "file":
        path.write_bytes(payload)
        return path
    path.mkdir()
    if kind == "junk":
        (path / "labels.csv").write_text(label_text, encoding="utf-8")
        (path / "a.png").write_bytes(payload)
        (path / "utterances_en.tsv").write_text(label_text, encoding="utf-8")
        (path / "script.txt").write_text(label_text, encoding="utf-8")
        sub = path / "fruit-detection-voc"
        sub.mkdir()
        (sub / "x.xml").write_bytes(payload)
    return path


folders = st.tuples(st.sampled_from(["missing", "file", "empty", "junk"]),
                    st.binary(max_size=300), words)
DATA_AREAS = {
    "detection": ["--limit", "--max-side", "--min-area"],
    "edges": ["--images"],
    "lighting": ["--limit"],
    "objects": ["--objects", "--train", "--unseen", "--seed"],
    "shapes": ["--synthetic", "--part"],
    "language": ["--repeats", "--set", "--lang"],
}


@fuzz(30)
@given(area=st.sampled_from(sorted(DATA_AREAS)), folder=folders, data=st.data())
def test_evaluate_on_any_data_folder_ends_stated(area, folder, data, tmp_path_factory):
    path = junk_folder(tmp_path_factory.mktemp("eval"), *folder)
    argv = ["evaluate", area, "--data", str(path)]
    for option in DATA_AREAS[area]:
        if data.draw(st.booleans()):
            argv += [option, data.draw(numbers)]
    if area == "shapes":
        argv += ["--quiet"]
    code, err = cli(argv)
    assert_stated(code, err, argv)


SIM_AREAS = {
    "grasp": ("--scenes", ["--first", "--min-pixels", "--objects", "--spacing"]),
    "perception": ("--seeds", ["--first"]),
    "recognition": ("--seeds", ["--first"]),
    "skills": ("--scenes", ["--first", "--max-angle", "--seconds", "--speed"]),
}


@fuzz(20)
@given(area=st.sampled_from(sorted(SIM_AREAS)), count=counts, data=st.data())
def test_simulated_evaluations_refuse_or_run_nothing_clearly(area, count, data):
    how_many, others = SIM_AREAS[area]
    argv = ["evaluate", area, how_many, count]
    if area == "skills":
        argv += ["--tracks", "0", "--skill", data.draw(st.sampled_from(["point", "track",
                                                                        "both"]))]
    for option in others:
        if data.draw(st.booleans()):
            argv += [option, data.draw(numbers)]
    code, err = cli(argv)
    assert_stated(code, err, argv)


@fuzz(15)
@given(voice=words.map(lambda w: "zz" + w), rate=numbers,
       which=st.sampled_from(["dev", "heldout", "grammar", "grammar-heldout", "klingon"]))
def test_evaluate_speech_with_any_voice_or_rate_ends_stated(voice, rate, which):
    argv = ["evaluate", "speech", "--voice", voice, "--rate", rate, "--set", which]
    code, err = cli(argv)
    assert_stated(code, err, argv)


CLASSIFIERS = ["contour", "zernike_contour", "drawn_contour", "neuro_zernike", "hough", "klingon"]


@fuzz(15)
@given(only=st.lists(st.sampled_from(CLASSIFIERS), max_size=3), folder=folders,
       out=st.sampled_from(["new", "nested", "folder", "file-in-file", "readonly"]),
       synthetic=st.sampled_from(["0", "3", "-2", "x", "nan"]), merge=st.booleans(),
       drawings=st.sampled_from(["0", "2", "-1", "many"]))
def test_shapes_train_with_any_arguments_ends_stated(only, folder, out, synthetic, merge,
                                                     drawings, tmp_path_factory):
    root = tmp_path_factory.mktemp("shapes")
    target = {"new": root / "m.npz", "nested": root / "a" / "b" / "m.npz", "folder": root,
              "file-in-file": root / "f.txt" / "m.npz", "readonly": root / "ro" / "m.npz"}[out]
    (root / "f.txt").write_text("x", encoding="utf-8")
    (root / "ro").mkdir()
    os.chmod(root / "ro", 0o555)
    argv = ["shapes", "train", "--out", str(target), "--synthetic", synthetic,
            "--drawings", drawings, "--quiet"]
    if folder[0] != "missing" or not only:
        argv += ["--data", str(junk_folder(root, *folder))]
    if only:
        argv += ["--only", *only]
    if merge:
        argv += ["--merge"]
    try:
        code, err = cli(argv)
    finally:
        os.chmod(root / "ro", 0o755)
    assert_stated(code, err, argv)
    if out == "readonly" and os.geteuid() != 0:
        assert code != 0


@fuzz(20)
@given(camera=st.one_of(words, st.sampled_from(["none", "99", "-1", "/dev/null",
                                                "rtsp://127.0.0.1:9/x"])),
       arm=st.one_of(words, st.sampled_from(["/dev/null", "/dev/ttyNOPE", "COM3", ""])),
       base=st.one_of(words, st.sampled_from(["/dev/null", "/dev/ttyNOPE", ""])),
       env=st.dictionaries(st.sampled_from(["TEACHBOT_ARM_BAUD", "TEACHBOT_BASE_BAUD",
                                            "TEACHBOT_CAMERA_WIDTH", "TEACHBOT_ARM_PORT"]),
                           numbers, max_size=2),
       as_json=st.booleans())
def test_hardware_check_with_any_ports_ends_stated(camera, arm, base, env, as_json):
    argv = ["hardware", "check", "--camera", camera, "--arm-port", arm, "--base-port", base]
    if as_json:
        argv.append("--json")
    code, err = cli(argv, env={k: v for k, v in env.items() if "\0" not in v})
    assert_stated(code, err, argv)


def run_serve(argv: list[str], seconds: float = 40.0) -> tuple[int | None, str, str]:
    """Start ``teachbot serve argv``; (exit code or None if it started, stdout, stderr)."""
    env = {k: v for k, v in os.environ.items() if not k.startswith("TEACHBOT_")}
    proc = subprocess.Popen([sys.executable, "-m", "teachbot.interfaces.cli", "serve", *argv],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env)
    deadline = time.monotonic() + seconds
    out = ""
    try:
        os.set_blocking(proc.stdout.fileno(), False)
        while time.monotonic() < deadline:
            out += (proc.stdout.read() or b"").decode(errors="replace")
            if "token=" in out:  # it serves: the URL to open was printed
                return None, out, ""
            if proc.poll() is not None:
                out += (proc.stdout.read() or b"").decode(errors="replace")
                return proc.returncode, out, proc.stderr.read().decode(errors="replace")
            time.sleep(0.1)
        raise AssertionError(f"serve {argv} neither started nor refused in {seconds} s")
    finally:
        if proc.poll() is None:
            proc.terminate()
            proc.wait(10)


@fuzz(8)
@given(port=st.one_of(numbers, st.just("0")),
       host=st.sampled_from(["127.0.0.1", "localhost", "999.1.1.1", "no such host"]),
       scene=st.sampled_from(["none", "demo", "klingon", "/nonexistent.png", ""]),
       db=st.sampled_from(["", "notaurl", "sqlite:", ":memory:", "sqlite:////nonexistent/x.db"]),
       watchdog=st.sampled_from(["1", "0", "-1", "nan", "inf", "soon"]))
def test_serve_with_any_arguments_starts_or_refuses_clearly(port, host, scene, db, watchdog,
                                                            tmp_path_factory):
    argv = ["--port", port, "--host", host, "--scene", scene, "--watchdog", watchdog,
            "--no-speech", "--db",
            db or f"sqlite:///{tmp_path_factory.mktemp('serve') / 'm.db'}"]
    code, out, err = run_serve(argv)
    if code is None:
        assert host in ("127.0.0.1", "localhost"), (argv, out)
        return
    assert code in STATED, (code, argv, err)
    assert "Traceback" not in err and "internal error" not in err, (argv, err)
    if code != 0:
        assert err.strip(), (argv, "failed without a word")


@fuzz(15)
@given(url=st.one_of(words, st.sampled_from(["http://127.0.0.1:9", "https://127.0.0.1:9/x",
                                             "ftp://robot", "http://", "127.0.0.1:8765"])),
       token=st.one_of(st.just(""), words), text=words,
       extra=st.sampled_from([[], ["--state"], ["--stop"], ["--snapshot", "head"],
                              ["--snapshot", "arm", "--out", "/nonexistent/x.png"],
                              ["--timeout", "0"], ["--timeout", "-1"], ["--timeout", "nan"]]))
def test_remote_with_any_url_or_token_ends_stated(url, token, text, extra):
    argv = ["remote", "--url", url, *(["--token", token] if token else []), *extra, "--", text]
    code, err = cli(argv)
    assert_stated(code, err, argv)
    if code == 1:
        assert "teachbot remote:" in err


@fuzz(15)
@given(teacher=st.sampled_from(["none", "simulated", "prompt", "klingon"]),
       episodes=st.one_of(counts, st.sampled_from(["1", "2"])),
       options=st.lists(st.tuples(st.sampled_from(["--alpha", "--threshold", "--budget",
                                                   "--probability", "--max-steps",
                                                   "--test-episodes", "--seed"]), numbers),
                        max_size=3),
       out=st.sampled_from([None, "table.json", "table.npz", "table.txt", "missing/t.json"]),
       load=st.sampled_from([None, "junk", "missing"]))
def test_train_tracking_with_any_arguments_ends_stated(teacher, episodes, options, out, load,
                                                       tmp_path_factory):
    root = tmp_path_factory.mktemp("tracking")
    argv = ["train-tracking", "--teacher", teacher, "--episodes", episodes]
    for option, value in options:
        if option in ("--max-steps", "--test-episodes"):
            value = value if not_a_positive_count(value) else "5"  # keep runs short
        argv += [option, value]
    if out:
        argv += ["--out", str(root / out)]
    if load == "junk":
        (root / "junk.json").write_text("{not json", encoding="utf-8")
        argv += ["--load", str(root / "junk.json")]
    elif load == "missing":
        argv += ["--load", str(root / "nowhere.npz")]
    code, err = cli(argv)
    assert_stated(code, err, argv)


@fuzz(10)
@given(only=words.filter(lambda w: w.strip() not in
                         ("knowledge", "camera", "perception", "learning", "motion", "speech",
                          "dialogue")),
       port=numbers, seconds=numbers)
def test_up_with_an_unknown_node_refuses_clearly(only, port, seconds):
    argv = ["up", "--only", only, "--base-port", port, "--for", seconds]
    code, err = cli(argv)
    assert code == 2 and err.strip() and "Traceback" not in err, (argv, err)


@fuzz(10)
@given(seeds=st.text(st.characters(blacklist_categories=("Cs", "Nd"), blacklist_characters="\0"),
                     max_size=8),
       out=st.sampled_from(["file", "readonly", "fine"]))
def test_demo_with_unreadable_seeds_or_outputs_refuses_before_the_story(seeds, out,
                                                                        tmp_path_factory):
    root = tmp_path_factory.mktemp("demo")
    (root / "f").write_text("x", encoding="utf-8")
    (root / "ro").mkdir()
    os.chmod(root / "ro", 0o555)
    target = {"file": root / "f", "readonly": root / "ro" / "report", "fine": root / "d"}[out]
    argv = ["demo", "--seeds", seeds, "--out", str(target), "--quick", "--no-speech"]
    try:
        code, err = cli(argv)
    finally:
        os.chmod(root / "ro", 0o755)
    assert code == 2 and err.strip() and "Traceback" not in err, (argv, err)
