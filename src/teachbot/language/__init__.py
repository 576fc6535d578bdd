"""teachbot.language: English and Arabic utterances -> :class:`teachbot.types.Command`.

Public interface::

    from teachbot.language import parse, Lexicon, detect_language
    command = parse("please find the red ball")            # seed lexicon
    lexicon = Lexicon(learned=[("zorb", "en", "ball")])    # + learned words
    parse("bring the zorb", lexicon)
    lexicon.gender("ball")                                  # "f" (كرة); guess_gender for new words
    warm_up()                       # load the English noun dictionary before the first turn
"""

from teachbot.language.arabic import dual, guess_gender, sound_plural
from teachbot.language.detect import detect_language
from teachbot.language.english import warm_up
from teachbot.language.lexicon import Lexicon, Sense
from teachbot.language.parsing import parse

__all__ = [
    "Lexicon",
    "Sense",
    "detect_language",
    "dual",
    "guess_gender",
    "parse",
    "sound_plural",
    "warm_up",
]
