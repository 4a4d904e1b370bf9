"""The speech node: the person's words onto /user_input/speech, replies spoken back.

Input is the microphone (wake word, then speech to text with the scene's grammar), WAV files
(the same pipeline), or typed lines. It can run on another host than everything else: it
needs only the master and the latched scene (for the grammar; typed lines need not even that).
"""

from __future__ import annotations

from collections import deque
from pathlib import Path
from typing import Any

from marcer.config import Settings
from marcer.language.interpreter import Interpreter
from marcer.language.rulegen import draft_rule
from marcer.ros import names
from marcer.ros.env import rospy
from marcer.ros.mirror import GraphMirror
from marcer.ros.node import Part
from marcer.ros.wire import Awaited, JsonPublisher, subscribe
from marcer.speech.audio import Microphone, NoAudioDevice, read_wav
from marcer.speech.tts import Speaker


class SpeechInputPart(Part):
    """Publishes what was said; speaks what the rule generator answers."""

    name = "speech"
    rate_hz = 10.0

    def __init__(self, settings: Settings | None = None, texts: list[str] | None = None,
                 wavs: list[Path] | None = None, microphone: bool = False,
                 mic_seconds: float = 8.0):
        self.settings = settings or Settings()
        self.texts: deque[str] = deque(texts or [])
        self.wavs: deque[Path] = deque(wavs or [])
        self.microphone, self.mic_seconds = microphone, mic_seconds
        self.speaker = Speaker(self.settings.speech.tts, self.settings.speech.tts_dir,
                               voice=self.settings.speech.voice)
        self.mirror = GraphMirror()
        self._listener: Any = None
        self.listened: Awaited | None = None
        self.replies: list[str] = []

    def start(self) -> None:
        """The input topic, and replies to speak."""
        self.pub = JsonPublisher(names.USER_INPUT, "user_input")
        self.listened = Awaited(f"a subscriber to {names.USER_INPUT} (the rule_generator node)",
                                self.pub.subscribed)
        subscribe(names.USER_OUTPUT, "reply", self._on_reply)
        if self.wavs or self.microphone:
            self.mirror.start()

    def _on_reply(self, d: dict[str, Any]) -> None:
        text = str(d["text"])
        self.replies.append(text)
        rospy.loginfo("robot: %s", text)
        self.speaker.speak(text)

    def step(self, dt: float) -> None:
        """Send typed lines, then recordings, then listen to the microphone."""
        if not (self.texts or self.wavs or self.microphone):
            return
        assert self.listened is not None
        if not self.listened():
            return
        if self.texts:
            self.send(self.texts.popleft(), "text")
            return
        listener = self._ensure_listener()
        if listener is None:
            return
        if self.wavs:
            path = self.wavs.popleft()
            try:
                samples = read_wav(path)
            except (OSError, EOFError, ValueError) as exc:
                rospy.logerr("cannot read %s: %s", path, exc)
                return
            self._hear(listener, samples)
        elif self.microphone:
            try:
                self._hear(listener, Microphone(self.mic_seconds,
                                                gate=self.speaker.gate).read_all())
            except NoAudioDevice as exc:
                rospy.logerr("%s (%s); speech input stops", exc.failure.sentence, exc)
                self.microphone = False

    def _ensure_listener(self) -> Any:
        if self._listener is None:
            if not self.mirror.ready():
                return None
            from marcer.speech.pipeline import Listener

            assert self.mirror.graph is not None
            self._listener = Listener.for_settings(self.mirror.graph, self.settings)
        return self._listener

    def _hear(self, listener: Any, samples: Any) -> None:
        with self.mirror.lock:
            interpreter = Interpreter(listener.graph, wake_word=self.settings.wake_word,
                                      rule_parser=draft_rule)
            heard = listener.hear(samples, interpreter)
        for h in heard:
            text = h.chosen or h.heard
            if text:
                self.send(text, "speech", n_best=h.n_best)
            else:
                rospy.loginfo("woke, but heard nothing to send")

    def send(self, text: str, source: str, **extra: Any) -> None:
        """Publish one utterance."""
        rospy.loginfo("user (%s): %s", source, text)
        self.pub.publish({"text": text, "source": source, **extra})
