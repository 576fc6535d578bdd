"""A new user's session in the real simulator (brief S2-I), seed 7, judged on
the replies, the memory afterwards and the simulator's ground truth.

Before the fixes of S2-I, "how many objects" asked what a "many" is, "the one
on the left" asked what to find, "is it red?" switched to another object and
"no wait, ..." stopped the robot instead of correcting it.
"""

from __future__ import annotations

import os

from teachbot.agent.controller import Controller

os.environ.setdefault("MUJOCO_GL", "osmesa")
os.environ.setdefault("PYOPENGL_PLATFORM", "osmesa")


def test_new_user_session_on_seed_7_by_memory_and_truth(tmp_path):
    bot = Controller.open(f"sqlite:///{tmp_path}/memory.db", scene="sim", seed=7)
    try:
        lines = [
            "how many objects do you see?",
            "find the one on the left",
            "is it red?",
            "it is my toy",
            "yes",
            "no wait, it is a cup",
            "yes",
            "what do you know?",
        ]
        turns = []
        for line in lines:
            turns.append(bot.respond(line))
            truth = bot.truth()
            # nothing is pushed or carried: this session only points and talks
            assert truth is not None and truth["moved"] == {}, (line, truth)
        assert turns[0].reply.startswith("I see five objects"), turns[0].reply
        seen = turns[1].referent
        assert turns[1].action["name"] == "point_at" and turns[1].action["ok"]
        assert not turns[1].action["imagined"]
        assert turns[1].action["target"] == seen["id"]
        assert all(t.referent["id"] == seen["id"] for t in turns[1:]), [t.reply for t in turns]
        colour = seen["colour"]
        assert turns[2].reply.startswith("No" if colour != "red" else "Yes"), turns[2].reply
        assert turns[5].intent == "no" and turns[5].state == "teach_confirm"
        memory = [(o.type, o.colour) for o in bot.store.objects()]
        assert memory == [("cup", colour)], memory  # one object, relabelled, not two
        assert f"one object: a {colour} cup" in turns[-1].reply
    finally:
        bot.close()
