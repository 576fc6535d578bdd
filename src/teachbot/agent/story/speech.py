"""Step 6, ``speech``: every reply was spoken to a RIFF/WAVE file (espeak-ng)."""

from __future__ import annotations

from teachbot.agent.story.behaviour import Board, Sequence
from teachbot.agent.story.context import StoryContext
from teachbot.agent.story.results import StepResult


def check_audio_files(ctx: StoryContext, board: Board) -> None:
    """Which turns have audio, and which of those files are no WAV or empty."""
    spoken = [t.audio for t in ctx.turns if t.audio]
    bad = [audio for audio in spoken
           if not (ctx.out / audio).read_bytes()[:4] == b"RIFF"
           or (ctx.out / audio).stat().st_size <= 44]
    board["spoken"] = len(spoken)
    board["detail"] = {"turns": len(ctx.turns), "spoken": len(spoken), "bad_files": bad,
                       "synthesis_seconds": round(ctx.speech_seconds, 2)}


def judge_speech(ctx: StoryContext, board: Board) -> StepResult:
    """Every turn spoken, every file good; speech off or missing fails with why."""
    detail = board["detail"]
    if not ctx.params.speak:
        return StepResult("speech", False, "speech turned off", detail=detail)
    if ctx.speech_note:
        return StepResult("speech", False, ctx.speech_note, detail=detail)
    ok = board["spoken"] == len(ctx.turns) and not detail["bad_files"]
    return StepResult("speech", ok, None if ok else "replies_without_audio", detail=detail)


step_speech = Sequence("speech", check_audio_files, judge_speech)
