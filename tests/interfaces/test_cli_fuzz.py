"""The command line under arbitrary input (hypothesis): settings files,
``TEACHBOT_*`` variables, argument lists, WAV and memory files.

The property for every command: it ends within a bounded time with a stated
exit code (0 done, 1 the task failed, 2 bad input, 74 a file problem; argparse's
2 for a malformed command line), a failure says something on stderr, there is
never a traceback (the CLI's last-resort "internal error", exit 70, counts as
one), and the memory is unchanged unless the command said it changed it.
"""

from __future__ import annotations

import io
import json
import math
import os
import re
import struct
from contextlib import redirect_stderr, redirect_stdout

import pytest
from fuzz_support import assert_stated, bounded, fuzz
from hypothesis import given
from hypothesis import strategies as st

from teachbot.config import Settings, known_environment, load_settings
from teachbot.interfaces.cli import main
from teachbot.knowledge.store import KnowledgeStore

LIMIT_S = 20
FUZZ = fuzz(40)


def cli(argv: list[str], monkeypatch, env: dict[str, str] | None = None, stdin: str = ""):
    """Run ``teachbot argv`` in-process; (exit code, stdout, stderr)."""
    with monkeypatch.context() as m:
        for key in [k for k in os.environ if k.startswith("TEACHBOT_")]:
            m.delenv(key)
        for key, value in (env or {}).items():
            m.setenv(key, value)
        m.setattr("sys.stdin", io.StringIO(stdin))
        out, err = io.StringIO(), io.StringIO()
        with redirect_stdout(out), redirect_stderr(err), bounded(LIMIT_S):
            try:
                code = main(argv)
            except SystemExit as exc:  # argparse: usage and "error: ..." on stderr
                code = exc.code if isinstance(exc.code, int) else 2
    return code, out.getvalue(), err.getvalue()


# --------------------------------------------------------------------------- values

texts = st.text(st.characters(blacklist_categories=("Cs",)), max_size=12)
numbers = st.one_of(st.integers(-10**6, 10**6), st.floats(allow_nan=True, allow_infinity=True))
scalars = st.one_of(texts, numbers, st.booleans())
tokens = st.one_of(texts, numbers.map(str),
                   st.sampled_from(["inf", "-inf", "nan", "0", "-1", "1e308", "", " ", "-",
                                    "--", "sqlite://", ":memory:", "notaurl"]))


