"""Forget and rename from the page (a real chromium): the memory changes, and
the conversation follows; the stop button ends a running fetch in the
simulator (ground truth: the robot's own joints and base pose, sampled at every
control tick)."""

from __future__ import annotations

import sys
import threading
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
from playwright.sync_api import expect, sync_playwright

sys.path.insert(0, str(Path(__file__).parent))
from browser import launch

TOKEN = "memory-test-token-0123456789"


@dataclass
class Served:
    url: str
    token: str
    server: object


@pytest.fixture(scope="module")
def context(tmp_path_factory):
    with sync_playwright() as p:
        ctx = launch(p, tmp_path_factory.mktemp("chromium-memory"))
        yield ctx
        ctx.close()


def _open(context, served: Served):
    page = context.new_page()
    page.goto(f"{served.url}/?token={served.token}")
    expect(page.locator("#phase")).not_to_have_text("-", timeout=15_000)
    return page


def _say(page, text: str) -> None:
    before = page.locator("#log li.robot").count()
    page.fill("#say-text", text)
    page.click("#say-send")
    expect(page.locator("#log li.robot")).to_have_count(before + 1, timeout=60_000)


def _memory(page) -> dict:
    return page.evaluate("fetch('/api/memory').then(r => r.json())")


def _turn(page, text: str) -> dict:
    return page.evaluate("""(text) => fetch('/api/say', {method: 'POST',
        headers: {'Content-Type': 'application/json'},
        body: JSON.stringify({text, speak: false})}).then(r => r.json())""", text)["turn"]


def test_forget_and_rename_from_the_page_change_the_memory(context, served_alone):
    page = _open(context, served_alone)
    _say(page, "the red one is a glorp")
    _say(page, "yes")
    word = page.locator("#mem-words li[data-word=glorp]")
    expect(word).to_have_count(1, timeout=10_000)
    obj = page.locator("#mem-objects li", has_text="glorp")
    expect(obj).to_have_count(1)
    oid = int(obj.get_attribute("data-id"))

    page.once("dialog", lambda dialog: dialog.accept("blorb"))
    obj.locator("button.rename").click()
    expect(page.locator("#mem-objects li", has_text="blorb")).to_have_count(1, timeout=10_000)
    objects = {o["id"]: o["type"] for o in _memory(page)["objects"]}
    assert objects[oid] == "blorb"
    assert "blorb" in _turn(page, "point at the blorb")["reply"]  # the robot knows the name

    page.once("dialog", lambda dialog: dialog.accept("glorpy"))
    word.locator("button.rename").click()
    expect(page.locator("#mem-words li[data-word=glorpy]")).to_have_count(1, timeout=10_000)
    page.locator("#mem-words li[data-word=glorpy] button.forget").click()
    expect(page.locator("#mem-words li[data-word=glorpy]")).to_have_count(0, timeout=10_000)
    words = [w["word"] for w in _memory(page)["words"]]
    assert "glorp" not in words and "glorpy" not in words
    assert "glorpy" in _turn(page, "point at the glorpy")["unknown_words"]

    page.locator(f"#mem-objects li[data-id='{oid}'] button.forget").click()
    expect(page.locator(f"#mem-objects li[data-id='{oid}']")).to_have_count(0, timeout=10_000)
    assert oid not in {o["id"] for o in _memory(page)["objects"]}
    assert page.locator("#error").text_content() == ""
    page.close()


# ---------------------------------------------------------------- stop, in the simulator


class Ticks:
    """Every control tick of the simulated robot: wall time, base pose, arm joints."""

    def __init__(self) -> None:
        self.rows: list[tuple[float, float, np.ndarray]] = []
        self.cancelled_ticks = 0  # ticks run while the stop was already known to the server
        self.token = None
        self.lock = threading.Lock()

    def __call__(self, world) -> None:
        q = world.joint_states().positions
        arm = [q[k] for k in sorted(q) if not k.startswith("finger")]
        with self.lock:
            if self.token is not None and self.token.is_set():
                self.cancelled_ticks += 1
            self.rows.append((time.monotonic(), float(world.time),
                              np.array([*world.base_pose(), *arm])))


