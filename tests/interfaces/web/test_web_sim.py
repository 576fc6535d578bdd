"""The default scene: the server over the MuJoCo simulator (real camera frames and motion)."""

from __future__ import annotations

import json
import time

import cv2
import httpx
import numpy as np
from websockets.sync.client import connect


def test_sim_camera_motion_and_stop(sim_served):
    headers = {"Authorization": f"Bearer {sim_served.token}", "X-Teachbot-Client": "sim"}
    with httpx.Client(base_url=sim_served.url, headers=headers, timeout=60) as c:
        state = c.get("/api/state").json()
        assert state["imagined"] is False and state["sim_time"] is not None
        png = c.get("/api/camera/head.png").content
        frame = cv2.imdecode(np.frombuffer(png, np.uint8), cv2.IMREAD_COLOR)
        assert frame.std() > 10  # a rendered scene, not a blank
        view = c.get("/api/view/head").json()
        assert view["objects"] and all(o["kind"] for o in view["objects"])
        assert c.post("/api/base", json={"angular": 0.8, "seconds": 10}).json()["moving"]
        for _ in range(5):
            time.sleep(0.1)
            c.post("/api/heartbeat")
        stopped = c.post("/api/stop").json()
        assert not stopped["moving"]
        assert stopped["base_pose"][2] > state["base_pose"][2] + 0.02
        assert stopped["sim_time"] > state["sim_time"]
        turned = c.get("/api/camera/head.png").content
        assert turned != png  # the view turned with the base
        time.sleep(0.4)
        still = c.get("/api/state").json()
        assert still["sim_time"] == stopped["sim_time"]  # nothing steps after stop


def test_sim_guidance_runs_on_the_simulated_arm_camera(sim_served):
    headers = {"Authorization": f"Bearer {sim_served.token}"}
    with httpx.Client(base_url=sim_served.url, headers=headers, timeout=60) as c:
        before = c.get("/api/teach").json()
        assert before["env"] == "simulator arm camera"
        moved = c.post("/api/teach", json={"word": "left"}).json()
        assert moved["offset"] != before["offset"]  # the simulated object moved in the view
        judged = c.post("/api/teach", json={"word": "good"}).json()
        assert judged["q"] != before["q"]


def test_stop_ends_a_running_fetch(fresh_sim_served):
    import threading

    # a server of its own: the tests above turn the base, so what is in view
    # (and how far the fetch must go) would depend on how long they ran
    sim_served = fresh_sim_served
    headers = {"Authorization": f"Bearer {sim_served.token}", "X-Teachbot-Client": "stopper"}
    result: dict = {}
    with httpx.Client(base_url=sim_served.url, headers=headers, timeout=60) as c:
        seen = [o["colour"] for o in c.get("/api/view/head").json()["objects"]]
        colour = next(k for k in seen if seen.count(k) == 1)  # one object it can mean

        def fetch():
            result["turn"] = c.post("/api/say", json={"text": f"bring the {colour} one",
                                                      "speak": False}).json()["turn"]

        events = "ws" + sim_served.url[4:] + "/api/events?events=heard"
        with connect(events, additional_headers={"Authorization":
                                                 f"Bearer {sim_served.token}"}) as ws:
            assert json.loads(ws.recv(timeout=10))["type"] == "hello"
            thread = threading.Thread(target=fetch)
            thread.start()
            # the server has the command once it says it heard it: from then on a
            # stop stops it, whether it still waits or already runs
            heard = json.loads(ws.recv(timeout=30))
            assert heard["data"]["text"] == f"bring the {colour} one", heard
        time.sleep(0.2)
        assert thread.is_alive(), ("the fetch ended before the stop", result)
        pressed = time.monotonic()
        stopped = c.post("/api/stop").json()
        thread.join(timeout=30)
        answered = time.monotonic() - pressed
        after = c.get("/api/state").json()
        time.sleep(0.3)
        later = c.get("/api/state").json()
    assert not stopped["moving"]
    turn = result["turn"]
    assert turn.get("stopped") is True, (turn["reply"], turn.get("action"), answered)
    assert turn["action"]["cause"] == "cancelled" and not turn["action"]["ok"]
    assert turn["reply"].startswith("I stopped, as you asked")
    assert answered < 2.0  # the stop waits for one control tick, not the whole fetch
    # the robot stays where it stopped: it does not go home, and nothing moves after
    assert after["joints"] == later["joints"] and after["base_pose"] == later["base_pose"]