def toml_value(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return "nan" if math.isnan(value) else ("inf" if value > 0 else "-inf") \
            if math.isinf(value) else repr(value)
    if isinstance(value, int):
        return str(value)
    if isinstance(value, list):
        return "[" + ", ".join(toml_value(v) for v in value) + "]"
    return json.dumps(value)  # a JSON string is a TOML basic string


_DEFAULTS = Settings()
_SECTIONS = {f: sorted(vars(getattr(_DEFAULTS, f))) for f in vars(_DEFAULTS)
             if hasattr(getattr(_DEFAULTS, f), "__dataclass_fields__")}
section_names = st.one_of(st.sampled_from(sorted(_SECTIONS)),
                          st.from_regex(r"[a-z]{1,6}", fullmatch=True))
toml_docs = st.dictionaries(
    section_names,
    st.one_of(
        scalars,
        st.dictionaries(
            st.one_of(st.sampled_from(sorted({k for v in _SECTIONS.values() for k in v})),
                      st.from_regex(r"[a-z_]{1,8}", fullmatch=True)),
            st.one_of(scalars, st.lists(scalars, max_size=3)),
            max_size=4,
        ),
    ),
    max_size=3,
)


def toml_text(doc: dict) -> str:
    top = [f"{k} = {toml_value(v)}" for k, v in doc.items() if not isinstance(v, dict)]
    tables = [f"[{k}]\n" + "\n".join(f"{kk} = {toml_value(vv)}" for kk, vv in v.items())
              for k, v in doc.items() if isinstance(v, dict)]
    return "\n".join(top + tables) + "\n"


def assert_typed(loaded: Settings) -> None:
    for name in vars(_DEFAULTS):
        default, value = getattr(_DEFAULTS, name), getattr(loaded, name)
        if name in _SECTIONS:
            for key in _SECTIONS[name]:
                assert type(getattr(value, key)) is type(getattr(default, key)), (name, key)
        else:
            assert type(value) is type(default), name


# --------------------------------------------------------------------------- settings


@FUZZ
@given(doc=toml_docs)
def test_any_settings_file_is_taken_typed_or_refused_clearly(doc, tmp_path_factory):
    path = tmp_path_factory.mktemp("toml") / "s.toml"
    path.write_text(toml_text(doc), encoding="utf-8")
    try:
        loaded = load_settings(path)
    except ValueError as exc:
        assert str(exc) and "\n" not in str(exc).strip().split("\n")[0]
        return
    assert_typed(loaded)


_KNOWN_ENV = known_environment()
env_names = st.one_of(st.sampled_from(_KNOWN_ENV),
                      st.from_regex(r"TEACHBOT_[A-Z_]{1,12}", fullmatch=True))


@FUZZ
@given(env=st.dictionaries(env_names, tokens.filter(lambda s: "\0" not in s), max_size=3))
def test_any_environment_is_taken_typed_or_refused_clearly(env):
    try:
        loaded = load_settings(environ=env)
    except ValueError as exc:
        message = str(exc)
        assert message
        named = [k for k in env if k in message]
        assert named, (env, message)  # the variable at fault is named
        return
    assert_typed(loaded)


# --------------------------------------------------------------------------- a memory


@pytest.fixture(scope="module")
def memory(tmp_path_factory):
    folder = tmp_path_factory.mktemp("memory")
    url = f"sqlite:///{folder}/m.db"
    store = KnowledgeStore(url)
    store.add_word("glorp", "en", "ball")
    store.add_concept("gizmo", parents=["toy"], words=[("gizmo", "en")])
    store.record_object("ball", colour="red", place="kitchen")
    store.close()
    return url


def snapshot(url: str) -> str:
    with KnowledgeStore(url) as store:
        data = store.export_data()
    data.pop("exported_at", None)
    return json.dumps(data, sort_keys=True)


chat_options = st.lists(
    st.one_of(
        st.sampled_from(["--json", "--lang", "en", "ar", "--speaker", "--timeout", "--replace",
                         "--export", "--import", "--script", "--machine"]),
        tokens,
    ),
    max_size=5,
)


@fuzz(20)
@given(extra=chat_options, lines=st.lists(texts, max_size=3),
       env=st.dictionaries(env_names, tokens.filter(lambda s: "\0" not in s), max_size=1))
def test_chat_any_arguments_and_script(extra, lines, env, memory, tmp_path_factory, monkeypatch):
    folder = tmp_path_factory.mktemp("chat")
    script = folder / "script.txt"
    script.write_text("\n".join(lines), encoding="utf-8")
    before = snapshot(memory)
    # a bad path, an existing file and a fresh one for options that take files
    extra = [str(script) if t == "FILE" else t for t in extra]
    argv = ["chat", "--db", memory, "--script", str(script), *extra]
    if "--export" in extra or "--import" in extra:
        argv = ["chat", "--db", memory, *extra]
    argv = [a for a in argv if a not in ("--voice", "--listen", "--scene", "--speak-to")]
    code, out, err = cli(argv, monkeypatch, env=env, stdin="\n".join(lines))
    assert_stated(code, err, argv)
    changed = snapshot(memory) != before
    if changed:  # only when a turn reported what it learned, or an import said it was done
        said = out + err
        assert re.search(r'"learned": \[[^\]]', said) or "import" in said.lower(), \
            (argv, out, err)


@fuzz(20)
@given(content=st.one_of(
    st.binary(max_size=300),
    st.builds(lambda d: json.dumps(d), st.dictionaries(texts, st.one_of(scalars, st.lists(scalars)),
                                                       max_size=4)),
), replace=st.booleans())
def test_chat_import_of_any_file_is_taken_or_refused_whole(content, replace, memory,
                                                           tmp_path_factory, monkeypatch):
    path = tmp_path_factory.mktemp("import") / "in.json"
    path.write_bytes(content if isinstance(content, bytes) else content.encode())
    before = snapshot(memory)
    argv = ["chat", "--db", memory, "--import", str(path), *(["--replace"] if replace else [])]
    code, _, err = cli(argv, monkeypatch)
    assert_stated(code, err, argv)
    if code != 0:
        assert snapshot(memory) == before, (argv, err)


# --------------------------------------------------------------------------- speech


def _riff(channels: int, rate: int, bits: int, payload: bytes, cut: int | None) -> bytes:
    fmt = struct.pack("<HHIIHH", 1, channels, rate, (rate * 2) & 0xFFFFFFFF, 2, bits)
    body = b"WAVE" + b"fmt " + struct.pack("<I", 16) + fmt + b"data" + \
        struct.pack("<I", len(payload)) + payload
    data = b"RIFF" + struct.pack("<I", len(body)) + body
    return data[:cut] if cut is not None else data


wavs = st.one_of(
    st.binary(max_size=200),
    st.builds(_riff, st.integers(0, 65535), st.integers(0, 2**32 - 1),
              st.sampled_from([0, 8, 16, 24, 32]), st.binary(max_size=64),
              st.one_of(st.none(), st.integers(0, 60))),
)


@fuzz(30)
@given(data=wavs, json_out=st.booleans())
def test_listen_any_file(data, json_out, tmp_path_factory, monkeypatch):
    path = tmp_path_factory.mktemp("wav") / "x.wav"
    path.write_bytes(data)
    argv = ["listen", str(path), *(["--json"] if json_out else [])]
    code, _, err = cli(argv, monkeypatch)
    assert_stated(code, err, argv)


@FUZZ
@given(text=texts, opts=st.lists(st.one_of(st.sampled_from(["--lang", "--voice", "--rate",
                                                             "--out", "en", "ar"]), tokens),
                                 max_size=4),
       where=st.sampled_from(["missing/x.wav", "x.wav", "", "."]))
def test_say_any_arguments(text, opts, where, tmp_path_factory, monkeypatch):
    folder = tmp_path_factory.mktemp("say")
    argv = ["say", *opts, "--out", str(folder / where), "--", text]
    code, out, err = cli(argv, monkeypatch)
    assert_stated(code, err, argv)
    if code == 0:
        assert "wrote" in out and (folder / where).is_file()


# --------------------------------------------------------------------------- sim


@FUZZ
@given(fps=st.one_of(st.sampled_from(["inf", "nan", "-inf", "0", "-3", "1e9", "31"]),
                     st.floats(max_value=0).map(str)),
       opts=st.lists(st.one_of(st.sampled_from(["--seed", "--layout", "front", "--objects",
                                                "--json", "--task", "--seconds", "--push",
                                                "--mono"]), tokens), max_size=4),
       out_is_file=st.booleans())
def test_sim_refuses_bad_outputs_before_the_run(fps, opts, out_is_file, tmp_path_factory,
                                                monkeypatch):
    """With an fps it cannot write, any sim command ends at once, before simulating."""
    folder = tmp_path_factory.mktemp("sim")
    out = folder / "f"
    if out_is_file:
        out.write_text("keep")
    argv = ["sim", *opts, "--fps", fps, "--out", str(out)]
    code, stdout, err = cli(argv, monkeypatch)
    assert_stated(code, err, argv)
    assert code == 2 and "video" not in stdout
    assert not re.search(r"\[\s*\d+\.\d\d s\]", err)  # no phase of a run was printed
    if out_is_file:
        assert out.read_text() == "keep"
    else:
        assert not out.exists()
