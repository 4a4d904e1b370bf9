"""The pipeline on real synthesised audio: wake word with or without a pause, a bare wake
word, n-best choice, confidence, rejection, both backends."""

from __future__ import annotations

import math

import numpy as np
import pytest

from marcer.errors import ErrorCode
from marcer.language.interpreter import Interpreter
from marcer.scene.graph import SceneGraph
from marcer.scene.spec import load_scene
from marcer.speech.audio import SAMPLE_RATE, read_wav
from marcer.speech.pipeline import Heard, Listener
from tests.conftest import SCENES
from tests.speech.conftest import needs_espeak


def quiet(seconds: float) -> np.ndarray:
    return np.zeros(int(seconds * SAMPLE_RATE), dtype=np.int16)


@pytest.fixture(scope="module")
def listener() -> Listener:
    return Listener(SceneGraph(load_scene(SCENES / "blocks.yaml")))


def literals(listener: Listener, text: str | None) -> object:
    assert text is not None
    intent = Interpreter(listener.graph).interpret(text).intent
    assert intent is not None
    return intent.to_json()["literals"]


@needs_espeak
@pytest.mark.parametrize("said", ["hey fetch, stack the red block on the blue block",
                                  "hey fetch stack the red block on the blue block"])
def test_a_command_after_the_wake_word_is_understood_with_or_without_a_pause(listener, speak,
                                                                             said):
    (found,) = listener.hear(read_wav(speak(said)))
    assert found.woke and found.error is None and not found.unsure
    assert found.wake_score > listener.confidence.wake
    assert literals(listener, found.chosen) == [["on", "red block", "blue block"]]


@needs_espeak
def test_speech_without_the_wake_word_is_ignored(listener, speak):
    audio = read_wav(speak("the weather is nice today, I think we should go outside"))
    assert listener.hear(audio) == []


@needs_espeak
def test_chatter_after_a_sure_wake_word_is_not_understood(listener, speak):
    (found,) = listener.hear(read_wav(
        speak("hey fetch, my grandmother knitted a purple scarf for the winter")))
    assert found.chosen is None and not found.ignored
    assert found.error is not None and found.error.code is ErrorCode.NOT_UNDERSTOOD


@needs_espeak
def test_a_bare_wake_word_opens_the_next_utterance(listener, speak):
    x = np.concatenate([read_wav(speak("hey fetch")), quiet(1.5),
                        read_wav(speak("pick up the yellow block")), quiet(1.0),
                        read_wav(speak("pick up the blue block"))])
    found = listener.hear(x)
    # The window closes with the command it opened: the next sentence needs a wake word.
    assert [h.bare for h in found] == [True, False]
    assert literals(listener, found[1].chosen) == [["holding", "yellow block"]]


def test_silence_is_nothing(listener):
    assert listener.hear(np.zeros(16000, dtype=np.int16)) == []


def decided(listener: Listener, texts: list[str], scores: list[float],
            wake: float = -2.0) -> Heard:
    heard = Heard(True, n_best=texts, scores=scores, wake_score=wake)
    return listener.decide(heard, Interpreter(listener.graph))


def test_the_first_usable_hypothesis_wins(listener):
    h = decided(listener, ["stack the rent block on the blue blog", "stack the red block on "
                           "the blue block"], [-0.3, -0.35])
    assert h.chosen == "stack the red block on the blue block" and not h.unsure


def test_an_unsure_hearing_is_asked_about_and_a_weak_one_rejected(listener):
    assert decided(listener, ["pick up the yellow block"], [-0.6]).unsure
    rejected = decided(listener, ["pick up the yellow block"], [-1.2])
    assert rejected.chosen is None and rejected.error is not None


def test_an_unknown_thing_is_said_back_only_after_a_sure_wake_word(listener):
    assert decided(listener, ["pick up the spoon"], [-0.2], wake=-2.0).chosen == \
        "pick up the spoon"
    weak = decided(listener, ["pick up the spoon"], [-0.2], wake=-6.0)
    assert weak.chosen is None and weak.ignored


def test_rules_can_be_confirmed_first():
    from dataclasses import replace

    lis = Listener(SceneGraph(load_scene(SCENES / "kitchen.yaml")))
    lis.confidence = replace(lis.confidence, confirm_rules=True)
    h = decided(lis, ["when the cheezit is in zone 1 move it to the top shelf"], [-0.1])
    assert h.chosen is not None and h.unsure
    assert not decided(lis, ["pick up the mustard"], [-0.1]).unsure


def test_every_threshold_comes_from_its_own_speech_setting():
    from dataclasses import fields

    from marcer.config import SpeechSettings
    from marcer.speech.pipeline import Confidence

    assert set(Confidence.SETTINGS) == {f.name for f in fields(Confidence)}
    # Distinct values, so a field read from another's setting shows.
    values = {key: -1.0 - i for i, key in enumerate(Confidence.SETTINGS.values())
              if key != "confirm_rules"}
    got = Confidence.of(SpeechSettings(**values, confirm_rules=True))
    for name, key in Confidence.SETTINGS.items():
        assert getattr(got, name) == (True if key == "confirm_rules" else values[key]), name


def test_grammar_follows_a_scene_change():
    lis = Listener(SceneGraph(load_scene(SCENES / "blocks.yaml")), backend="pocketsphinx")
    lis.refresh(SceneGraph(load_scene(SCENES / "kitchen.yaml")))
    assert "cheezit" in lis.asr._grammar  # noqa: SLF001


@needs_espeak
@pytest.mark.slow
def test_the_grammar_backend_hears_a_wake_word_before_a_pause(speak):
    lis = Listener(SceneGraph(load_scene(SCENES / "blocks.yaml")), backend="pocketsphinx")
    (found,) = lis.hear(read_wav(speak("hey fetch, pick up the yellow block")))
    assert found.chosen == "pick up the yellow block" and math.isnan(found.wake_score)
    assert lis.hear(read_wav(speak("the weather is nice today, I think we should go "
                                   "outside"))) == []


@needs_espeak
@pytest.mark.slow
def test_with_both_backends_the_understood_hypothesis_wins(speak):
    lis = Listener(SceneGraph(load_scene(SCENES / "blocks.yaml")),
                   backend="whisper,pocketsphinx")
    (found,) = lis.hear(read_wav(speak("hey fetch, pick up the yellow block",
                                       voice="en-us+f2")))
    assert found.chosen == "pick up the yellow block"
    assert len(found.n_best) > 1  # hypotheses of both backends
