"""``teachbot serve --nodes``: the web API over a running robot of real node processes
(demo scene): turns, state, views, direct motion and memory edits answered by the nodes."""

from __future__ import annotations

import json
import socket
import subprocess
import sys
import threading
import time

import cv2
import httpx
import numpy as np
import pytest
from node_support import wait_for_fleet

from teachbot.knowledge.store import KnowledgeStore
from teachbot.nodes.base import NodeOptions
from teachbot.nodes.client import RemoteController
from teachbot.nodes.launch import Fleet, settings_env

pytestmark = pytest.mark.timeout(180)
TOKEN = "node-token-0123456789abcdef"


def _serve(settings):
    import uvicorn

    from teachbot.interfaces.web.app import create_app
    from teachbot.interfaces.web.config import WebParams
    from teachbot.interfaces.web.node_access import NodeAccess

    def no_controller():
        raise AssertionError("serve --nodes must not open a robot of its own")

    app = create_app(no_controller, token=TOKEN, params=WebParams(watchdog_s=5.0, tick_s=0.05),
                     open_access=lambda: NodeAccess(RemoteController(settings, wait_s=60)))
    sock = socket.socket()
    sock.bind(("127.0.0.1", 0))
    server = uvicorn.Server(uvicorn.Config(app, log_level="warning", lifespan="on"))
    thread = threading.Thread(target=server.run, kwargs={"sockets": [sock]}, daemon=True)
    thread.start()
    deadline = time.monotonic() + 90
    while not server.started:
        assert time.monotonic() < deadline and thread.is_alive(), "the server did not start"
        time.sleep(0.05)
    return server, thread, f"http://127.0.0.1:{sock.getsockname()[1]}"


def test_serve_nodes_answers_the_web_api_from_the_nodes(tmp_path, node_settings):
    db = tmp_path / "nodes.db"
    fleet = Fleet(node_settings, NodeOptions(db_url=f"sqlite:///{db}", scene="demo", mute=True))
    fleet.start_all()
    server = None
    try:
        wait_for_fleet(node_settings)
        server, thread, url = _serve(node_settings)
        with httpx.Client(base_url=url, timeout=60,
                          headers={"authorization": f"Bearer {TOKEN}"}) as web:
            said = web.post("/api/say", json={"text": "what do you see?", "speak": False})
            assert said.status_code == 200, said.text
            assert "three objects" in said.json()["turn"]["reply"]
            for text in ("what is this red circle?", "ball", "yes"):
                web.post("/api/say", json={"text": text, "speak": False}).raise_for_status()
            # the head view: the imagined frame drawn from the perception node's objects,
            # the learned label from the learning node, the referent from the dialogue node
            view = web.get("/api/view/head").json()
            labels = {o["colour"]: o["label"] for o in view["objects"]}
            assert view["imagined"] and labels.get("red") == "ball", view
            png = web.get("/api/camera/head.png").content
            assert cv2.imdecode(np.frombuffer(png, np.uint8), cv2.IMREAD_COLOR).shape[2] == 3
            # direct motion of the imagined base
            moved = web.post("/api/base", json={"linear": 0.2, "seconds": 0.5}).json()
            assert moved["moving"] and moved["imagined"]
            time.sleep(1.0)
            state = web.get("/api/state").json()
            assert not state["moving"] and state["base_pose"][0] > 0.0, state
            # memory: the knowledge node's, edited through the dialogue node
            memory = web.get("/api/memory").json()
            assert [o["type"] for o in memory["objects"]] == ["ball"]
            forgot = web.delete(f"/api/memory/objects/{memory['objects'][0]['id']}")
            assert forgot.status_code == 200 and forgot.json()["objects"] == []
            missing = web.delete("/api/memory/objects/999")
            assert missing.status_code == 404 and "999" in missing.json()["error"]
            teach = web.get("/api/teach")
            assert teach.status_code == 400 and "--nodes" in teach.json()["error"]
        # chat --nodes --export: the knowledge node's memory, never a local default one
        exported = tmp_path / "export.json"
        env = settings_env(node_settings)
        out = subprocess.run([sys.executable, "-m", "teachbot.interfaces.cli", "chat", "--nodes",
                              "--export", str(exported)], env=env, capture_output=True,
                             text=True, timeout=120, check=False)
        assert out.returncode == 0 and "knowledge node" in out.stderr, out.stderr
        refused = subprocess.run([sys.executable, "-m", "teachbot.interfaces.cli", "chat",
                                  "--nodes", "--import", str(exported)], env=env,
                                 capture_output=True, text=True, timeout=120, check=False)
        assert refused.returncode == 2 and "--import and --salvage" in refused.stderr
    finally:
        if server is not None:
            server.should_exit = True
            thread.join(timeout=20)
        codes = fleet.stop()
    assert all(c == 0 for c in codes.values()), codes
    with KnowledgeStore(f"sqlite:///{db}") as store:
        local = json.loads(store.export_json())
    remote = json.loads(exported.read_text(encoding="utf-8"))
    assert {k: v for k, v in remote.items() if k != "exported_at"} == \
        {k: v for k, v in local.items() if k != "exported_at"}
