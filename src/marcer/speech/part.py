"""Speech for one system (the System wires one in, through its `SpeechPorts`): recordings and
the always-on microphone in, the chosen words to the ports, "Did you say …?" when unsure,
every reply spoken (when text to speech is on) with the microphone muted meanwhile.
"""

from __future__ import annotations

import math
import time
from pathlib import Path
from typing import Any, Protocol

from marcer.config import Settings
from marcer.errors import ErrorCode, sentence
from marcer.events import Event, Hypotheses
from marcer.language.interpreter import Interpreter
from marcer.scene.graph import SceneGraph
from marcer.speech.audio import MicGate, read_wav
from marcer.speech.pipeline import Heard, Listener
from marcer.speech.tts import Speaker


class SpeechPorts(Protocol):
    """What speech needs of the system it serves (the System is one)."""

    @property
    def graph(self) -> SceneGraph:
        """The belief whose vocabulary the recogniser expects."""

    @property
    def interpreter(self) -> Interpreter:
        """Tells which hypothesis is interpretable now, without changing its state."""

    def say(self, text: str) -> object:
        """Act on the words chosen from what was heard."""

    def report(self, error: ErrorCode | None, reply: str) -> None:
        """Make an outcome that no utterance carried (an error, or None for a question) and
        tell the person."""

    def submit(self, event: Event) -> None:
        """Queue an event from any thread (the always-on microphone's hypotheses)."""


YES_WORDS = frozenset({"yes", "yeah", "yep", "yup", "sure", "correct", "right", "ok", "okay",
                       "exactly", "i did", "yes i did", "that's right", "that is right"})
"""Answers to "Did you say …?" that mean yes; anything else is taken as no."""
ASK = "Did you say “{}”?"
ASK_AGAIN = "Okay, please say it again."
NOT_CAUGHT = "I did not catch that"
"""The microphone's status line when a woken utterance gave nothing usable."""


class SpeechPart:
    """Speech for one system: recordings and the always-on microphone in, the chosen words
    to its ports, replies spoken with the microphone muted meanwhile."""

    def __init__(self, ports: SpeechPorts, settings: Settings):
        self.ports = ports
        self.settings = settings
        sp = self.settings.speech
        self.gate = MicGate()
        out_dir = sp.tts_dir or (self.settings.data_dir / "speech")
        self.speaker = Speaker(sp.tts, out_dir, self.gate, voice=sp.voice)
        self._listener: Listener | None = None
        self.heard: list[Heard] = []
        """Every utterance addressed to the robot so far."""
        self.recordings = 0
        """How many recordings on_audio has handled, woken or not (the UI reports misses)."""
        self.status = ""
        """What the always-on microphone is doing now, for the UI ("" when it is off)."""
        self.latencies_s: list[float] = []
        """Seconds from the end of speech to the chosen text reaching the language layer,
        per command heard by the always-on microphone."""
        self.asking: str | None = None
        """The text waiting for a yes to "Did you say …?"."""
        self.stream: Any = None
        """The always-on microphone (`stream.ListeningThread`) while it runs."""

    @property
    def listener(self) -> Listener:
        """The wake word and recogniser, built on first use."""
        if self._listener is None:
            self._listener = Listener.for_settings(self.ports.graph, self.settings)
        return self._listener

    def on_audio(self, path: str | Path) -> list[Heard]:
        """Run the pipeline on a WAV file and act on what was understood."""
        self.recordings += 1
        if self.gate.muted:
            return []  # the robot is speaking: never hear itself
        samples = read_wav(path)
        found = self.listener.hear(samples, self.ports.interpreter)
        for heard in found:
            self._act(heard, live=False)
        return found

    def listen(self, source: Any) -> None:
        """Start the always-on microphone on an audio source (call from the tick thread)."""
        from marcer.speech.stream import ListeningThread

        self.listener.refresh(self.ports.graph)
        self.stream = ListeningThread(source, self.listener, self._submit, self)
        self.stream.start()

    def _submit(self, heard: Heard, spoken_at: float) -> None:
        """From the listening thread: hand the hypotheses to the tick."""
        self.ports.submit(Hypotheses(tuple(heard.n_best), tuple(heard.scores), heard.bare,
                                      heard.start_s, heard.end_s, spoken_at,
                                      heard.wake_score))

    def on_hypotheses(self, event: Hypotheses) -> Heard:
        """Decide and act on what the always-on microphone heard (on the tick thread)."""
        heard = Heard(True, heard=event.n_best[0] if event.n_best else "",
                      n_best=list(event.n_best), scores=list(event.scores), bare=event.bare,
                      start_s=event.start_s, end_s=event.end_s, wake_score=event.wake_score)
        self.listener.decide(heard, self.ports.interpreter)
        if not heard.bare:
            self.latencies_s.append(time.monotonic() - event.spoken_at)
        self._act(heard, live=True)
        return heard

    def _act(self, heard: Heard, live: bool) -> None:
        """Act on a decided utterance; `live` ones (the always-on microphone) also set the
        status line."""
        if heard.ignored:
            return
        self.heard.append(heard)
        status = self._respond(heard)
        if live:
            self.status = status

    def _respond(self, heard: Heard) -> str:
        """Say, ask or answer for the utterance; the microphone's status line for it."""
        if heard.bare:
            return f"listening for the command after “{self.listener.wake_word}”"
        if self.asking is not None:
            asked, self.asking = self.asking, None
            if " ".join(heard.heard.lower().strip(" .!,").split()) in YES_WORDS:
                self.ports.say(asked)
                return f"heard: {asked}"
            self._reply(ASK_AGAIN, None)
            return f"heard: {heard.heard}"
        if heard.chosen is None:
            self._reply(sentence(ErrorCode.NOT_UNDERSTOOD), ErrorCode.NOT_UNDERSTOOD)
            return NOT_CAUGHT
        if heard.unsure:
            self.asking = heard.chosen
            self.listener.awake_until = math.inf  # the answer needs no wake word
            self._reply(ASK.format(heard.chosen), None)
            return f"asking: {heard.chosen}?"
        self.ports.say(heard.chosen)
        return f"heard: {heard.chosen}"

    def _reply(self, reply: str, error: ErrorCode | None) -> None:
        self.ports.report(error, reply)

    def speak(self, reply: str) -> None:
        """Speak one reply (nothing when text to speech is off)."""
        self.speaker.speak(reply)

    def close(self) -> None:
        """Stop the always-on microphone, if it runs."""
        if self.stream is not None:
            self.stream.stop()
            self.stream = None
