"""The voice channel: real espeak-ng speech decoded by PocketSphinx with a grammar that
follows the conversation (learned words, the pending question)."""

from __future__ import annotations

import numpy as np

from teachbot.agent.voice import VoiceChannel, templates_for
from teachbot.language import Lexicon
from teachbot.speech.reject import RejectParams
from teachbot.speech.tts import Audio, synthesise

# These tests check the grammar's path; the open decoder's second opinion rejects about a
# third of espeak-ng en-us commands (docs/evaluation/speech.md) and is tested in
# tests/speech/test_speech_reject.py and below.
GRAMMAR_ONLY = RejectParams(enabled=False)


def _spoken(text: str) -> Audio:
    audio = synthesise(text)
    noise = np.random.default_rng(0).normal(0, 30, audio.samples.shape)
    return Audio(np.clip(audio.samples + noise, -32768, 32767).astype(np.int16),
                 audio.sample_rate)


def test_commands_the_old_grammar_rejected_are_heard():
    from teachbot.language import parse

    lexicon = Lexicon()
    ears = VoiceChannel(lambda: lexicon.forms("en"), lambda: "idle", reject=GRAMMAR_ONLY)
    for said in ("what is this", "describe the scene", "stop", "track the red cube"):
        heard = ears.hear(_spoken(said))
        assert heard.text is not None, (said, heard.recognition)
        assert parse(heard.text, language="en").intent == parse(said, language="en").intent, (
            said, heard.recognition)


def test_a_pending_question_adds_its_short_answers():
    assert "(yes | no | right | wrong)" in templates_for("classify_confirm")
    assert "<colour>" in templates_for("learn_colour")
    assert "<colour>" not in templates_for("idle")
    for yes_no in ("did_you_mean", "offer_other"):
        assert "(yes | no | right | wrong)" in templates_for(yes_no), yes_no
    state = ["learn_colour"]
    lexicon = Lexicon()
    ears = VoiceChannel(lambda: lexicon.forms("en"), lambda: state[0], reject=GRAMMAR_ONLY)
    assert ears.hear(_spoken("red")).text == "red"
    assert ears.hear(_spoken("it is blue")).text == "it is blue"
    state[0] = "did_you_mean"
    assert ears.hear(_spoken("yes")).text == "yes"


def test_a_learned_word_enters_the_grammar_and_the_grammar_is_rebuilt_once():
    lexicon = Lexicon()
    ears = VoiceChannel(lambda: lexicon.forms("en"), lambda: "idle", reject=GRAMMAR_ONLY)
    ears.recogniser()
    ears.recogniser()
    assert ears.rebuilds == 1
    before = ears.hear(_spoken("find the red kettle"))
    assert before.text != "find the red kettle"
    lexicon.add("kettle", "en", "kettle", kind="type")
    after = ears.hear(_spoken("find the red kettle"))
    assert ears.rebuilds == 2
    assert after.text in ("find the red kettle", "finds the red kettle")


def test_rejected_speech_while_waiting_for_a_name_asks_to_type_it():
    lexicon = Lexicon()
    ears = VoiceChannel(lambda: lexicon.forms("en"), lambda: "teach_name",
                        min_confidence=1.1)  # nothing can pass: every decode is rejected
    heard = ears.hear(_spoken("kettle"))
    assert heard.text is None
    assert "type it" in heard.reply
    ears_idle = VoiceChannel(lambda: lexicon.forms("en"), lambda: "idle", min_confidence=1.1)
    assert "did not catch" in ears_idle.hear(_spoken("find the ball")).reply


