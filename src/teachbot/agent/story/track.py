"""Step 4, ``track``: the person guides the arm camera's Q-learning with words
in the simulator, then asks the robot to track the English-taught object while
sliding it sideways; judged by the true time the object stayed in the arm
camera."""

from __future__ import annotations

from teachbot.agent import story_truth as truth_judge
from teachbot.agent.story.behaviour import Board, Sequence
from teachbot.agent.story.context import StoryContext
from teachbot.agent.story.results import StepResult
from teachbot.agent.story_figures import guided_learning
from teachbot.agent.story_ports import keep_track_policy


def anything_taught(ctx: StoryContext, board: Board) -> StepResult | None:
    """Tracking needs a taught object."""
    return StepResult("track", False, "nothing_taught") if not ctx.cast else None


def guide_learning(ctx: StoryContext, board: Board) -> None:
    """The person guides the Q-learning; the taught policy is kept (and used)."""
    ctx.progress("    the person guides the arm camera's Q-learning in the simulator")
    lesson = guided_learning(budget=20, seed=ctx.params.seed, quick=ctx.params.quick)
    learner = lesson.pop("learner", None)
    ctx.guided = lesson
    board["lesson"] = lesson
    board["policy"] = keep_track_policy(ctx.controller, learner) if learner is not None else None
    if lesson:
        words = lesson["words"]
        ctx.progress(f"    person: {' '.join(words[:16])}{' ...' if len(words) > 16 else ''}"
                     f"\n    optimal after {lesson['first_optimal_episode']} episodes")


def track_while_sliding(ctx: StoryContext, board: Board) -> None:
    """"Track the <colour> <noun>" while the person slides it to the robot's left
    once the arm camera has it; ground truth watches the arm camera."""
    who = ctx.cast["en"]
    monitor = truth_judge.InViewMonitor(who.name)
    slider = truth_judge.Slider(ctx.world, who.name, (0.0, ctx.params.push_speed),
                                gate=lambda: monitor.first_seen() is not None,
                                max_distance=ctx.params.push_speed * ctx.params.push_seconds)
    ctx.world.listeners += [monitor, slider]
    monitor.on = slider.on = ctx.recording = True
    try:
        ctx.say("track", f"track the {who.colour} {who.word_en}")
    finally:
        monitor.on = slider.on = ctx.recording = False
        ctx.world.listeners.remove(monitor)
        ctx.world.listeners.remove(slider)
    ctx.settle("track")
    board.update(target=who.name, monitor=monitor, slider=slider)


def judge_tracking(ctx: StoryContext, board: Board) -> StepResult:
    """Guided learning reached the optimal policy, the robot says it tracked, and
    the object really stayed in the arm camera long enough."""
    action = ctx.turns[-1].action or {}
    lesson, monitor = board["lesson"], board["monitor"]
    held = monitor.longest_run()
    needed = ctx.params.track_seconds_needed * (0.5 if ctx.params.quick else 1.0)
    detail = {"target": board["target"], "robot_says_ok": action.get("ok"),
              "true_in_view_seconds": held, "needed_seconds": needed,
              "slid_metres": round(board["slider"].moved, 3), "samples": len(monitor.samples),
              "guided_learning": {k: v for k, v in lesson.items() if k != "reward"},
              "taught_policy": board["policy"]}
    if lesson and lesson["first_optimal_episode"] is None:
        return StepResult("track", False, "guided learning did not reach the optimal policy",
                          detail=detail)
    if not action.get("ok"):
        return StepResult("track", False, f"robot: {action.get('cause') or 'not tracked'}",
                          detail=detail)
    if held < needed:
        return StepResult("track", False, "lost_by_truth", detail=detail)
    return StepResult("track", True, detail=detail)


step_track = Sequence("track", anything_taught, guide_learning, track_while_sliding,
                      judge_tracking)
