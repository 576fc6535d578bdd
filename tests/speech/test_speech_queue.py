"""The speech queue: real espeak-ng audio, written without blocking; interruption."""

from __future__ import annotations

import sys
import time

import pytest

from teachbot.speech.queue import SpeechQueue, VoiceParams, player_command
from teachbot.speech.tts import SpeechUnavailable, mbrola_installed, read_wav

# A stand-in player that "plays" for a long time, so interruption can be seen;
# the audio itself is real espeak-ng output written to disk.
SLOW_PLAYER = [sys.executable, "-c", "import sys, time; time.sleep(30)"]


def test_replies_become_real_wav_files_in_both_languages(tmp_path):
    with SpeechQueue(VoiceParams(play="never"), out_dir=tmp_path) as voice:
        en = voice.say("I see a red ball.", "en")
        ar = voice.say("أرى كرة حمراء.", "ar")
        assert voice.wait(60)
    for reply in (en, ar):
        assert reply.error is None
        audio = read_wav(reply.wav)
        assert audio.duration > 0.5
        assert abs(audio.samples.astype(float)).max() > 1000  # not silence
        assert reply.first_audio_s is not None and reply.first_audio_s > 0
    if mbrola_installed("mb-ar1"):
        assert ar.voice == "mb-ar1"  # the seed's Arabic voice when installed
    assert en.wav != ar.wav


def test_say_returns_before_the_audio_is_made(tmp_path):
    with SpeechQueue(VoiceParams(play="never"), out_dir=tmp_path) as voice:
        start = time.perf_counter()
        reply = voice.say("This is a long sentence that takes espeak a moment to speak. " * 5)
        returned = time.perf_counter() - start
        assert not reply.done.is_set() or returned < reply.first_audio_s
        assert voice.wait(60)
    assert reply.wav.is_file()


def test_a_new_reply_interrupts_the_one_being_played(tmp_path):
    voice = SpeechQueue(VoiceParams(play="auto"), out_dir=tmp_path, player=SLOW_PLAYER)
    first = voice.say("I am going to the kitchen now.")
    deadline = time.monotonic() + 30
    while voice._playing is None and time.monotonic() < deadline:
        time.sleep(0.02)
    second = voice.say("Stop.")
    assert first.done.wait(30)
    assert first.interrupted and not first.played
    assert first.wav.is_file()  # the file is kept even when playback was cut
    voice.stop()
    assert second.done.wait(30)
    assert second.interrupted
    voice.close()


def test_stop_drops_queued_replies(tmp_path):
    voice = SpeechQueue(VoiceParams(play="auto"), out_dir=tmp_path, player=SLOW_PLAYER)
    replies = [voice.say(f"reply number {i}") for i in range(4)]
    voice.stop()
    assert voice.wait(60)
    assert all(r.interrupted for r in replies[:-1])
    assert not any(r.played for r in replies)
    voice.close()


def test_bad_voice_is_reported_not_raised_in_the_thread(tmp_path):
    with SpeechQueue(VoiceParams(voices={"en": "nosuch-voice"}, play="never"),
                     out_dir=tmp_path) as voice:
        reply = voice.say("hello")
        assert voice.wait(30)
    assert reply.error and "nosuch-voice" in reply.error
    assert reply.wav is None


def test_always_play_needs_a_device_and_says_so_when_there_is_none():
    if player_command() is not None:
        voice = SpeechQueue(VoiceParams(play="always"))
        assert voice.can_play
        voice.close()
        return
    with pytest.raises(SpeechUnavailable, match="no audio device"):
        SpeechQueue(VoiceParams(play="always"))


def test_play_mode_is_checked():
    with pytest.raises(ValueError, match="play must be one of"):
        VoiceParams(play="loud")
