"""The chat sees in a dark room as the skills do (issue 10 §3, seed 001 §IV.C):
its perception looks through ``skills.sensing.lit_frame``, so in a dark
simulated room "what do you see?" switches the robot's lamp on and names the
objects by their true colours and kinds, and the lamp goes off when the room
is lit again. Whole conversations in the real simulator (MuJoCo), English and
Arabic, judged on the replies and on the simulator's ground truth."""

from __future__ import annotations

import os

from teachbot.agent.controller import Controller
from teachbot.agent.perception import RgbdPerception

os.environ.setdefault("MUJOCO_GL", "osmesa")
os.environ.setdefault("PYOPENGL_PLATFORM", "osmesa")

DARK = 0.05  # the room's light: under the lamp's threshold (SenseParams.dark_below)


def _say(controller: Controller, text: str) -> tuple[str, dict, dict | None]:
    turn = controller.respond(text)
    truth = controller.truth()
    assert turn.error is None, (text, turn.error)
    assert truth is not None and truth["moved"] == {}, (text, truth)
    return turn.reply, truth, turn.action


def test_an_english_conversation_in_a_dark_room_sees_by_the_lamp():
    with Controller.open("sqlite://", scene="sim", seed=0) as c:
        assert isinstance(c.perception, RgbdPerception) and c.perception.has_lamp
        world = c.motion.world
        world.set_room_light(DARK)
        reply, truth, _ = _say(c, "hello")
        assert not truth["lamp"]  # a greeting does not look
        reply, truth, _ = _say(c, "what do you see?")
        assert truth["lamp"] and world.lamp_on, reply
        names = sorted(truth["objects"])  # e.g. "orange_cube"
        assert reply.startswith("I see"), reply
        for name in names:
            assert name.replace("_", " ") in reply, (name, reply)
        assert "black" not in reply, reply  # unlit, every object looked black
        dark_reply = reply
        reply, truth, _ = _say(c, "do you see the orange cube?")
        assert "orange cube is" in reply and truth["lamp"], reply
        reply, truth, action = _say(c, "point at the blue mug")
        assert action is not None and action["ok"], (reply, action)
        world.set_room_light(1.0)
        reply, truth, _ = _say(c, "what do you see?")
        assert not truth["lamp"] and not world.lamp_on, reply
        assert reply == dark_reply  # the same table, lit by the room


def test_an_arabic_conversation_in_a_dark_room_sees_by_the_lamp():
    with Controller.open("sqlite://", scene="sim", seed=3) as c:
        world = c.motion.world
        world.set_room_light(DARK)
        reply, truth, _ = _say(c, "مرحبا")
        assert not truth["lamp"]
        reply, truth, _ = _say(c, "ماذا ترى؟")
        assert truth["lamp"] and world.lamp_on, reply
        assert reply.startswith("أرى"), reply
        for name in truth["objects"]:
            _colour, kind = name.split("_", 1)
            assert c.store.word_for(kind, "ar") in reply, (kind, reply)
        assert "أسود" not in reply and "سوداء" not in reply, reply
        dark_reply = reply
        reply, truth, action = _say(c, "أشر إلى الأسطوانة الزرقاء")
        assert truth["lamp"] and action is not None and action["ok"], (reply, action)
        world.set_room_light(1.0)
        reply, truth, _ = _say(c, "ماذا ترى؟")
        assert not truth["lamp"] and not world.lamp_on, reply
        assert reply == dark_reply


class _NoLamp:
    """A frame source with a clock and nothing else (the nodes' camera robot)."""

    def __init__(self, world):
        self.world = world

    @property
    def time(self) -> float:
        return self.world.time

    def frame(self, camera: str, *, depth: bool = True):
        return self.world.frame(camera, depth=depth)


def test_a_robot_without_a_lamp_is_looked_at_as_it_is():
    with Controller.open("sqlite://", scene="sim", seed=0) as c:
        world = c.motion.world
        world.set_room_light(DARK)
        perception = RgbdPerception(_NoLamp(world))
        assert not perception.has_lamp
        seen = perception.visible_objects()
        assert seen and not world.lamp_on  # nothing switched, no error
        assert all(o.colour in (None, "black", "grey") for o in seen), seen
