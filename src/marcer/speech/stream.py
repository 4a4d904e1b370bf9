"""The always-on microphone: a background thread reads an audio source, cuts utterances as
they end (voice activity) and hands each one addressed to the robot on, as it is heard.

The thread only recognises: it reads no conversation state and touches nothing of the
System; what it heard goes to a callback (the System's speech part submits it as a
`Hypotheses` event, decided on the tick). While the robot speaks the source delivers
silence (the mic gate), so the robot never hears itself.
"""

from __future__ import annotations

import logging
import queue
import threading
import time
from collections.abc import Callable, Iterator
from typing import Protocol

import numpy as np

from marcer.speech.audio import SAMPLE_RATE, AudioSource, MicGate, NoAudioDevice, Samples
from marcer.speech.pipeline import Heard, Hearing, Listener
from marcer.speech.vad import Utterance

log = logging.getLogger("marcer.speech")

LISTENING = "listening"
"""The status line while the microphone waits for the wake word."""
HEARING = "hearing…"
"""The status line while someone speaks."""


class Status(Protocol):
    """Where the thread writes what it is doing (the System's speech part)."""

    status: str


class QueueSource(AudioSource):
    """Chunks pushed from another thread (the browser's microphone, over the websocket)."""

    def __init__(self, gate: MicGate | None = None):
        super().__init__(gate)
        self._queue: queue.Queue[Samples | None] = queue.Queue(maxsize=600)

    def put(self, chunk: Samples) -> None:
        """Add samples (16 kHz mono int16); dropped when the listener is a minute behind."""
        try:
            self._queue.put_nowait(np.asarray(chunk, dtype=np.int16))
        except queue.Full:
            log.warning("microphone stream: the listener is behind; %d samples dropped",
                        len(chunk))

    def end(self) -> None:
        """No more samples: the stream ends once the queue is read."""
        self._queue.put(None)

    def _read(self, n: int) -> Iterator[Samples]:
        while True:
            chunk = self._queue.get()
            if chunk is None:
                return
            yield chunk


class ListeningThread(threading.Thread):
    """Reads a source until stopped: every utterance addressed to the robot goes to on_heard
    with the time.monotonic() at which its speech ended."""

    def __init__(self, source: AudioSource, listener: Listener,
                 on_heard: Callable[[Heard, float], None], status: Status | None = None):
        super().__init__(name="marcer-microphone", daemon=True)
        self.source = source
        self.listener = listener
        self.on_heard = on_heard
        self.status = status
        self.failure: NoAudioDevice | None = None
        """Why the microphone stopped, when it failed."""
        self._halt = threading.Event()

    def stop(self, timeout_s: float = 5.0) -> None:
        """Stop reading and wait for the thread."""
        self._halt.set()
        if isinstance(self.source, QueueSource):
            self.source.end()
        if self.is_alive() and threading.current_thread() is not self:
            self.join(timeout_s)

    def run(self) -> None:
        """Feed every chunk to the segmenter; recognise each utterance as it ends."""
        seg = self.listener.segmenter
        seg.reset()
        hearing = Hearing(self.listener)
        self._show(LISTENING)
        try:
            for chunk in self.source.chunks(0.032):
                if self._halt.is_set():
                    break
                for utt in seg.feed(chunk):
                    # When the segmenter decided, its position was "now" (a live source).
                    behind_s = (seg.position - utt.speech_end) / SAMPLE_RATE
                    self._hear(hearing, utt, time.monotonic() - behind_s)
                self._show(HEARING if seg.in_speech else LISTENING)
        except NoAudioDevice as exc:
            self.failure = exc
            log.error("%s (%s); the microphone stops", exc.failure.sentence, exc)
            self._show(f"microphone stopped: {exc}")

    def _hear(self, hearing: Hearing, utt: Utterance, spoken_at: float) -> None:
        try:
            result = hearing.on_utterance(utt)
        except Exception:  # a recogniser fault must not end always-on listening
            log.exception("speech recognition failed on one utterance")
            return
        if result is not None and result[0] is not None:
            self.on_heard(result[0], spoken_at)

    def _show(self, text: str) -> None:
        if self.status is None:
            return
        current = self.status.status
        # A result line ("heard: …") stays until the next utterance starts.
        if text == LISTENING and current not in ("", HEARING):
            return
        self.status.status = text
