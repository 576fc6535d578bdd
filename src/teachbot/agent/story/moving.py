"""Turning the robot's base for the recognise step: how far (so both taught
objects stay in view), asking the robot to turn, and the runner's own turn
when the dialogue cannot drive."""

from __future__ import annotations

import math

import numpy as np

from teachbot.agent import story_truth as truth_judge
from teachbot.agent.story.context import StoryContext


def turn_base(ctx: StoryContext, degrees: float) -> None:
    """Turn the base in place by ``degrees`` (left positive) with the wheels."""
    world = ctx.world
    rate = 0.6  # rad/s of the base
    wheel = rate * world.wheel_track / 2 / world.wheel_radius
    sign = 1.0 if degrees > 0 else -1.0
    world.set_wheel_velocities(-sign * wheel, sign * wheel)
    world.wait(abs(math.radians(degrees)) / rate)
    world.stop()
    world.wait(0.3)


def turn_plan(ctx: StoryContext, *, margin: float = 0.06) -> float:
    """Degrees to ask the robot to turn (left positive): up to ``turn_degrees``,
    to the side where both taught objects stay in the head camera's view (a
    turn of ``d`` degrees shifts the image by about ``d / fov`` of its width)."""
    masks = truth_judge.visible_objects(ctx.world, min_pixels=1)
    spans = []
    for c in ctx.cast.values():
        if c.name in masks:
            xs = np.nonzero(masks[c.name].any(axis=0))[0]
            width = masks[c.name].shape[1]
            spans.append((xs.min() / width, (xs.max() + 1) / width))
    if not spans:
        return ctx.params.turn_degrees
    k = ctx.world.intrinsics("scene")
    fov = math.degrees(2 * math.atan(k.width / 2 / k.fx))
    room_left = (1 - margin - max(hi for _, hi in spans)) * fov  # turning left moves them right
    room_right = (min(lo for lo, _ in spans) - margin) * fov
    side, room = (1.0, room_left) if room_left >= room_right else (-1.0, room_right)
    return side * max(3.0, min(ctx.params.turn_degrees, 0.8 * room))


def move(ctx: StoryContext, step: str, degrees: float) -> dict:
    """Ask the robot to turn; if the dialogue cannot drive yet, the runner turns the
    base (and says so in the step's detail). Judged by the true base pose."""
    yaw0 = ctx.world.base_pose()[2]
    side = "left" if degrees > 0 else "right"
    ctx.recording = True
    ctx.say(step, f"turn {side} {abs(degrees):g} degrees")
    ctx.settle(step)
    turned = math.degrees(ctx.world.base_pose()[2] - yaw0)
    how = "dialogue"
    if abs(turned) < abs(degrees) / 3:
        how = "story runner (the dialogue did not drive the base)"
        turn_base(ctx, degrees)
        turned = math.degrees(ctx.world.base_pose()[2] - yaw0)
    ctx.recording = False
    return {"asked_degrees": degrees, "true_degrees": round(turned, 1), "moved_by": how}