@pytest.fixture(scope="module")
def sim_with_ticks():
    import socket

    import uvicorn

    from teachbot.agent.controller import Controller
    from teachbot.interfaces.web.app import create_app
    from teachbot.interfaces.web.config import WebParams

    ticks = Ticks()

    def open_controller() -> Controller:
        controller = Controller.open("sqlite://", scene="sim", seed=0)
        controller.world.listeners.append(ticks)  # the test's ground truth only
        ticks.token = controller.cancel_token
        return controller

    app = create_app(open_controller, token=TOKEN, params=WebParams(speak=False))
    sock = socket.socket()
    sock.bind(("127.0.0.1", 0))
    server = uvicorn.Server(uvicorn.Config(app, log_level="warning", lifespan="on"))
    thread = threading.Thread(target=server.run, kwargs={"sockets": [sock]}, daemon=True)
    thread.start()
    deadline = time.monotonic() + 60
    while not server.started:
        assert time.monotonic() < deadline and thread.is_alive(), "the sim server did not start"
        time.sleep(0.05)
    yield Served(f"http://127.0.0.1:{sock.getsockname()[1]}", TOKEN, server), ticks
    server.should_exit = True
    thread.join(timeout=20)


def test_the_stop_button_ends_a_running_fetch_and_the_robot_stays_still(context,
                                                                         sim_with_ticks):
    served, ticks = sim_with_ticks
    page = _open(context, served)
    before = page.locator("#log li.robot").count()
    page.fill("#say-text", "bring the yellow sphere")
    page.click("#say-send")
    # wait until the robot is moving for real (ticks arriving), then press stop
    deadline = time.monotonic() + 30
    start = len(ticks.rows)
    while len(ticks.rows) < start + 30:
        assert time.monotonic() < deadline, "the fetch never started moving"
        time.sleep(0.05)
    time.sleep(0.5)
    pressed = time.monotonic()
    page.click("#stop")
    expect(page.locator("#log li.robot")).to_have_count(before + 1, timeout=30_000)
    answered = time.monotonic() - pressed
    reply = page.locator("#log li.robot .text").last.text_content()
    assert reply.startswith("I stopped, as you asked"), reply
    state = page.evaluate("fetch('/api/state').then(r => r.json())")
    assert state["last_action"]["name"] == "stop" and not state["moving"]
    with ticks.lock:
        rows = list(ticks.rows)
    after = [(t, sim, pose) for t, sim, pose in rows if t >= pressed]
    _, sim_at_stop, at_stop = next(r for r in reversed(rows) if r[0] < pressed)
    # bound: once the stop reaches the server no further control tick runs (the skill ends
    # at the tick it sees it); from the click (dispatch and socket included) under 1 s wall
    assert ticks.cancelled_ticks == 0, f"{ticks.cancelled_ticks} ticks ran after the stop"
    wall_to_halt = (after[-1][0] - pressed) if after else 0.0
    sim_to_halt = (after[-1][1] - sim_at_stop) if after else 0.0
    drift = float(np.max(np.abs(np.array([p for _, _, p in after]) - at_stop))) if after else 0.0
    assert wall_to_halt < 1.0, f"the robot kept moving {wall_to_halt:.3f} s after the stop"
    assert answered < 5.0
    time.sleep(0.5)
    still = page.evaluate("fetch('/api/state').then(r => r.json())")
    assert still["joints"] == state["joints"] and still["base_pose"] == state["base_pose"]
    print(f"\nstop: last tick {wall_to_halt:.3f} s wall / {sim_to_halt:.3f} s simulated after "
          f"the click, {len(after)} ticks, drift {drift:.5f}, reply after {answered:.3f} s")
    page.close()
