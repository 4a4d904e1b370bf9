"""Recordings from the browser, checked on the server before speech sees them (no browser)."""

from __future__ import annotations

import io
import wave
from collections.abc import Iterator
from pathlib import Path
from types import SimpleNamespace
from typing import Any

import numpy as np
import pytest
import viser

from marcer.config import Settings
from marcer.events import Audio
from marcer.speech.audio import read_wav
from marcer.ui.harness import free_port
from marcer.ui.microphone import (
    MAX_BYTES,
    MIC_FILENAME,
    UPLOAD_LABEL,
    check_recording,
    push_to_talk_html,
)
from marcer.ui.panels import ConversationPanel


def wav_bytes(seconds: float, rate: int = 16000, channels: int = 1, width: int = 2) -> bytes:
    """A tone as WAV bytes."""
    n = int(seconds * rate)
    tone = (8000 * np.sin(np.arange(n) * 2 * np.pi * 440 / rate)).astype("<i2")
    raw = np.repeat(tone, channels).tobytes() if width == 2 else bytes(n * channels * width)
    buf = io.BytesIO()
    with wave.open(buf, "wb") as w:
        w.setnchannels(channels)
        w.setsampwidth(width)
        w.setframerate(rate)
        w.writeframes(raw)
    return buf.getvalue()


class FakeSystem:
    """The few System members the conversation panel reads and writes."""

    def __init__(self) -> None:
        self.events: list[object] = []
        self.replies: list[str] = []
        self.feedback: list[object] = []
        self.dispatcher = SimpleNamespace(state="IDLE")
        self.outcome = SimpleNamespace(error=None, reply="")
        self.speech = SimpleNamespace(heard=[], recordings=0, status="", stream=None)
        self.settings = Settings(wake_word="hey fetch")

    def submit(self, event: object) -> None:
        self.events.append(event)


@pytest.fixture(scope="module")
def server() -> Iterator[viser.ViserServer]:
    s = viser.ViserServer(host="127.0.0.1", port=free_port(), verbose=False)
    yield s
    s.stop()


@pytest.fixture
def panel(server: viser.ViserServer) -> ConversationPanel:
    return ConversationPanel(server, FakeSystem())  # type: ignore[arg-type]


def test_a_good_recording_is_accepted_at_any_rate() -> None:
    for rate, channels in ((16000, 1), (48000, 2), (44100, 1)):
        check = check_recording(wav_bytes(1.5, rate, channels))
        assert check.ok, check.problem
        assert check.seconds == pytest.approx(1.5, abs=0.01)


@pytest.mark.parametrize(("data", "phrase"), [
    (b"", "not a readable"),
    (b"hello, this is not audio at all", "not a readable"),
    (wav_bytes(1.0)[:30], "not a readable"),
    (wav_bytes(1.0, width=3), "not supported"),
    (wav_bytes(1.0, rate=4000), "not supported"),
    (wav_bytes(0.2), "too short"),
    (wav_bytes(31.0, rate=8000), "too long"),
    (b"RIFF" + bytes(MAX_BYTES), "too large"),
])
def test_bad_recordings_are_refused_with_a_reason(data: bytes, phrase: str) -> None:
    check = check_recording(data)
    assert not check.ok and check.problem is not None and phrase in check.problem


def test_bad_bytes_show_an_error_line_and_reach_no_one(panel: ConversationPanel) -> None:
    system: Any = panel.system
    assert not panel.hear(b"\x00garbage", MIC_FILENAME)
    panel.sync()
    assert system.events == []
    assert panel.error.content.startswith("**Recording not used:** it is not a readable")
    assert "from the microphone" in panel.log[-1] and "not used" in panel.log[-1]


def test_oversize_upload_is_refused_before_parsing(panel: ConversationPanel) -> None:
    assert not panel.hear(b"RIFF" + bytes(MAX_BYTES + 1), "big.wav")
    panel.sync()
    assert panel.system.events == []  # type: ignore[attr-defined]
    assert "too large" in panel.error.content


def test_a_good_recording_becomes_an_audio_event(panel: ConversationPanel) -> None:
    system: Any = panel.system
    panel.hear(b"junk")
    assert panel.hear(wav_bytes(2.0, 48000), MIC_FILENAME)
    panel.sync()
    assert panel.error.content == ""  # a good recording clears the last refusal
    (event,) = system.events
    assert isinstance(event, Audio)
    assert len(read_wav(event.path)) == 32000  # resampled to 16 kHz on reading
    Path(event.path).unlink()
    assert panel.log[-1] == "**You:** (from the microphone, 2.0 s)"


def test_heard_text_and_misses_reach_the_log(panel: ConversationPanel) -> None:
    system: Any = panel.system
    system.speech.heard.append(SimpleNamespace(heard="stack the red block on the blue block"))
    system.speech.recordings = 1
    panel.sync()
    assert "**Heard:** stack the red block on the blue block" in panel.conversation.content
    system.speech.recordings = 2
    panel.sync()
    assert "No command heard: start with “hey fetch”" in panel.log[-1]
    system.speech.heard.append(SimpleNamespace(heard="", bare=True))
    panel.sync()
    assert panel.log[-1] == "**Heard:** “hey fetch”, listening for the command"


def test_the_button_finds_the_upload_input_and_runs_no_script_tag() -> None:
    page = push_to_talk_html()
    assert "<script" not in page
    assert "Hold to talk" in page and "onpointerdown=" in page
    assert repr(UPLOAD_LABEL).replace("'", "&#x27;") in page


def test_the_always_on_toggle_runs_no_script_tag_and_hides_upload_notices() -> None:
    from marcer.ui.microphone import STREAM_FILENAME, always_on_html

    page = always_on_html("hey fetch")
    assert "<script" not in page and "Start listening" in page and "onclick=" in page
    assert repr(STREAM_FILENAME).replace("'", "&#x27;") in page
    assert "body.marcer-streaming .mantine-Notifications-root{display:none}" in page


def test_stream_chunks_are_checked_and_reach_the_live_stream(panel: ConversationPanel) -> None:
    from marcer.speech.audio import MicGate
    from marcer.speech.stream import QueueSource
    from marcer.ui.microphone import STREAM_FILENAME, stream_chunk

    assert isinstance(stream_chunk(b"junk"), str)
    assert "not supported" in str(stream_chunk(wav_bytes(0.25, channels=2)))
    system: Any = panel.system
    assert not panel.stream(wav_bytes(0.25))  # the stream is off
    assert "not on" in panel.notice
    source = QueueSource(MicGate())
    system.speech.stream = SimpleNamespace(source=source)
    assert panel.stream(wav_bytes(0.25, rate=48000))
    (chunk,) = [next(source.chunks())]
    assert len(chunk) == 4000 and chunk.dtype == np.int16  # resampled to 16 kHz
    assert system.events == []  # chunks feed the stream, never an Audio event
    assert STREAM_FILENAME != MIC_FILENAME


def test_the_microphone_status_line_follows_speech(panel: ConversationPanel) -> None:
    system: Any = panel.system
    system.speech.status = "listening"
    panel.sync()
    assert panel.microphone.content == "**Microphone:** listening"
