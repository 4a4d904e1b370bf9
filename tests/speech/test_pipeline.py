"""The pipeline on real synthesised audio: wake word, n-best, best interpretable, rejection."""

from __future__ import annotations

import numpy as np
import pytest

from marcer.errors import ErrorCode
from marcer.language.interpreter import Interpreter
from marcer.scene.graph import SceneGraph
from marcer.scene.spec import load_scene
from marcer.speech.audio import read_wav
from marcer.speech.pipeline import Listener
from tests.conftest import SCENES
from tests.speech.conftest import needs_espeak

pytestmark = needs_espeak


@pytest.fixture(scope="module")
def listener() -> Listener:
    return Listener(SceneGraph(load_scene(SCENES / "blocks.yaml")))


def test_command_after_the_wake_word_is_understood(listener, speak):
    found = listener.hear(read_wav(speak("hey fetch, stack the red block on the blue block")))
    assert len(found) == 1 and found[0].woke and found[0].error is None
    assert found[0].chosen is not None
    intent = Interpreter(listener.graph).interpret(found[0].chosen).intent
    assert intent is not None and intent.to_json()["literals"] == [
        ["on", "red block", "blue block"]]


def test_speech_without_the_wake_word_is_ignored(listener, speak):
    audio = read_wav(speak("the weather is nice today, I think we should go outside"))
    assert listener.hear(audio) == []


def test_chatter_after_the_wake_word_is_not_understood(listener, speak):
    found = listener.hear(read_wav(
        speak("hey fetch, my grandmother knitted a purple scarf for the winter")))
    assert len(found) == 1 and found[0].chosen is None
    assert found[0].error is not None and found[0].error.code is ErrorCode.NOT_UNDERSTOOD


def test_silence_is_nothing(listener):
    assert listener.hear(np.zeros(16000, dtype=np.int16)) == []


def test_grammar_follows_a_scene_change(listener):
    kitchen = SceneGraph(load_scene(SCENES / "kitchen.yaml"))
    listener.refresh(kitchen)
    try:
        assert "cheezit" in listener.asr._grammar  # noqa: SLF001
    finally:
        listener.refresh(SceneGraph(load_scene(SCENES / "blocks.yaml")))


@pytest.mark.slow
def test_whisper_backend_hears_the_command(speak):
    pytest.importorskip("faster_whisper")
    lis = Listener(SceneGraph(load_scene(SCENES / "blocks.yaml")), backend="whisper")
    found = lis.hear(read_wav(speak("hey fetch, stack the red block on the blue block",
                                    voice="en-us+f2")))
    assert found and found[0].chosen == "stack the red block on the blue block"
