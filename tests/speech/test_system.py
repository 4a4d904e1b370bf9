"""Speech inside the System: an `audio` scenario step makes the robot act."""

from __future__ import annotations

import shutil

import pytest

from marcer.config import Settings
from marcer.errors import ErrorCode, sentence
from marcer.events import Audio
from marcer.scenario.runner import Runner
from marcer.scenario.spec import load_scenario
from marcer.scene.spec import load_scene
from marcer.system import System
from tests.conftest import SCENES
from tests.speech.conftest import needs_espeak

pytestmark = needs_espeak


@pytest.fixture
def system():
    s = System(load_scene(SCENES / "blocks.yaml"), Settings())
    yield s
    s.close()


@pytest.mark.slow
def test_audio_step_stacks_the_blocks(tmp_path, speak, write_yaml):
    shutil.copy(speak("hey fetch, stack the red block on the blue block"), tmp_path / "stack.wav")
    path = write_yaml("stack.yaml", {
        "scene": str(SCENES / "blocks.yaml"),
        "steps": [{"audio": "stack.wav"},
                  {"expect": {"on": [["red block", "blue block"]], "error": "none"}}]})
    runner = Runner(load_scenario(path))
    relations = []
    original = runner.system.close
    runner.system.close = lambda: (relations.append(runner.system.relations()), original())
    result = runner.run()
    assert result.passed, result.to_json()
    assert result.steps[0].intent == {"type": "goal",
                                      "literals": [["on", "red block", "blue block"]]}
    assert relations[0].on("red block", "blue block")


def test_audio_without_wake_word_does_nothing(system, speak):
    before = system.outcome
    system.submit(Audio(str(speak("yesterday I watched a long movie about sailing ships"))))
    system.advance(0.05)
    assert system.outcome is before and not system.dispatcher.busy and not system.replies


def test_chatter_after_wake_is_not_understood(system, speak):
    system.submit(Audio(str(speak(
        "hey fetch, my grandmother knitted a purple scarf for the winter"))))
    system.advance(0.05)
    assert system.outcome.error is ErrorCode.NOT_UNDERSTOOD
    assert "say again" in system.outcome.reply.lower()
    assert system.replies[-1] == system.outcome.reply
    assert not system.dispatcher.busy


def test_nothing_is_heard_while_the_robot_speaks(system, speak):
    with system.speech.gate:
        system.submit(Audio(str(speak("hey fetch, pick up the yellow block"))))
        system.advance(0.05)
    assert system.outcome.intent is None and not system.dispatcher.busy


def test_every_reply_is_spoken_when_tts_is_on(tmp_path, speak):
    # Speech speaks what the System tells the person, whichever part the reply came from.
    settings = Settings().model_copy(update={"speech": Settings().speech.model_copy(
        update={"tts": "wav", "tts_dir": tmp_path})})
    s = System(load_scene(SCENES / "blocks.yaml"), settings)
    try:
        s.say("hey fetch, where is the red block")
        s.report(ErrorCode.NOT_UNDERSTOOD, sentence(ErrorCode.NOT_UNDERSTOOD))
        assert s.speech.speaker.spoken == s.replies and len(s.replies) == 2
        assert s.outcome.error is ErrorCode.NOT_UNDERSTOOD
        assert len(list(tmp_path.glob("*.wav"))) == 2
    finally:
        s.close()


def heard(texts: tuple[str, ...], scores: tuple[float, ...]) -> object:
    import time

    from marcer.events import Hypotheses

    return Hypotheses(texts, scores, spoken_at=time.monotonic())


def test_the_microphone_s_hypotheses_are_decided_on_the_tick(system):
    system.submit(heard(("stack the weather on the moon", "pick up the yellow block"),
                        (-0.2, -0.3)))
    system.advance(0.05)
    assert system.outcome.intent is not None
    assert system.outcome.intent["literals"] == [["holding", "yellow block"]]
    assert system.speech.status == "heard: pick up the yellow block"
    assert len(system.speech.latencies_s) == 1 and 0 <= system.speech.latencies_s[0] < 5


def test_an_unsure_hearing_is_asked_about_then_done_on_yes(system):
    system.submit(heard(("pick up the yellow block",), (-0.6,)))
    system.advance(0.05)
    assert system.replies[-1] == "Did you say “pick up the yellow block”?"
    assert system.outcome.intent is None and not system.dispatcher.busy
    system.submit(heard(("yes",), (-0.1,)))
    system.advance(0.05)
    assert system.outcome.intent is not None and system.dispatcher.busy


def test_no_to_the_question_asks_again(system):
    from marcer.speech.part import ASK_AGAIN

    system.submit(heard(("pick up the yellow block",), (-0.6,)))
    system.advance(0.05)
    system.submit(heard(("no",), (-0.1,)))
    system.advance(0.05)
    assert system.replies[-1] == ASK_AGAIN and not system.dispatcher.busy


@pytest.mark.slow
def test_the_always_on_microphone_hears_a_stream(system, speak, tmp_path):
    import time

    import numpy as np

    from marcer.speech.audio import SAMPLE_RATE, WavSource, read_wav, write_wav

    gap = np.zeros(SAMPLE_RATE, dtype=np.int16)
    wav = write_wav(tmp_path / "s.wav", np.concatenate([
        gap, read_wav(speak("we need to buy milk, bread and some apples")), gap,
        read_wav(speak("hey fetch pick up the yellow block")), gap]))
    system.speech.listen(WavSource(wav, gate=system.speech.gate))
    end = time.monotonic() + 60
    while system.outcome.intent is None and time.monotonic() < end:
        system.advance(0.05)
        time.sleep(0.05)
    assert system.outcome.intent is not None
    assert system.outcome.intent["literals"] == [["holding", "yellow block"]]
    # One command heard and the chatter nothing. Its spelling is not compared: the stream is
    # cut in real time, so under load a segment starts a little differently, and one CI run
    # heard "pick up my yellow block" (the same intent, checked above).
    assert len(system.speech.heard) == 1, [h.chosen for h in system.speech.heard]
    system.speech.close()
    assert system.speech.stream is None


def test_the_queue_source_gives_silence_while_the_robot_speaks():
    import numpy as np

    from marcer.speech.audio import MicGate
    from marcer.speech.stream import QueueSource

    gate = MicGate()
    src = QueueSource(gate)
    chunks = src.chunks()
    src.put(np.full(1600, 900, dtype=np.int16))
    assert next(chunks).max() == 900
    with gate:
        src.put(np.full(1600, 900, dtype=np.int16))
        assert next(chunks).max() == 0
    src.end()
    assert list(chunks) == []
