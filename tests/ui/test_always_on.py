"""The always-on microphone end to end: Chromium's fake microphone plays two commands with
chatter between them, the page streams it to `marcer demo --mic`'s server, and only the
commands move the robot. "hey fetch" runs straight into each command (no pause). And the
stream itself: a page whose thread stalls loses none of what its microphone heard."""

from __future__ import annotations

import http.server
import shutil
import threading
import time
from collections.abc import Iterator
from pathlib import Path
from types import SimpleNamespace
from typing import Any

import numpy as np
import pytest

from marcer.language.interpreter import Interpreter
from marcer.scene.graph import SceneGraph
from marcer.scene.spec import load_scene
from marcer.speech.audio import SAMPLE_RATE, read_wav, resample, write_wav
from marcer.speech.part import NOT_CAUGHT
from marcer.speech.tts import synthesize
from marcer.system import System
from tests.conftest import SCENES

playwright_api = pytest.importorskip("playwright.sync_api")
pytestmark = [pytest.mark.slow,
              pytest.mark.skipif(not Path("/usr/bin/chromium").exists(),
                                 reason="Debian chromium is not installed"),
              pytest.mark.skipif(shutil.which("espeak-ng") is None,
                                 reason="espeak-ng is not installed")]

from marcer.speech.stream import QueueSource  # noqa: E402
from marcer.ui.harness import (  # noqa: E402
    BackgroundDemo,
    fake_microphone_args,
    free_port,
    launch_chromium,
)
from marcer.ui.panels import ConversationPanel  # noqa: E402
from tests.ui.test_microphone import FakeSystem  # noqa: E402

FIRST = "hey fetch put the green block on the table"
SECOND = "hey fetch put the blue block on the table"
CHATTER = ["the weather is nice today, I think we should go outside",
           "my dog loves to fetch the ball in the park",
           "we need to buy milk, bread and some apples"]
"""From the frozen chatter set: one says "fetch"."""
LOAD_S = 90.0


def meaning(text: str | None) -> dict[str, Any] | None:
    """What the words ask of the robot in the scene as it starts (the intent, as JSON)."""
    if text is None:
        return None
    said = Interpreter(SceneGraph(load_scene(SCENES / "blocks.yaml"))).interpret(text)
    return None if said.intent is None else said.intent.to_json()


def stream_wav(folder: Path) -> Path:
    """Silence, the first command, chatter, the second command, silence: 48 kHz."""
    def said(text: str) -> np.ndarray:
        return read_wav(synthesize(text, folder / f"{abs(hash(text))}.wav"))

    def quiet(s: float) -> np.ndarray:
        return np.zeros(int(s * SAMPLE_RATE), np.int16)
    parts = [quiet(1.0), said(FIRST), quiet(1.5)]
    for c in CHATTER:
        parts += [said(c), quiet(1.0)]
    parts += [said(SECOND), quiet(2.0)]
    samples = np.concatenate(parts)
    return write_wav(folder / "stream.wav", resample(samples, SAMPLE_RATE, 48000), 48000)


@pytest.fixture(scope="module")
def demo(tmp_path_factory: pytest.TempPathFactory) -> Iterator[BackgroundDemo]:
    spec = load_scene(SCENES / "blocks.yaml")
    with BackgroundDemo(spec, tmp_path_factory.mktemp("ui-data"), speed=3.0,
                        mic="browser") as d:
        yield d


def wait_for(demo: BackgroundDemo, cond: Any, timeout_s: float, what: str) -> None:
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        if demo.call(cond):
            return
        time.sleep(0.3)
    state = demo.call(lambda s: ([h.to_json() for h in s.speech.heard], s.replies[-4:],
                                 s.speech.status))
    raise AssertionError(f"timed out waiting for {what}: {state}")


# Issue 19, measured 2026-12-23 with the server's received audio saved: two losses in our
# code were fixed (ui/microphone.py): a ScriptProcessor on the page's thread lost 2 s of the
# first command while software WebGL stalled that thread 2.9 s, and uploads finished in a
# burst after a 1.4 s stall were read as the newest. Chromium's capture of its fake
# microphone still skips 10-90 ms of audio when the 2-core machine is short of CPU, and
# Whisper then may hear "put a green block on the table" or "put down the green block on
# the table": the same command. This test was an xfail while it compared spellings; it now
# compares meanings (2026-12-24: of 4 runs alone with the spelling compared, 2 failed on
# it alone, as above; with meanings, 3 of 3 alone and 4 of 4 with 2, 4, 6 and 6 busy
# processes beside it, at load up to 10, carried out both commands; one took 6.2 s from
# speech to intent, which is the benchmark's to measure, not this test's).
def test_commands_heard_from_the_page_are_carried_out_and_chatter_does_nothing(
        demo: BackgroundDemo, tmp_path: Path) -> None:
    wav = stream_wav(tmp_path)
    seconds = len(read_wav(wav)) / SAMPLE_RATE
    with playwright_api.sync_playwright() as pw:
        browser = launch_chromium(pw, fake_microphone_args(wav))
        page = browser.new_page()
        page.set_default_timeout(LOAD_S * 1000)
        page.goto(demo.url)
        page.locator("#marcer-mic", has_text="Start listening").click()
        page.wait_for_function("() => window.marcerMic && marcerMic.state() === 'on'")
        # The whole recording streams (plus time to hear and carry out the last command).
        def both_done(s: System) -> bool:
            r = s.relations()
            return r.on("green block", "table") and r.on("blue block", "table") and \
                not s.dispatcher.busy
        wait_for(demo, both_done, seconds + 120, "both commands to be carried out")
        assert page.evaluate("marcerMic.sent()") >= int(seconds / 0.3)
        page.locator("#marcer-mic").click()
        page.wait_for_function("() => marcerMic.state() === 'off'")
        browser.close()
    heard = demo.call(lambda s: [(h.chosen, h.error) for h in s.speech.heard])
    # Each command once, in order, and nothing else acted on. Compared by what the words
    # mean, not their spelling: the robot is asked to act, and "put down the green block on
    # the table" (heard in a run with nothing else of ours running) is the same command.
    assert [error for _, error in heard] == [None, None], heard
    assert [meaning(chosen) for chosen, _ in heard] == [meaning(FIRST), meaning(SECOND)], heard
    replies = demo.call(lambda s: list(s.replies))
    assert not any(NOT_CAUGHT in r or "did not understand" in r for r in replies), replies
    r = demo.call(lambda s: s.relations())
    assert r.on("yellow block", "table") and r.on("red block", "table")
    assert demo.call(lambda s: s.speech.latencies_s)  # measured (`marcer bench speech` times it)


