"""The remote API over a real server: token, conversation, cameras, motion and watchdog,
memory, teacher's panel, limits; httpx and a WebSocket client."""

from __future__ import annotations

import json
import secrets
import threading
import time

import cv2
import httpx
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from websockets.exceptions import ConnectionClosed, InvalidStatus
from websockets.sync.client import connect

from teachbot.interfaces.cli import main
from teachbot.interfaces.remote import RemoteError, RemoteRobot
from teachbot.interfaces.web.guard import TokenBuckets


def client(served, **headers) -> httpx.Client:
    base = {"Authorization": f"Bearer {served.token}",
            "X-Teachbot-Client": secrets.token_hex(4)}
    return httpx.Client(base_url=served.url, headers={**base, **headers}, timeout=30)


def ws_url(served, query: str = "") -> str:
    return "ws" + served.url[4:] + "/api/events" + query


def test_every_route_needs_the_token(served):
    with httpx.Client(base_url=served.url, timeout=10) as anon:
        for path in ("/", "/api/state", "/docs", "/openapi.json", "/api/camera/head.png",
                     "/static/app.js"):
            response = anon.get(path)
            assert response.status_code == 401, path
            assert "token" in response.json()["error"]
        assert anon.get("/api/state", headers={"Authorization": "Bearer wrong"}).status_code == 401
        # ?token= is for the first page load only, not for the API
        assert anon.get(f"/api/state?token={served.token}").status_code == 401
        page = anon.get(f"/?token={served.token}", follow_redirects=False)
        assert page.status_code == 303 and page.headers["location"] == "/"
        cookie = page.headers["set-cookie"].lower()
        assert "httponly" in cookie and "samesite=strict" in cookie
        assert anon.get("/api/state").status_code == 200  # the cookie now
    with pytest.raises(InvalidStatus) as refused:
        connect(ws_url(served)).close()
    assert refused.value.response.status_code == 401


def test_a_new_link_wins_over_a_stale_cookie(served):
    """A restarted server has a new token: its printed link must work although the
    browser still sends the old server's cookie (same host, another token)."""
    stale = {"teachbot_token": "the-previous-servers-token-0000"}
    with httpx.Client(base_url=served.url, timeout=10, cookies=stale) as browser:
        assert browser.get("/api/state").status_code == 401
        page = browser.get(f"/?token={served.token}", follow_redirects=False)
        assert page.status_code == 303 and served.token in page.headers["set-cookie"]
    fresh = {"teachbot_token": served.token}
    with httpx.Client(base_url=served.url, timeout=10, cookies=fresh) as browser:
        # an old link with a fresh cookie still opens the page; a wrong link alone does not
        assert browser.get("/?token=old-link-token-000000000", follow_redirects=False
                           ).status_code in (200, 303)
    with httpx.Client(base_url=served.url, timeout=10) as anon:
        assert anon.get("/?token=old-link-token-000000000").status_code == 401


def test_openapi_documents_the_api(served):
    with client(served) as c:
        paths = c.get("/openapi.json").json()["paths"]
    for path in ("/api/say", "/api/base", "/api/arm", "/api/grip", "/api/release", "/api/stop",
                 "/api/camera/{camera}.png", "/api/memory", "/api/teach"):
        assert path in paths


def test_a_conversation_in_english_and_arabic(served):
    with client(served) as c:
        turn = c.post("/api/say", json={"text": "what is this?", "id": "q1"}).json()
        assert turn["id"] == "q1"
        assert turn["turn"]["utterance"] == "what is this?"
        assert turn["turn"]["reply"].endswith("?")
        assert turn["turn"]["referent"] is not None
        audio = c.get(turn["turn"]["audio_url"])
        assert audio.status_code == 200 and audio.content[:4] == b"RIFF"
        taught = c.post("/api/say", json={"text": "a ball", "speak": False}).json()["turn"]
        assert "ball" in taught["reply"] and taught["learned"]
        arabic = c.post("/api/say", json={"text": "ما هذا؟", "speak": False}).json()["turn"]
        assert arabic["language"] == "ar"
        assert any("\u0600" <= ch <= "\u06ff" for ch in arabic["reply"])
        memory = c.get("/api/memory").json()
        assert any(o["type"] == "ball" for o in memory["objects"])
        c.post("/api/say", json={"text": "no", "speak": False})  # leave the question


