"""The page in a real browser (Debian chromium via Playwright) against a real server."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest
from playwright.sync_api import expect, sync_playwright

sys.path.insert(0, str(Path(__file__).parent))
from browser import launch


@pytest.fixture(scope="module")
def browser_context(tmp_path_factory):
    with sync_playwright() as p:
        context = launch(p, tmp_path_factory.mktemp("chromium-profile"))
        yield context
        context.close()


@pytest.fixture(scope="module")
def page(browser_context, served_alone):
    served = served_alone
    page = browser_context.new_page()
    refused = page.goto(served.url + "/")
    assert refused.status == 401  # without the token (no cookie yet)
    assert "token" in page.content()
    page.goto(f"{served.url}/?token={served.token}")
    assert page.url == served.url + "/"  # the token left the address bar for a cookie
    expect(page.locator("#phase")).not_to_have_text("-", timeout=15_000)
    return page


def test_page_loads_with_the_token_and_draws_the_cameras(page):
    assert page.title() == "teachbot"
    expect(page.locator("#cam-head")).to_have_attribute("data-objects", "3", timeout=10_000)
    expect(page.locator("#cam-arm")).not_to_have_attribute("data-frame", "0", timeout=10_000)
    assert page.locator("#error").text_content() == ""


def test_conversation_in_english(page):
    page.fill("#say-text", "what is this?")
    page.click("#say-send")
    reply = page.locator("#log li.robot .text").last
    expect(reply).to_contain_text("What is it?", timeout=15_000)
    page.fill("#say-text", "a ball")
    page.click("#say-send")
    expect(page.locator("#log li.robot .text").last).to_contain_text("ball", timeout=15_000)
    audio = page.locator("#log li.robot").last.get_attribute("data-audio")
    assert audio and audio.startswith("/api/audio/")  # the reply as speech too
    expect(page.locator("#mem-objects li")).not_to_have_count(0, timeout=10_000)


def test_conversation_in_arabic_right_to_left(page):
    page.click("#lang-ar")
    assert page.evaluate("document.documentElement.dir") == "rtl"
    expect(page.locator("#say-send")).to_have_text("أرسل")
    before = page.locator("#log li.robot").count()
    page.fill("#say-text", "ما هذا؟")
    page.click("#say-send")
    expect(page.locator("#log li.robot")).to_have_count(before + 1, timeout=15_000)
    reply = page.locator("#log li.robot .text").last.text_content()
    assert any("\u0600" <= ch <= "\u06ff" for ch in reply), reply
    page.fill("#say-text", "لا")
    page.click("#say-send")
    expect(page.locator("#log li.robot")).to_have_count(before + 2, timeout=15_000)
    page.click("#lang-en")
    assert page.evaluate("document.documentElement.dir") == "ltr"


def test_camera_image_updates_as_the_base_turns_and_stop_stops_it(page):
    canvas = "document.getElementById('cam-head').toDataURL()"
    first = page.evaluate(canvas)
    frame = int(page.locator("#cam-head").get_attribute("data-frame"))
    page.click("[data-drive=left]")
    expect(page.locator("#motion-state")).to_have_attribute("data-moving", "true",
                                                             timeout=5_000)
    page.wait_for_function(f"document.getElementById('cam-head').toDataURL() !== {first!r}",
                           timeout=10_000)
    assert int(page.locator("#cam-head").get_attribute("data-frame")) > frame
    page.click("#stop")
    expect(page.locator("#motion-state")).to_have_attribute("data-moving", "false",
                                                             timeout=5_000)
    pose = page.evaluate("fetch('/api/state').then(r => r.json()).then(s => s.base_pose)")
    page.wait_for_timeout(600)
    again = page.evaluate("fetch('/api/state').then(r => r.json()).then(s => s.base_pose)")
    assert again == pose
    assert page.evaluate("fetch('/api/state').then(r => r.json()).then(s => s.moving)") is False


def test_guidance_click_changes_the_q_table(page):
    table = page.locator("#qtable")
    page.click("[data-teach=left]")
    expect(page.locator("#teach-state")).to_contain_text("left", timeout=5_000)
    before = json.loads(table.get_attribute("data-q"))
    updates = int(table.get_attribute("data-updates"))
    page.click("[data-teach=good]")
    expect(table).to_have_attribute("data-updates", str(updates + 1), timeout=5_000)
    after = json.loads(table.get_attribute("data-q"))
    assert after != before
    assert page.locator("#qtable td").count() == 25


def test_the_page_subscribes_to_events_with_its_cookie(page):
    first = page.evaluate("""() => new Promise((resolve, reject) => {
        const ws = new WebSocket(`ws://${location.host}/api/events?events=said`);
        ws.onmessage = (m) => { const d = JSON.parse(m.data);
            if (d.type === 'hello') fetch('/api/say', {method: 'POST',
                headers: {'Content-Type': 'application/json'},
                body: JSON.stringify({text: 'where is the triangle?', speak: false})});
            else { ws.close(); resolve(d); } };
        ws.onerror = () => reject('refused');
        setTimeout(() => reject('timeout'), 10000); })""")
    assert first["type"] == "event" and first["event"] == "said"
    assert first["data"]["reply"]
