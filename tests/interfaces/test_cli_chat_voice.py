"""`teachbot chat` with voice: real espeak-ng WAVs in, PocketSphinx, the memory, WAV replies out;
and the simulator's ground truth in each JSON turn."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np

from teachbot.speech.tts import Audio, read_wav, resample, synthesise, write_wav


def _teachbot(*args: str, timeout: float = 600) -> subprocess.CompletedProcess:
    env = {**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "osmesa")}
    return subprocess.run([sys.executable, "-m", "teachbot.interfaces.cli", *args],
                          capture_output=True, text=True, timeout=timeout, env=env)


def _recording(path, *texts: str) -> None:
    """Utterances with pauses and room noise, one WAV, as a microphone would give them."""
    rng = np.random.default_rng(3)
    parts = []
    for text in texts:
        parts += [rng.normal(0, 40, 16000), resample(synthesise(text), 16000).samples]
    parts.append(rng.normal(0, 40, 16000))
    samples = np.clip(np.concatenate(parts) + rng.normal(0, 20, sum(map(len, parts))),
                      -32768, 32767).astype(np.int16)
    write_wav(Audio(samples, 16000), path)


def test_a_spoken_session_teaches_and_answers_aloud(tmp_path):
    wav = tmp_path / "session.wav"
    _recording(wav, "this is a red ball", "yes", "where is the red ball")
    db = tmp_path / "memory.db"
    done = _teachbot("chat", "--scene", "demo", "--db", f"sqlite:///{db}", "--listen", str(wav),
                     "--speak-to", str(tmp_path / "replies"), "--json")
    assert done.returncode == 0, done.stderr
    turns = [json.loads(line) for line in done.stdout.splitlines()]
    assert [t["heard"] for t in turns] == ["this is a red ball", "yes", "where is the red ball"]
    assert turns[1]["learned"] and turns[-1]["state"] == "idle"
    replies = sorted((tmp_path / "replies").glob("reply-*.wav"))
    assert len(replies) == 3 and all(read_wav(r).duration > 0.4 for r in replies)
    exported = _teachbot("chat", "--db", f"sqlite:///{db}", "--export", "-")
    objects = json.loads(exported.stdout)["objects"]
    assert [(o["type"], o["colour"]) for o in objects] == [("ball", "red")]


def test_a_missing_wav_is_a_clear_error(tmp_path):
    done = _teachbot("chat", "--scene", "demo", "--db", "sqlite://",
                     "--listen", str(tmp_path / "none.wav"))
    assert done.returncode == 2
    assert "no WAV file" in done.stderr and "Traceback" not in done.stderr


def test_sim_turns_carry_the_ground_truth_of_the_seeded_scene(tmp_path):
    script = tmp_path / "s.txt"
    script.write_text("describe the scene\n", encoding="utf-8")
    runs = []
    for seed in (3, 3, 4):
        done = _teachbot("chat", "--scene", "sim", "--seed", str(seed), "--db", "sqlite://",
                         "--script", str(script), "--json")
        assert done.returncode == 0, done.stderr
        runs.append(json.loads(done.stdout.splitlines()[0]))
    assert all(r["truth"]["held"] is None and r["truth"]["objects"] for r in runs)
    assert runs[0]["truth"]["objects"] == runs[1]["truth"]["objects"]  # the same seeded scene
    assert runs[0]["truth"]["objects"] != runs[2]["truth"]["objects"]