def test_camera_snapshot_and_view(served):
    with client(served) as c:
        png = c.get("/api/camera/head.png")
        assert png.headers["content-type"] == "image/png"
        image = cv2.imdecode(np.frombuffer(png.content, np.uint8), cv2.IMREAD_COLOR)
        assert image.shape == (240, 320, 3)
        view = c.get("/api/view/head").json()
        assert len(view["objects"]) == 3
        assert {o["colour"] for o in view["objects"]} == {"red", "blue", "yellow"}
        assert c.get("/api/camera/leg.png").status_code == 422


def test_base_moves_and_stop_stops_it(served):
    with client(served) as c:
        before = c.get("/api/state").json()["base_pose"]
        assert c.post("/api/base", json={"angular": 1.0, "seconds": 5}).json()["moving"]
        for _ in range(4):
            time.sleep(0.1)
            c.post("/api/heartbeat")
        stopped = c.post("/api/stop").json()
        assert not stopped["moving"] and stopped["last_action"]["name"] == "stop"
        assert stopped["base_pose"][2] > before[2] + 0.05
        time.sleep(0.3)
        assert c.get("/api/state").json()["base_pose"] == stopped["base_pose"]


def test_watchdog_stops_a_silent_client(served):
    with client(served) as c, connect(ws_url(served, "?events=moved"),
                                      additional_headers={"Authorization":
                                                          f"Bearer {served.token}"}) as ws:
        assert json.loads(ws.recv(timeout=5))["type"] == "hello"
        assert c.post("/api/base", json={"linear": 0.1, "seconds": 20}).json()["moving"]
        started = time.monotonic()
        cause = None
        while time.monotonic() - started < 5 and cause != "watchdog":
            cause = json.loads(ws.recv(timeout=5))["data"].get("cause")
        assert cause == "watchdog"
        assert 0.5 < time.monotonic() - started < 3
        assert not c.get("/api/state").json()["moving"]


def test_arm_grip_release(served):
    with client(served) as c:
        state = c.post("/api/arm", json={"joints": {"shoulder": 0.4}}).json()
        assert state["joints"]["shoulder"] == pytest.approx(0.4)
        bad = c.post("/api/arm", json={"joints": {"knee": 1.0}})
        assert bad.status_code == 400 and "knee" in bad.json()["error"]
        assert c.post("/api/grip").json()["gripper_opening"] == 0.0
        assert c.post("/api/release").json()["gripper_opening"] == 1.0
        c.post("/api/arm", json={"joints": {"shoulder": 0.0}})


def test_memory_rename_and_forget(served):
    with client(served) as c:
        c.post("/api/say", json={"text": "this is a cup", "speak": False})
        c.post("/api/say", json={"text": "yes", "speak": False})
        objects = c.get("/api/memory").json()["objects"]
        assert objects, "teaching should remember an object"
        first = objects[0]["id"]
        renamed = c.post(f"/api/memory/objects/{first}/rename", json={"name": "mug"}).json()
        assert any(o["type"] == "mug" for o in renamed["objects"])
        mug = next(o["id"] for o in renamed["objects"] if o["type"] == "mug")
        left = c.delete(f"/api/memory/objects/{mug}").json()["objects"]
        assert mug not in {o["id"] for o in left}
        missing = c.delete("/api/memory/objects/99999")
        assert missing.status_code == 404 and "99999" in missing.json()["error"]