def test_a_spoken_conversation_teaches_the_memory(tmp_path):
    """Real espeak-ng speech -> PocketSphinx -> the dialogue -> SQLite -> spoken WAV replies."""
    from teachbot.agent.controller import Controller
    from teachbot.agent.voice import VoiceConversation
    from teachbot.speech.queue import SpeechQueue, VoiceParams
    from teachbot.speech.tts import read_wav

    db = f"sqlite:///{tmp_path / 'memory.db'}"
    voice = SpeechQueue(VoiceParams(play="never"), out_dir=tmp_path / "replies")
    with Controller.open(db, scene="demo") as controller:
        talk = VoiceConversation(controller, speaker=voice, reject=GRAMMAR_ONLY)
        first = talk.respond_to(_spoken("describe the scene"))
        assert first.turn is not None
        assert first.heard.text == "describe the scene"
        assert "red" in first.reply.lower()
        teach = talk.respond_to(_spoken("this is a red ball"))
        assert teach.turn is not None and controller.state.endswith("confirm")
        talk.respond_to(_spoken("yes"))
        assert controller.state == "idle"
        learned = controller.store.objects()
    voice.close()
    assert [(o.type, o.colour) for o in learned] == [("ball", "red")]
    wavs = sorted((tmp_path / "replies").glob("*.wav"))
    assert len(wavs) == 3 and all(read_wav(w).duration > 0.5 for w in wavs)


class _WaitingForAName:
    """A controller stand-in at the seam: it waits for a name and records what it is told."""

    state = "teach_name"

    def __init__(self) -> None:
        self.dialogue = type("D", (), {"lexicon": Lexicon()})()
        self.told: list[str] = []

    def respond(self, text: str) -> object:
        self.told.append(text)
        return type("Turn", (), {"reply": f"so this is a {text}", "language": "en"})()


def test_a_name_the_ears_cannot_hear_is_typed_into_the_same_conversation():
    from teachbot.agent.voice import VoiceConversation

    controller = _WaitingForAName()
    talk = VoiceConversation(controller, min_confidence=1.1)  # every decode is rejected
    prompts: list[str] = []
    answered = talk.respond_to(_spoken("kettle"), typed=lambda p: prompts.append(p) or " kettle ")
    assert answered.heard.asks_to_type and "type it" in prompts[0]
    assert controller.told == ["kettle"] and answered.typed == "kettle"
    assert answered.reply == "so this is a kettle"
    unanswered = talk.respond_to(_spoken("kettle"), typed=lambda p: None)
    assert unanswered.turn is None and controller.told == ["kettle"]


def test_the_decoder_settings_reach_every_grammar_the_channel_builds():
    from teachbot.speech.asr import DecoderParams

    lexicon = Lexicon()
    ears = VoiceChannel(lambda: lexicon.forms("en"), lambda: "idle", reject=GRAMMAR_ONLY,
                        decoder=DecoderParams(language_weight=7.5))
    assert ears.recogniser()._decoder.config["lw"] == 7.5
    default = VoiceChannel(lambda: lexicon.forms("en"), lambda: "teach_colour",
                           reject=GRAMMAR_ONLY)
    assert default.decoder == DecoderParams()
    assert default.recogniser()._decoder.config["lw"] == DecoderParams().language_weight


def test_a_typed_misspelling_answered_by_voice_does_the_respelt_command(tmp_path):
    """Typed "brign the blue square" -> "Did you mean ...?" -> spoken "yes": the respelt
    command is carried out, and the misspelling is not learned as a word."""
    from teachbot.agent.controller import Controller
    from teachbot.agent.voice import VoiceConversation

    with Controller.open(f"sqlite:///{tmp_path / 'memory.db'}", scene="demo") as controller:
        talk = VoiceConversation(controller, reject=GRAMMAR_ONLY)
        asked = talk.respond_to_text("brign the blue square")
        assert asked.reply == 'Did you mean "bring the blue square"?'
        assert controller.state == "did_you_mean"
        assert "(yes | no | right | wrong)" in talk.ears.recogniser().jsgf  # its answers
        done = talk.respond_to(_spoken("yes"))
        assert done.heard.text == "yes" and controller.state == "idle"
        assert done.turn.action["name"] == "fetch" and done.turn.action["target"] == "o2"
        assert "blue square" in done.reply and done.turn.learned == []
        assert controller.store.concept_for_word("brign", "en") is None
