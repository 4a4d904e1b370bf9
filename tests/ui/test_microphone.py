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
from marcer.ui.mic_page import push_to_talk_html
from marcer.ui.microphone import (
    MAX_BYTES,
    MIC_FILENAME,
    UPLOAD_LABEL,
    check_recording,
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
    from marcer.ui.mic_page import always_on_html
    from marcer.ui.microphone import ACK_ID, STREAM_PREFIX

    page = always_on_html("hey fetch")
    assert "<script" not in page and "Start listening" in page and "onclick=" in page
    assert repr(STREAM_PREFIX).replace("'", "&#x27;") in page
    assert repr(ACK_ID).replace("'", "&#x27;") in page
    assert "AudioWorkletProcessor" in page  # captured off the page's main thread
    assert "body.marcer-streaming .mantine-Notifications-root{display:none}" in page


def test_stream_chunks_are_checked_and_reach_the_live_stream(panel: ConversationPanel) -> None:
    from marcer.speech.audio import MicGate
    from marcer.speech.stream import QueueSource
    from marcer.ui.microphone import ACK_ID, stream_chunk, stream_name

    assert isinstance(stream_chunk(b"junk"), str)
    assert "not supported" in str(stream_chunk(wav_bytes(0.25, channels=2)))
    system: Any = panel.system
    assert not panel.stream(stream_name("a1", 0), wav_bytes(0.25))  # the stream is off
    assert "not on" in panel.notice
    source = QueueSource(MicGate())
    system.speech.stream = SimpleNamespace(source=source)
    assert not panel.stream("microphone-stream.wav", wav_bytes(0.25))  # no stream position
    assert "name" in panel.notice
    assert panel.stream(stream_name("a1", 0), wav_bytes(0.25, rate=48000))
    (chunk,) = [next(source.chunks())]
    assert len(chunk) == 4000 and chunk.dtype == np.int16  # resampled to 16 kHz
    assert system.events == []  # chunks feed the stream, never an Audio event
    assert f'id="{ACK_ID}" data-stream="a1" data-have="12000"' in panel.stream_ack.content
    assert not stream_name("a1", 0).startswith(MIC_FILENAME)


def samples_of(chunks: list[np.ndarray]) -> np.ndarray:
    """The chunks joined."""
    return np.concatenate(chunks) if chunks else np.zeros(0, np.int16)


def test_the_stream_takes_every_sample_once_when_chunks_are_resent_or_overlap() -> None:
    from marcer.ui.microphone import StreamCursor

    stream = np.arange(10_000, dtype=np.int16)
    cursor = StreamCursor()
    taken = [cursor.take("s1", 0, stream[:4096]),
             cursor.take("s1", 0, stream[:4096]),  # sent again: nothing new
             cursor.take("s1", 2048, stream[2048:8192]),  # kept since the last ack
             cursor.take("s1", 8192, stream[8192:])]
    assert np.array_equal(samples_of(taken), stream) and cursor.lost == 0
    assert cursor.have == len(stream)
    gap = cursor.take("s1", 12_000, stream[:100])  # the page gave up 2000 samples
    assert len(gap) == 100 and cursor.lost == 2000 and cursor.have == 12_100
    restart = cursor.take("s2", 0, stream[:10])  # a new stream starts afresh
    assert len(restart) == 10 and cursor.have == 10 and cursor.lost == 0


def test_chunks_from_concurrent_callbacks_reach_the_stream_once_in_order(
        panel: ConversationPanel) -> None:
    """viser runs upload callbacks on a thread pool: chunks sent again (with what came
    since) while an earlier one waits, taken by several threads at once, still give the
    stream once, in order."""
    from concurrent.futures import ThreadPoolExecutor

    from marcer.speech.audio import MicGate
    from marcer.speech.stream import QueueSource
    from marcer.ui.microphone import stream_name

    system: Any = panel.system
    source = QueueSource(MicGate())
    system.speech.stream = SimpleNamespace(source=source)
    stream = (np.random.default_rng(3).normal(0, 3000, 16000 * 4)).astype("<i2")

    def wav_of(first: int, last: int) -> bytes:
        buf = io.BytesIO()
        with wave.open(buf, "wb") as w:
            w.setnchannels(1)
            w.setsampwidth(2)
            w.setframerate(16000)
            w.writeframes(stream[first:last].tobytes())
        return buf.getvalue()
    # Each chunk starts where the last acknowledgement said, as the page sends them.
    for first, last in [(0, 4096), (0, 8192), (4096, 12288), (12288, 40000)]:
        assert panel.stream(stream_name("z9", first), wav_of(first, last))
    # Then one waits, and the page sends it again with more, and again: all at once.
    with ThreadPoolExecutor(4) as pool:
        done = [pool.submit(panel.stream, stream_name("z9", 40000), wav_of(40000, end))
                for end in (44096, 52000, 64000, 48192)]
        assert all(f.result() for f in done)
    source.end()
    assert np.array_equal(samples_of(list(source.chunks())), stream)


def test_the_microphone_status_line_follows_speech(panel: ConversationPanel) -> None:
    system: Any = panel.system
    system.speech.status = "listening"
    panel.sync()
    assert panel.microphone.content == "**Microphone:** listening"