def test_learned_words_can_be_renamed_and_forgotten(served):
    with client(served) as c:
        c.post("/api/say", json={"text": "the blue one is a zorb", "speak": False})
        c.post("/api/say", json={"text": "yes", "speak": False})
        words = c.get("/api/memory").json()["words"]
        assert {"word": "zorb", "language": "en", "concept": "zorb"} in words
        with RemoteRobot(served.url, served.token) as robot:  # the Python client
            renamed = robot.rename_word("zorb", "zorbo", "en")
        assert any(w["word"] == "zorbo" for w in renamed["words"])
        heard = c.post("/api/say", json={"text": "point at the zorbo", "speak": False}).json()
        assert heard["turn"]["unknown_words"] == []
        with RemoteRobot(served.url, served.token) as robot:  # the Python client
            left = robot.forget_word("zorbo", "en")["words"]
        assert not any(w["word"].startswith("zorb") for w in left)
        missing = c.delete("/api/memory/words/en/zorbo")
        assert missing.status_code == 404 and "zorbo" in missing.json()["error"]
        seed = c.delete("/api/memory/words/en/ball")
        assert seed.status_code == 404  # a built-in word is not a learned one
        assert c.delete("/api/memory/words/fr/zorb").status_code == 422


@settings(max_examples=30, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(word=st.text(min_size=1, max_size=60).filter(lambda w: "/" not in w and w.strip(".")),
       name=st.one_of(st.text(max_size=50), st.integers(), st.none(), st.lists(st.text())))
def test_no_word_edit_crashes_the_server(fuzz_client, word, name):
    from urllib.parse import quote

    c = fuzz_client
    path = f"/api/memory/words/ar/{quote(word, safe='')}"
    for response in (c.post(path + "/rename", json={"name": name}), c.delete(path)):
        assert response.status_code in (400, 404, 422), response.text
        assert "error" in response.json()


def test_guidance_changes_the_q_table(served):
    with client(served) as c:
        before = c.get("/api/teach").json()
        assert c.post("/api/teach", json={"word": "left"}).json()["awaiting_judgement"]
        after = c.post("/api/teach", json={"word": "good"}).json()
        assert after["updates"] == before["updates"] + 1
        assert np.abs(np.array(after["q"]) - np.array(before["q"])).sum() > 0
        assert c.post("/api/teach", json={"word": "good"}).status_code == 400  # nothing to judge
        assert c.post("/api/teach", json={"word": "يمين"}).json()["action"] == "right"


def test_limits_give_clear_errors_and_the_server_keeps_serving(served):
    with client(served) as c:
        big = c.post("/api/say", content=b'{"text": "' + b"a" * 2_100_000 + b'"}',
                     headers={"content-type": "application/json"})
        assert big.status_code == 413 and "bytes" in big.json()["error"]
        long = c.post("/api/say", json={"text": "a" * 600})
        assert long.status_code == 400 and "500 characters" in long.json()["error"]
        extra = c.post("/api/base", json={"linear": 0.1, "shell": "rm -rf /"})
        assert extra.status_code == 422 and "shell" in extra.json()["error"]
        fast = c.post("/api/base", json={"linear": 9.0})
        assert fast.status_code == 400 and "linear" in fast.json()["error"]
        text = c.post("/api/look", content=b"#!/bin/sh\necho hi", headers={"content-type":
                                                                          "image/png"})
        assert text.status_code == 400 and "PNG or JPEG" in text.json()["error"]
        _ok, png = cv2.imencode(".png", np.full((60, 80, 3), (0, 0, 255), np.uint8))
        look = c.post("/api/look", content=png.tobytes())
        assert look.status_code == 200 and look.json()["width"] == 80
        notwav = c.post("/api/listen", content=b"OggS" + b"\0" * 100)
        assert notwav.status_code == 400 and "WAV" in notwav.json()["error"]
        assert c.get("/static/..%2Fapp.py").status_code == 404
        assert c.get("/api/state").status_code == 200


def test_websocket_limits_and_messages(served):
    headers = {"Authorization": f"Bearer {served.token}"}
    with connect(ws_url(served), additional_headers=headers) as ws:
        assert json.loads(ws.recv(timeout=5))["type"] == "hello"
        ws.send("not json")
        assert json.loads(ws.recv(timeout=5))["type"] == "error"
        ws.send(json.dumps({"type": "ping"}))
        assert json.loads(ws.recv(timeout=5)) == {"type": "pong"}
        ws.send("x" * 20_000)
        with pytest.raises(ConnectionClosed) as closed:
            for _ in range(20):
                ws.recv(timeout=5)
        assert closed.value.rcvd.code == 1009
    with pytest.raises(InvalidStatus) as refused:  # cross-site WebSocket hijacking
        connect(ws_url(served), additional_headers={**headers, "Origin": "http://evil.example"})
    assert refused.value.response.status_code == 403
    with client(served) as c:
        assert c.get("/api/state").status_code == 200


def test_events_are_published_for_a_turn(served):
    robot = RemoteRobot(served.url, served.token)
    seen: list[dict] = []

    def listen():
        for event in robot.events(["heard", "said"]):
            seen.append(event)
            if event["event"] == "said":
                return

    thread = threading.Thread(target=listen, daemon=True)
    thread.start()
    time.sleep(0.5)
    turn = robot.say("what colour is the square?")
    thread.join(timeout=10)
    assert [e["event"] for e in seen] == ["heard", "said"]
    assert seen[0]["data"]["text"] == "what colour is the square?"
    assert seen[1]["data"]["reply"] == turn["reply"]
    with pytest.raises(RemoteError) as refused:
        RemoteRobot(served.url, "wrong-token-0000000000").state()
    assert refused.value.status == 401
    robot.close()


def test_token_bucket():
    buckets = TokenBuckets(rate=2.0, burst=3.0)
    assert [buckets.take("a", now=0.0) for _ in range(3)] == [0.0, 0.0, 0.0]
    assert buckets.take("a", now=0.0) == pytest.approx(0.5)
    assert buckets.take("b", now=0.0) == 0.0  # per client
    assert buckets.take("a", now=1.0) == 0.0  # refilled


def test_rate_limit_answers_429(served):
    from concurrent.futures import ThreadPoolExecutor

    with client(served) as c, ThreadPoolExecutor(8) as pool:
        responses = list(pool.map(lambda _: c.post("/api/heartbeat"), range(120)))
    limited = [r for r in responses if r.status_code == 429]
    assert limited and "retry" in limited[0].json()["error"]
    assert int(limited[0].headers["retry-after"]) >= 1
    with client(served) as c:
        assert c.get("/api/state").status_code == 200  # another client is not limited


def test_remote_command_says_and_reads_state(served, capsys):
    assert main(["remote", "--url", served.url, "--token", served.token,
                 "where is the triangle?"]) == 0
    out = capsys.readouterr().out.strip()
    assert out and "Traceback" not in out
    assert main(["remote", "--url", served.url, "--token", "bad-token-00000000", "--state"]) == 1
    assert "401" in capsys.readouterr().err


_json = st.recursive(st.none() | st.booleans() | st.floats(allow_nan=True) | st.text(max_size=30)
                     | st.integers(), lambda inner: st.lists(inner, max_size=4)
                     | st.dictionaries(st.text(max_size=8), inner, max_size=4), max_leaves=12)


@pytest.fixture(scope="module")
def fuzz_client(served):
    with client(served) as c:
        yield c


@pytest.fixture(scope="module")
def fuzz_ws(served):
    with connect(ws_url(served, "?events=said"),
                 additional_headers={"Authorization": f"Bearer {served.token}"}) as ws:
        assert json.loads(ws.recv(timeout=5))["type"] == "hello"
        yield ws


@settings(max_examples=40, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(path=st.sampled_from(["/api/say", "/api/base", "/api/arm", "/api/teach",
                             "/api/memory/objects/1/rename"]),
       body=st.dictionaries(st.sampled_from(["text", "linear", "angular", "seconds", "joints",
                                             "word", "name", "speak", "id"]), _json, max_size=4))
def test_no_api_message_crashes_the_server(fuzz_client, path, body):
    c = fuzz_client
    response = c.post(path, content=json.dumps(body, allow_nan=True),
                      headers={"content-type": "application/json"})
    assert response.status_code in (200, 400, 404, 422), response.text
    assert "error" in response.json() or response.status_code == 200
    if path == "/api/base" and response.status_code == 200:
        assert c.post("/api/stop").status_code == 200


def test_listen_decodes_spoken_english(served):
    from teachbot.interfaces.web.app import speak_wav

    wav = speak_wav("where is the triangle", "en")
    assert wav is not None and wav[:4] == b"RIFF"
    with client(served) as c:
        heard = c.post("/api/listen", content=wav, headers={"content-type": "audio/wav"}).json()
    assert heard["heard"] == "where is the triangle"
    assert heard["turn"]["utterance"] == "where is the triangle"
    assert heard["turn"]["reply"]


def test_urgent_calls_jump_the_robot_queue():
    import asyncio

    from teachbot.interfaces.web.app import Busy, Worker

    order: list[str] = []

    def job(name: str, seconds: float = 0.0) -> str:
        time.sleep(seconds)
        order.append(name)
        return name

    async def scenario() -> list:
        worker = Worker(max_pending=5)
        try:
            first = asyncio.ensure_future(worker.run(job, "running", 0.3))
            await asyncio.sleep(0.05)
            turns = [asyncio.ensure_future(worker.run(job, f"turn{i}")) for i in range(4)]
            await asyncio.sleep(0)
            with pytest.raises(Busy):
                await worker.run(job, "one too many")
            stop = await worker.run(job, "stop", urgent=True)
            assert stop == "stop"
            with pytest.raises(ZeroDivisionError):
                await worker.run(lambda: 1 / 0)
            return [await first, *[await t for t in turns]]
        finally:
            worker.close()

    results = asyncio.run(scenario())
    assert order[:2] == ["running", "stop"]  # the stop waited only for the call running
    assert results == ["running", "turn0", "turn1", "turn2", "turn3"]


def test_cors_stays_closed(served):
    with client(served, Origin="http://evil.example") as c:
        preflight = c.options("/api/say", headers={"Access-Control-Request-Method": "POST"})
        assert "access-control-allow-origin" not in preflight.headers
        assert "access-control-allow-origin" not in c.get("/api/state").headers


def test_serve_refuses_bad_options_with_a_message(capsys):
    assert main(["serve", "--scene", "no-such-image.png"]) == 2
    assert "--scene must be" in capsys.readouterr().err
    assert main(["serve", "--port", "70000"]) == 2
    assert "--port" in capsys.readouterr().err
    assert main(["serve", "--watchdog", "0"]) == 2
    assert "watchdog_s" in capsys.readouterr().err


@settings(max_examples=30, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(message=st.one_of(
    st.text(max_size=200),
    st.dictionaries(st.sampled_from(["type", "text", "id", "speak"]), _json, max_size=4)
    .map(json.dumps),
    st.builds(lambda t, x: json.dumps({"type": t, "text": x}),
              st.sampled_from(["say", "ping", "stop", "move", ""]), _json)))
def test_no_websocket_message_crashes_the_server(fuzz_ws, message):
    ws = fuzz_ws
    ws.send(message)
    while True:  # skip events; the answer to this message is the next non-event
        answer = json.loads(ws.recv(timeout=10))
        if answer["type"] != "event":
            break
    assert answer["type"] in ("pong", "reply", "state", "error"), answer
    if answer["type"] == "error":
        assert answer["error"]
