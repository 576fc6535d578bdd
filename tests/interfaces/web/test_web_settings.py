"""The [web] section of the one Settings: TOML and TEACHBOT_WEB_* checked like
the other sections, and `teachbot serve` options winning over them."""

from __future__ import annotations

import argparse

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from teachbot.config import Settings, load_settings
from teachbot.interfaces.commands import serve

TOKEN = "abcdefghijklmnop-_0123"


def test_web_section_from_toml_and_environment(tmp_path):
    path = tmp_path / "robot.toml"
    path.write_text('[web]\nport = 9000\nwatchdog_s = 2\nrate_per_s = 5\n', encoding="utf-8")
    got = load_settings(path, environ={"TEACHBOT_WEB_TOKEN": TOKEN,
                                       "TEACHBOT_WEB_MAX_BODY_BYTES": "1000"})
    web = got.web
    assert (web.port, web.watchdog_s, web.rate_per_s, web.token, web.max_body_bytes) == (
        9000, 2.0, 5.0, TOKEN, 1000)
    assert web.host == "127.0.0.1" and web.max_text_chars == 500  # defaults kept


@pytest.mark.parametrize("toml, message", [
    ("port = 70000", "out of range; a port 0..65535"),
    ("port = '80'", "wrong type; an integer"),
    ("watchdog_s = 0", "out of range; seconds 0 < x <= 60"),
    ("rate_per_s = -1", "out of range"),
    ("max_ws_message_bytes = 0", "out of range; bytes 1..16777216"),
    ("token = 'short'", "16-200 URL-safe characters"),
    ("token = 'has spaces in it, sixteen+'", "URL-safe"),
    ("host = ''", "not an address"),
    ("hots = '0.0.0.0'", "unknown setting"),
])
def test_bad_web_settings_say_what_is_accepted(tmp_path, toml, message):
    path = tmp_path / "robot.toml"
    path.write_text(f"[web]\n{toml}\n", encoding="utf-8")
    with pytest.raises(ValueError, match=message):
        load_settings(path)


def test_a_bad_token_is_not_echoed():
    with pytest.raises(ValueError) as info:
        load_settings(environ={"TEACHBOT_WEB_TOKEN": "secret?secret?secret"})
    assert "secret" not in str(info.value) and "TEACHBOT_WEB_TOKEN" in str(info.value)


@settings(max_examples=60, deadline=None)
@given(st.text(max_size=30))
def test_any_environment_value_is_taken_or_refused_plainly(raw):
    for key in ("TEACHBOT_WEB_PORT", "TEACHBOT_WEB_WATCHDOG_S", "TEACHBOT_WEB_TOKEN"):
        try:
            load_settings(environ={key: raw})
        except ValueError as exc:
            assert key in str(exc)


def _args(**over) -> argparse.Namespace:
    parser = argparse.ArgumentParser()
    serve.register(parser.add_subparsers())
    argv = ["serve"]
    for key, value in over.items():
        argv += [f"--{key}", str(value)]
    return parser.parse_args(argv)


def test_serve_options_win_over_settings():
    from dataclasses import replace

    base = Settings()
    cfg = replace(base, web=replace(base.web, port=9001, host="0.0.0.0", watchdog_s=3.0,
                                    token=TOKEN, rate_per_s=7.0))
    chosen = serve.web_choices(_args(), cfg)
    assert (chosen.host, chosen.port, chosen.token, chosen.params.watchdog_s,
            chosen.params.rate_per_s) == ("0.0.0.0", 9001, TOKEN, 3.0, 7.0)
    chosen = serve.web_choices(_args(port=9002, host="127.0.0.1", watchdog=0.5), cfg)
    assert (chosen.host, chosen.port, chosen.params.watchdog_s) == ("127.0.0.1", 9002, 0.5)
    fresh = serve.web_choices(_args(), base)
    assert len(fresh.token) >= 16 and fresh.token != serve.web_choices(_args(), base).token
