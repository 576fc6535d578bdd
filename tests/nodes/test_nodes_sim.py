"""``--scene sim`` split into nodes (real processes, real MuJoCo): ``teachbot chat --nodes``
against a fleet on the simulator gives the replies and the ground truth of ``teachbot chat
--scene sim`` in one process, English and Arabic, and says the knowledge node's memory."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

from teachbot.nodes.base import NodeOptions
from teachbot.nodes.launch import Fleet, settings_env

pytestmark = pytest.mark.timeout(300)

# Teach with the arm's own views, recognise (new views), grip (the arm moves).
SCRIPT = [
    "describe the scene", "this is a yellow ball", "yes", "what is this?",
    "صف المشهد", "أمسك المكعب البرتقالي", "ما لون الكرة؟",
]


def _chat(args: list[str], script, env: dict[str, str]) -> tuple[list[dict], str]:
    cmd = [sys.executable, "-m", "teachbot.interfaces.cli", "chat", "--script", str(script),
           "--json", *args]
    out = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=240, check=False)
    assert out.returncode == 0, out.stderr
    return [json.loads(line) for line in out.stdout.splitlines() if line.strip()], out.stderr


def test_sim_through_nodes_gives_the_replies_and_truth_of_one_process(tmp_path, node_settings):
    env = {**os.environ, "MUJOCO_GL": "osmesa", "PYOPENGL_PLATFORM": "osmesa"}
    script = tmp_path / "sim.txt"
    script.write_text("\n".join(SCRIPT) + "\n", encoding="utf-8")
    single, _ = _chat(["--scene", "sim", "--seed", "0", "--db",
                       f"sqlite:///{tmp_path / 'single.db'}"], script, env)
    nodes_db = tmp_path / "nodes.db"
    fleet = Fleet(node_settings, NodeOptions(db_url=f"sqlite:///{nodes_db}", scene="sim",
                                             seed=0, mute=True), log_dir=str(tmp_path / "logs"))
    fleet.start_all()
    try:
        remote, said = _chat(["--nodes"], script, {**settings_env(node_settings), **env})
        stopped, stop_took = _stop_a_running_skill(node_settings)
    finally:
        codes = fleet.stop()
    assert [t["reply"] for t in remote] == [t["reply"] for t in single]
    assert remote == single  # intents, states, referents, actions and the truth too
    assert {t["language"] for t in remote} == {"en", "ar"}
    # the arm really moved: the cube is held at the end, the views were taken
    assert remote[5]["action"]["ok"] and remote[5]["truth"]["held"] == "orange_cube"
    assert remote[2]["learned"] and (tmp_path / "nodes.db.appearance.npz").is_file()
    # the memory said is the knowledge node's, not this machine's default
    assert f"the memory in {nodes_db}" in said and "knowledge node" in said
    # a stop while the arm carries out a skill ends it at once, and says so
    assert stopped["action"]["name"] == "fetch" and stopped["action"]["cause"] == "cancelled"
    assert stop_took < 10.0, stop_took
    assert all(c == 0 for c in codes.values()), codes


def _stop_a_running_skill(settings) -> tuple[dict, float]:
    """'bring the magenta mug' through the nodes, cancelled 1.5 s after it starts."""
    import threading
    import time

    from teachbot.nodes.client import RemoteController

    with RemoteController(settings, wait_s=60) as client:
        out: list = []
        turn = threading.Thread(target=lambda: out.append(client.respond("bring the magenta mug")))
        start = time.monotonic()
        turn.start()
        time.sleep(1.5)
        assert client.cancel("test stop") is True  # answered while the skill runs
        turn.join(timeout=120)
        return out[0].to_dict(), time.monotonic() - start
