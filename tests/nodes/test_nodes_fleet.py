"""The robot as real node processes on Zenoh (explicit loopback endpoints, scouting off):
the same replies and memory as one process, and kill -9 of each node survived."""

from __future__ import annotations

import json
import re
import time
from pathlib import Path

import pytest
from node_support import wait_for_fleet

from teachbot.agent.controller import Controller
from teachbot.knowledge.store import KnowledgeStore
from teachbot.nodes import NODE_NAMES
from teachbot.nodes.base import NodeOptions
from teachbot.nodes.bus import Bus
from teachbot.nodes.client import RemoteController
from teachbot.nodes.launch import Fleet

pytestmark = pytest.mark.timeout(240)
EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "dialogues"
_TIME = re.compile(r"^\d{4}-\d\d-\d\dT")


def _script(name: str) -> list[str]:
    lines = (EXAMPLES / name).read_text(encoding="utf-8").splitlines()
    return [s.strip() for s in lines if s.strip() and not s.startswith("#")]


def _memory(db_url: str) -> object:
    """The memory's export without its clock times (two runs differ only in those)."""
    with KnowledgeStore(db_url) as store:
        data = json.loads(store.export_json())

    def strip(value):
        if isinstance(value, dict):
            return {k: strip(v) for k, v in value.items()
                    if not (isinstance(v, str) and _TIME.match(v))
                    and k not in ("exported_at", "created_at")}
        if isinstance(value, list):
            return [strip(v) for v in value]
        return value

    return strip(data)


def _fleet(settings, db_url: str) -> tuple[Fleet, RemoteController]:
    fleet = Fleet(settings, NodeOptions(db_url=db_url, scene="demo", mute=True))
    fleet.start_all()
    try:
        wait_for_fleet(settings)
        return fleet, RemoteController(settings, wait_s=60)
    except Exception:
        fleet.stop()
        raise


def test_nodes_give_the_replies_and_memory_of_one_process(tmp_path, node_settings):
    lines = _script("teach_en.txt") + _script("teach_ar.txt")
    single_db = f"sqlite:///{tmp_path / 'single.db'}"
    with Controller.open(single_db, scene="demo") as controller:
        single = [controller.respond(line).to_dict() for line in lines]
    nodes_db = f"sqlite:///{tmp_path / 'nodes.db'}"
    fleet, client = _fleet(node_settings, nodes_db)
    try:
        remote = [client.respond(line).to_dict() for line in lines]
    finally:
        client.close()
        codes = fleet.stop()
    assert [t["reply"] for t in remote] == [t["reply"] for t in single]
    assert remote == single  # intents, states, learned, referents, actions too
    assert {t["language"] for t in remote} == {"en", "ar"}
    assert _memory(nodes_db) == _memory(single_db)
    assert set(codes) == set(NODE_NAMES) and all(c == 0 for c in codes.values()), codes


# the turn that needs each node, and what a healthy reply looks like
PROBES = {
    "camera": ("what do you see?", "three objects"),
    "perception": ("what do you see?", "three objects"),
    "knowledge": ("what is an apple?", "apple"),
    "learning": ("what is this red circle?", "ball"),
    "motion": ("find the red ball", "I would point at it"),
    "speech": ("what do you see?", "three objects"),
}
SILENT_NAME = {"camera": "camera", "perception": "vision", "knowledge": "memory",
               "learning": "appearance memory", "motion": "arm"}


def _wait_alive(bus: Bus, name: str) -> None:
    assert not bus.wait_for([name], timeout=30), f"{name} did not come back"


def test_kill_each_node_and_the_conversation_goes_on(tmp_path, node_settings):
    db_url = f"sqlite:///{tmp_path / 'kill.db'}"
    fleet, client = _fleet(node_settings, db_url)
    bus = Bus(node_settings)
    try:
        for line in ("what is this red circle?", "it is a ball"):
            client.respond(line)
        assert client.respond("what is this red circle?").reply.count("ball")
        assert "I would point at it" in client.respond("find the red ball").reply
        for name in [n for n in NODE_NAMES if n != "dialogue"]:
            fleet.kill(name)
            time.sleep(node_settings.stale_s + 0.3)  # the last frame goes stale
            line, healthy = PROBES[name]
            turn = client.respond(line)
            if name == "speech":  # speaking is fire and forget: the dialogue is unaffected
                assert healthy in turn.reply
            else:
                assert f"my {SILENT_NAME[name]} is not answering" in turn.reply, (name, turn.data)
                assert turn.data["silent"] and turn.data["learned"] == []
            fleet.start(name)
            _wait_alive(bus, name)
            time.sleep(node_settings.stale_s)  # a fresh frame, the others reconnect
            turn = client.respond(line)
            assert healthy in turn.reply, (name, turn.data)
            assert not turn.data["silent"]
        # the dialogue itself: the client says so, then a restarted one remembers the ball
        fleet.kill("dialogue")
        assert "my mind is not answering" in client.respond("what is this red circle?").reply
        fleet.start("dialogue")
        _wait_alive(bus, "dialogue")
        assert "ball" in client.respond("what is this red circle?").reply
        assert all(fleet.procs[n].poll() is None for n in NODE_NAMES)
    finally:
        bus.close()
        client.close()
        fleet.stop()
    with KnowledgeStore(db_url) as store:
        assert [o.type for o in store.objects(type="ball")] == ["ball"]


