"""The demo story (issue 10 §9): one scripted visit to the robot in the simulator.

A scripted person talks to the robot through the dialogue, exactly as
``teachbot chat --scene sim`` would, in six steps, one module each:

1. ``describe``  -- "describe the scene" (:mod:`.describe`);
2. ``teach``     -- teaches two objects, one in English and one in Arabic
   (:mod:`.teach`);
3. ``recognise`` -- the robot moves, then is asked "what is this ...?",
   "where is ...?" / "أين ...؟" and is told a place (:mod:`.recognise`,
   :mod:`.moving`);
4. ``track``     -- it follows one object with the arm camera while the
   person slides it (guided when the tracking skill takes guidance)
   (:mod:`.track`);
5. ``carry``     -- it brings one object to the user and puts the other in
   the tray (:mod:`.carry`);
6. ``speech``    -- every reply was spoken to a WAV file (espeak-ng)
   (:mod:`.speech`).

Each step is a :class:`~.behaviour.Sequence` of small behaviours sharing a
blackboard (py_trees style), ending in its verdict, a :class:`StepResult`
(:mod:`.results`). Each is judged by the simulator's ground truth
(:mod:`teachbot.agent.story_truth`): which object the robot really looked
at, where each object really ended. A step that failed is reported as
failed, with its cause. The person may look at ground truth to choose what
to say (a person sees the table); the robot never does.

:mod:`.context` holds what the steps share (the controller, the turns, the
person's words of :mod:`.words`); :mod:`.runner` runs the steps and
:mod:`.report` gathers the figures, video and result. The story adapts to
the parts' APIs through :mod:`teachbot.agent.story_ports` (seeded sim
controller, guided tracking, own views).
"""

from __future__ import annotations

from teachbot.agent.story.behaviour import Sequence
from teachbot.agent.story.carry import step_carry
from teachbot.agent.story.context import StoryContext
from teachbot.agent.story.describe import step_describe
from teachbot.agent.story.params import STEPS, StoryParams
from teachbot.agent.story.pictures import annotate_seen
from teachbot.agent.story.recognise import step_recognise
from teachbot.agent.story.results import StepResult, StoryResult, TurnLog
from teachbot.agent.story.runner import STEP_FUNCTIONS, run_story
from teachbot.agent.story.speech import step_speech
from teachbot.agent.story.teach import choose_cast, step_teach
from teachbot.agent.story.track import step_track
from teachbot.agent.story.words import KIND_WORDS, Character, definite_ar

__all__ = [
    "KIND_WORDS", "STEPS", "STEP_FUNCTIONS", "Character", "Sequence", "StepResult",
    "StoryContext", "StoryParams", "StoryResult", "TurnLog", "annotate_seen", "choose_cast",
    "definite_ar", "run_story", "step_carry", "step_describe", "step_recognise",
    "step_speech", "step_teach", "step_track",
]
