"""The speech pipeline: utterances → wake word → command → n-best ASR → best interpretable.

`Listener.hear(samples)` returns one `Heard` per utterance that began with the wake word.
`SpeechPart` is the speech the System wires in: it runs the listener on an Audio event with
the current scene's grammar, hands the chosen text to its `SpeechPorts`, and speaks every
reply it is given (when text to speech is on) with the microphone muted meanwhile.
"""

from __future__ import annotations

import copy
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from marcer.config import Settings
from marcer.errors import ErrorCode, Failure, sentence
from marcer.language.interpreter import Interpreter
from marcer.language.lexicon import strip_wake_word
from marcer.language.rulegen import draft_rule
from marcer.plugins import SPEECH_BACKENDS
from marcer.scene.graph import SceneGraph
from marcer.speech.asr import Recognizer, Transcript, create
from marcer.speech.audio import MicGate, Samples, Segment, read_wav, speech_frames
from marcer.speech.tts import Speaker
from marcer.speech.wakeword import WakeWordSpotter

MIN_COVERAGE = 0.5
"""Recognised words must span this share of the command's speech, else it is not understood."""
INTERPRETABLE = (None, ErrorCode.AMBIGUOUS_REFERENCE)


@dataclass
class Heard:
    """One woken utterance: what was heard, the candidates, and the text chosen."""

    woke: bool
    heard: str = ""
    """The chosen (interpretable) text, else the best hypothesis."""
    n_best: list[str] = field(default_factory=list)
    chosen: str | None = None
    """The hypothesis handed to the language layer, or None when none was interpretable."""
    error: Failure | None = None
    seconds: float = 0.0
    """Wall time spent in wake word and speech to text (s)."""
    start_s: float = 0.0

    def to_json(self) -> dict[str, Any]:
        """As `marcer listen --json` prints it (without the intent)."""
        return {"woke": self.woke, "heard": self.heard, "n_best": self.n_best,
                "error": self.error.code.value if self.error else None,
                "seconds": round(self.seconds, 3)}


def interpretable(text: str, interpreter: Interpreter) -> bool:
    """Whether the language layer understands the text now, without changing its state."""
    trial = Interpreter(interpreter.graph, wake_word=interpreter.wake_word,
                        rule_parser=interpreter.rule_parser)
    trial.context = copy.deepcopy(interpreter.context)
    trial.pending = copy.deepcopy(interpreter.pending)
    trial.draft_pending = interpreter.draft_pending
    result = trial.interpret(text)
    return (result.error.code if result.error else None) in INTERPRETABLE


class Listener:
    """Wake word spotting and speech to text over one scene graph."""

    def __init__(self, graph: SceneGraph, backend: str = SPEECH_BACKENDS.default,
                 wake_word: str = "hey fetch", wake_threshold: float = 1e-60,
                 **backend_options: Any):
        self.graph = graph
        self.backend = backend
        """The speech backend's name."""
        self.wake_word = " ".join(wake_word.lower().split())
        self.spotter = WakeWordSpotter(self.wake_word, wake_threshold)
        self.asr: Recognizer = create(backend, graph, wake_word=self.wake_word,
                                      **backend_options)

    @classmethod
    def for_settings(cls, graph: SceneGraph, settings: Settings,
                     backend: str | None = None) -> Listener:
        """The listener the settings describe (backend, wake word, threshold, the backend's
        own options); `backend` overrides the settings' choice."""
        sp = settings.speech
        name = backend or sp.backend
        options = SPEECH_BACKENDS.load_class(name, Recognizer).options(sp)
        return cls(graph, name, settings.wake_word, sp.wake_threshold, **options)

    def refresh(self, graph: SceneGraph | None = None) -> None:
        """Regenerate the scene's grammar (call when objects, names or zones change)."""
        self.graph = graph or self.graph
        self.asr.set_scene(self.graph)

    def hear(self, samples: Samples, interpreter: Interpreter | None = None) -> list[Heard]:
        """Every woken utterance in the recording, each with the best interpretable text."""
        interpreter = interpreter or Interpreter(self.graph, wake_word=self.wake_word,
                                                 rule_parser=draft_rule)
        self.refresh()
        out = []
        for utt in self.spotter.utterances(samples):
            heard = self.hear_utterance(samples, utt, interpreter)
            if heard is not None:
                out.append(heard)
        return out

    def hear_utterance(self, samples: Samples, utt: Segment,
                       interpreter: Interpreter) -> Heard | None:
        """The utterance's command if it starts with the wake word, else None."""
        t0 = time.perf_counter()
        wake = self.spotter.find(samples, utt)
        if wake is not None:
            part = utt if self.asr.whole_utterance else wake.command
            audio = samples[part.start:part.end]
            texts = [self._after_wake(t) for t in self._texts(self.asr.transcribe(audio), audio)]
        else:
            transcript = self.asr.transcribe(samples[utt.start:utt.end])
            texts = [strip_wake_word(t, self.wake_word)[0]
                     for t in self._texts(transcript, samples[utt.start:utt.end])
                     if strip_wake_word(t, self.wake_word)[1]]
            if not texts:
                return None
        heard = Heard(True, n_best=texts, start_s=utt.start / 16000.0)
        heard.chosen = next((t for t in texts if interpretable(t, interpreter)), None)
        heard.heard = heard.chosen or (texts[0] if texts else "")
        if heard.chosen is None:
            heard.error = Failure(ErrorCode.NOT_UNDERSTOOD, "that")
        heard.seconds = time.perf_counter() - t0
        return heard

    def _after_wake(self, text: str) -> str:
        """The words after the wake phrase (misheard ones too, "stay fetch", when the whole
        utterance was transcribed)."""
        rest, had = strip_wake_word(text, self.wake_word)
        if had or not self.asr.whole_utterance:
            return rest
        return " ".join(text.split()[len(self.wake_word.split()):])

    def _texts(self, transcript: Transcript, audio: Samples) -> list[str]:
        """The n-best, or none when the words leave most of the speech unexplained."""
        if transcript.words:
            speech_s = float(np.count_nonzero(speech_frames(audio))) * 0.01
            words_s = sum(end - start for _, start, end in transcript.words)
            if speech_s > 0 and words_s < MIN_COVERAGE * speech_s:
                return []
        return list(transcript.n_best)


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

    def report(self, error: ErrorCode, reply: str) -> None:
        """Make an error the outcome and tell the person (speech heard but not understood)."""


class SpeechPart:
    """Speech for one system: Audio events in, the chosen words to its ports, replies spoken."""

    def __init__(self, ports: SpeechPorts, settings: Settings):
        self.ports = ports
        self.settings = settings
        sp = self.settings.speech
        self.gate = MicGate()
        out_dir = sp.tts_dir or (self.settings.data_dir / "speech")
        self.speaker = Speaker(sp.tts, out_dir, self.gate, voice=sp.voice)
        self._listener: Listener | None = None
        self.heard: list[Heard] = []
        """Every woken utterance so far."""
        self.recordings = 0
        """How many recordings on_audio has handled, woken or not (the UI reports misses)."""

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
            self.heard.append(heard)
            if heard.chosen is not None:
                self.ports.say(heard.chosen)
            else:
                self.ports.report(ErrorCode.NOT_UNDERSTOOD, sentence(ErrorCode.NOT_UNDERSTOOD))
        return found

    def speak(self, reply: str) -> None:
        """Speak one reply (nothing when text to speech is off)."""
        self.speaker.speak(reply)