def test_user_password_keeps_strangers_out(node_settings):
    import dataclasses
    import threading

    from teachbot.nodes.bus import NodeUnavailable

    locked = dataclasses.replace(node_settings, user="robot", password="s3cret")
    node = Bus(locked, "speech")
    stop = threading.Event()
    threading.Thread(target=node.serve, args=({"echo": lambda x: x}, stop), daemon=True).start()
    friend = Bus(locked)
    stranger = Bus(dataclasses.replace(locked, password="guess"))
    try:
        assert not friend.wait_for(["speech"], timeout=10)
        assert friend.call("speech", "echo", 41) == 41
        with pytest.raises(NodeUnavailable):
            stranger.call("speech", "echo", 41, timeout=1.0)
    finally:
        stop.set()
        for bus in (stranger, friend, node):
            bus.close()


def test_teachbot_up_shows_health_serves_and_stops_cleanly(tmp_path, node_settings):
    import signal
    import subprocess
    import sys

    from teachbot.nodes.launch import settings_env

    # --for is only a backstop: Ctrl-C (SIGINT) stops it once a turn was answered, so a
    # loaded machine's slow start-up cannot end the run before the client got its turn
    proc = subprocess.Popen(
        [sys.executable, "-m", "teachbot.interfaces.cli", "up", "--scene", "demo", "--mute",
         "--db", f"sqlite:///{tmp_path / 'up.db'}", "--for", "150", "--health-every", "1"],
        env=settings_env(node_settings), stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
        text=True)
    try:
        wait_for_fleet(node_settings)
        with RemoteController(node_settings, wait_s=120) as client:
            assert "three objects" in client.respond("what do you see?").reply
        time.sleep(2.5)  # a health line with every node up
        proc.send_signal(signal.SIGINT)
        out, _ = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:  # SIGTERM: up stops its nodes (a SIGKILL would orphan them)
            proc.terminate()
            try:
                proc.wait(timeout=40)
            except subprocess.TimeoutExpired:
                proc.kill()
    assert proc.returncode == 0, out
    assert any(all(f"{n}:up" in line for n in NODE_NAMES) for line in out.splitlines()), out
    assert "teachbot up: stopped " + " ".join(f"{n}=0" for n in reversed(NODE_NAMES)) in out


def test_a_slow_node_cannot_stall_its_caller(node_settings):
    import threading

    from teachbot.nodes.bus import NodeUnavailable

    node = Bus(node_settings, "motion")
    stop = threading.Event()
    threading.Thread(target=node.serve, args=({"slow": lambda: time.sleep(1.5) or "late",
                                                "fast": lambda: "ok"}, stop),
                     daemon=True).start()
    caller = Bus(node_settings)
    try:
        assert not caller.wait_for(["motion"], timeout=10)
        start = time.monotonic()
        with pytest.raises(NodeUnavailable, match="motion"):
            caller.call("motion", "slow", timeout=0.4)
        assert time.monotonic() - start < 1.2  # the caller's timeout, not the node's pace
        time.sleep(1.3)  # the node finishes the slow request, then serves the next
        assert caller.call("motion", "fast") == "ok"
    finally:
        stop.set()
        caller.close()
        node.close()


def test_a_stop_reaches_a_node_busy_with_a_skill(node_settings):
    """The urgent channel answers while the one-at-a-time queue runs a long request,
    and the motion node's actions run under the token it cancels."""
    import threading
    import types

    from teachbot.agent.cancel import CancelToken, active
    from teachbot.nodes.sim import SimBody

    body = types.SimpleNamespace(token=CancelToken(), _lock=threading.Lock(), _turn=None,
                                 _stopped_turn=None, _stop_reason="stop")

    def skill() -> str:  # stands in for a skill: polls its active token each tick
        for _ in range(100):
            token = active()
            if token is not None and token.is_set():
                return f"cancelled: {token.reason}"
            time.sleep(0.05)
        return "finished"

    node = Bus(node_settings, "motion")
    stop = threading.Event()
    threading.Thread(target=node.serve, args=({"skill": SimBody.cancellable(body, skill)}, stop),
                     daemon=True).start()
    node.serve_urgent({"cancel": lambda reason, turn=None: SimBody.cancel(body, reason, turn)})
    caller = Bus(node_settings)
    try:
        assert not caller.wait_for(["motion"], timeout=10)
        result: list[str] = []
        running = threading.Thread(target=lambda: result.append(
            caller.call("motion", "skill", _turn=3, timeout=10)))
        start = time.monotonic()
        running.start()
        time.sleep(0.5)
        assert caller.call("motion", "cancel", "web stop", turn=3, urgent=True) is True
        running.join(timeout=10)
        assert result == ["cancelled: web stop"]
        assert time.monotonic() - start < 2.5  # not the 5 s the skill would take
        # a stop that came before its turn's skill started still stops it ...
        assert caller.call("motion", "skill", _turn=3, timeout=10) == "cancelled: web stop"
        caller.call("motion", "cancel", "early", turn=5, urgent=True)
        assert caller.call("motion", "skill", _turn=5, timeout=10) == "cancelled: early"
        # ... but not the next turn's
        start = time.monotonic()
        running = threading.Thread(target=lambda: result.append(
            caller.call("motion", "skill", _turn=4, timeout=10)))
        running.start()
        time.sleep(0.3)
        caller.call("motion", "cancel", "late", turn=3, urgent=True)
        running.join(timeout=10)
        assert result[-1] == "finished" and time.monotonic() - start > 4.0
    finally:
        stop.set()
        caller.close()
        node.close()