TONES = 8
TONE_S = 0.4
"""The stall test's microphone: TONES tone bursts of TONE_S, TONE_S of silence after each."""


def pitch_hz(k: int) -> float:
    """Burst k's pitch: 60 Hz apart, so each burst is known by it wherever it lands."""
    return 300.0 + 60.0 * k


def tone_bursts_wav(folder: Path) -> Path:
    """Half a second of silence, then the bursts, then a second: 48 kHz."""
    rate = 48000
    t = np.arange(int(TONE_S * rate)) / rate
    parts = [np.zeros(rate // 2)]
    for k in range(TONES):
        parts += [8000 * np.sin(2 * np.pi * pitch_hz(k) * t), np.zeros(int(TONE_S * rate))]
    parts.append(np.zeros(rate))
    return write_wav(folder / "tones.wav", np.concatenate(parts).astype(np.int16), rate)


def seconds_of_each_pitch(samples: np.ndarray) -> list[float]:
    """How long (s) each burst's pitch is heard: the loud 64 ms frames (32 ms apart) whose
    strongest frequency is within 20 Hz of it. Chromium's fake device skips 10 ms buffers
    when CPU is short; that shortens a burst a little, a lost block (256 ms) or a stall's
    worth a lot, and a chunk taken twice doubles it."""
    n, hop = 1024, 512
    starts = range(0, len(samples) - n, hop)
    frames = np.stack([samples[i:i + n] for i in starts]).astype(np.float64)
    loud = np.sqrt((frames ** 2).mean(axis=1)) > 1000
    spectrum = np.abs(np.fft.rfft(frames * np.hanning(n), axis=1))
    peak_hz = np.argmax(spectrum, axis=1) * SAMPLE_RATE / n
    return [float(np.count_nonzero(loud & (np.abs(peak_hz - pitch_hz(k)) <= 20.0))) * hop
            / SAMPLE_RATE for k in range(TONES)]


class SlowAnswer(http.server.BaseHTTPRequestHandler):
    """Answers after STALL_S: a synchronous request to it blocks the page's thread without
    using the CPU (a busy loop would also starve Chromium's fake capture device)."""

    def do_GET(self) -> None:  # noqa: N802 (the handler's name)
        time.sleep(STALL_S)
        self.send_response(200)
        self.send_header("Access-Control-Allow-Origin", "*")
        self.end_headers()

    def log_message(self, *_: object) -> None:
        """Quiet."""


STALL_S = 2.0


def test_a_stalled_page_loses_none_of_the_stream(tmp_path: Path) -> None:
    """The page's thread blocked for STALL_S in the middle of the bursts (software WebGL
    blocked it 1.4-2.9 s on a loaded machine): every burst still reaches the live stream,
    whole and once (a ScriptProcessor lost what it heard meanwhile)."""
    import viser

    wav = tone_bursts_wav(tmp_path)
    server = viser.ViserServer(host="127.0.0.1", port=free_port(), verbose=False)
    slow = http.server.ThreadingHTTPServer(("127.0.0.1", 0), SlowAnswer)
    threading.Thread(target=slow.serve_forever, daemon=True).start()
    system: Any = FakeSystem()
    source = QueueSource()
    system.speech.stream = SimpleNamespace(source=source)
    panel = ConversationPanel(server, system, always_on=True)
    try:
        with playwright_api.sync_playwright() as pw:
            browser = launch_chromium(pw, fake_microphone_args(wav))
            page = browser.new_page()
            page.set_default_timeout(LOAD_S * 1000)
            page.goto(f"http://127.0.0.1:{server.get_port()}")
            page.locator("#marcer-mic", has_text="Start listening").click()
            page.wait_for_function("() => window.marcerMic && marcerMic.state() === 'on'")
            time.sleep(1.5)
            page.evaluate("url => { const x = new XMLHttpRequest(); x.open('GET', url, false);"
                          " try { x.send(); } catch (e) {} }",
                          f"http://127.0.0.1:{slow.server_address[1]}/")
            end = time.monotonic() + 60
            while panel.cursor.have < 9.5 * SAMPLE_RATE and time.monotonic() < end:
                time.sleep(0.2)
            tap = page.evaluate("marcerMic.tap()")
            page.locator("#marcer-mic").click()
            page.wait_for_function("() => marcerMic.state() === 'off'")
            lost = page.evaluate("marcerMic.lost()")
            browser.close()
    finally:
        server.stop()
        slow.shutdown()
    source.end()
    heard = seconds_of_each_pitch(np.concatenate(list(source.chunks())))
    assert tap == "worklet", tap
    assert lost == 0 and panel.cursor.lost == 0
    assert all(0.2 <= secs <= 0.75 for secs in heard), heard  # every burst once: ~0.45 s
