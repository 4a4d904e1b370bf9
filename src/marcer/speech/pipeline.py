"""The speech pipeline: utterances (voice activity) → wake word → n-best ASR → the best
hypothesis that the parser can use.

`Listener.hear(samples)` cuts a recording into utterances exactly as a live stream is cut
(`vad.Segmenter`) and returns one `Heard` per utterance addressed to the robot; the always-on
microphone (`stream.Stream`) calls `recognise` on each utterance as it ends and leaves the
choice (`decide`) to the System's tick, since choosing reads the conversation's state.
`part.SpeechPart` is the speech the System wires in around a listener.
"""

from __future__ import annotations

import copy
import math
import time
from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np

from marcer.config import Settings, SpeechSettings
from marcer.errors import ErrorCode, Failure
from marcer.language.intents import RuleDraftIntent
from marcer.language.interpreter import Interpreter
from marcer.language.rulegen import draft_rule
from marcer.plugins import SPEECH_BACKENDS, VOICE_ACTIVITY
from marcer.scene.graph import SceneGraph
from marcer.speech.asr import Recognizer, Transcript, create
from marcer.speech.audio import SAMPLE_RATE, Samples, speech_frames
from marcer.speech.grammar import Vocabulary
from marcer.speech.repair import Words, candidates
from marcer.speech.vad import Segmenter, Utterance, create_vad, utterances
from marcer.speech.wakeword import WakeWordSpotter, heard_in_text

MIN_COVERAGE = 0.5
"""Grammar decodes: recognised words must span this share of the command's speech."""
INTERPRETABLE = (None, ErrorCode.AMBIGUOUS_REFERENCE)
AWAKE_S = 5.0
"""After a bare wake word ("hey fetch" … pause), the next utterance this soon is the command."""
MIN_COMMAND_S = 0.3
"""Less speech than this after the wake word is a bare wake word."""


@dataclass(frozen=True)
class Found:
    """What one backend made of an utterance."""

    woke: bool
    texts: list[str]
    """Hypotheses of what followed the wake word, best first."""
    scores: list[float]
    wake_score: float
    bare: bool
    """Nothing followed the wake word."""


@dataclass
class Heard:
    """One utterance addressed to the robot: the candidates, and the text chosen."""

    woke: bool
    heard: str = ""
    """The chosen text, else the best hypothesis."""
    n_best: list[str] = field(default_factory=list)
    scores: list[float] = field(default_factory=list)
    """Each hypothesis's mean token log-probability (NaN where the backend gives none)."""
    chosen: str | None = None
    """The hypothesis handed to the language layer, or None when none could be used."""
    unsure: bool = False
    """Chosen, but heard with low confidence: ask "Did you say …?" before acting."""
    bare: bool = False
    """Only the wake word: the command comes in the next utterance."""
    wake_score: float = math.nan
    """How sure the wake phrase was (mean token log-probability; NaN: not scored)."""
    ignored: bool = False
    """Nothing usable after a weak wake: most likely not meant for the robot, so no reply."""
    error: Failure | None = None
    seconds: float = 0.0
    """Wall time spent in wake word and speech to text (s)."""
    start_s: float = 0.0
    """Where the utterance starts in the recording or stream (s)."""
    end_s: float = 0.0
    """Where its speech ends (s)."""

    def to_json(self) -> dict[str, Any]:
        """As `marcer listen --json` prints it (without the intent)."""
        return {"woke": self.woke, "heard": self.heard, "n_best": self.n_best,
                "unsure": self.unsure, "bare": self.bare,
                "error": self.error.code.value if self.error else None,
                "seconds": round(self.seconds, 3), "start_s": round(self.start_s, 2),
                "end_s": round(self.end_s, 2)}


def interpret_trial(text: str, interpreter: Interpreter) -> ErrorCode | None | bool:
    """The error code the language layer would give the text now (None: understood; True:
    a rule draft), without changing its state."""
    trial = Interpreter(interpreter.graph, wake_word=interpreter.wake_word,
                        rule_parser=interpreter.rule_parser)
    trial.context = copy.deepcopy(interpreter.context)
    trial.pending = copy.deepcopy(interpreter.pending)
    trial.draft_pending = interpreter.draft_pending
    result = trial.interpret(text)
    if result.error is not None and result.error.code not in INTERPRETABLE:
        return result.error.code
    return True if isinstance(result.intent, RuleDraftIntent) else None


@dataclass(frozen=True)
class Confidence:
    """Thresholds on a hypothesis's mean token log-probability (tuned by `marcer bench
    speech` on its development commands and the frozen chatter set, never on `unseen`);
    their values are the speech settings' (`config.SpeechSettings`, see `SETTINGS`)."""

    wake: float
    """The wake phrase's mean token log-probability at an utterance's start must reach this
    (Whisper). On the development streams commands scored -1.2 to -4.5 clean and down to
    -7.9 at 10 dB; chatter mostly under -7, but up to -4.9 ("hey Jack, are you coming …"):
    the parser and `strong_wake` have the last word on those. -8 rather than -7: on the
    template stream at 10 dB it wakes for 19 more of 308 commands (exact intent 0.474 → 0.497,
    at 20 dB 0.750 → 0.763), and the chatter it also wakes for is ignored."""
    strong_wake: float
    """A wake this sure is answered "I did not catch that" when nothing heard is usable;
    a weaker one is ignored then (most chatter that wakes gives no usable command)."""
    repair_wake: float
    """Hypotheses are respelled by sound (`repair.Words.respell`) only after a wake phrase
    this sure: chatter that wakes the robot scores under it, and respelled it reads as a
    command too easily."""
    reject: float
    """Below this, nothing is chosen."""
    sure: float
    """Below this (and above reject), the robot asks "Did you say …?" first."""
    confirm_rules: bool
    """Ask "Did you say …?" before drafting any spoken rule."""

    SETTINGS: ClassVar[dict[str, str]] = {
        "wake": "wake_score", "strong_wake": "strong_wake_score",
        "repair_wake": "repair_wake_score", "reject": "reject_score", "sure": "sure_score",
        "confirm_rules": "confirm_rules"}
    """Each field's name among the speech settings, which hold the defaults."""

    @classmethod
    def of(cls, speech: SpeechSettings) -> Confidence:
        """The thresholds the speech settings give."""
        return cls(**{name: getattr(speech, key) for name, key in cls.SETTINGS.items()})


class Listener:
    """Voice activity, wake word and speech to text over one scene graph."""

    def __init__(self, graph: SceneGraph, backend: str = SPEECH_BACKENDS.default,
                 wake_word: str = "hey fetch", wake_threshold: float = 1e-60,
                 vad: str = VOICE_ACTIVITY.default, confidence: Confidence | None = None,
                 **backend_options: Any):
        self.graph = graph
        self.backend = backend
        """The speech backend's name (or names, comma-separated)."""
        self.wake_word = " ".join(wake_word.lower().split())
        self.wake_threshold = wake_threshold
        names = [b.strip() for b in backend.split(",") if b.strip()]
        self.recognizers: list[Recognizer] = [
            create(n, graph, wake_word=self.wake_word, **backend_options) for n in names]
        self.asr = self.recognizers[0]
        """The primary recogniser: it decides whether the robot was addressed."""
        self._spotter: WakeWordSpotter | None = None
        self.segmenter = Segmenter(create_vad(vad))
        self.confidence = confidence or Confidence.of(SpeechSettings())
        self.awake_until: float | None = None
        """Stream time (s) until which an utterance needs no wake word."""
        self._words: tuple[Vocabulary, Words] | None = None

    @classmethod
    def for_settings(cls, graph: SceneGraph, settings: Settings,
                     backend: str | None = None) -> Listener:
        """The listener the settings describe (backends with their own options, wake word,
        voice activity, confidence); `backend` overrides the settings' choice."""
        sp = settings.speech
        names = backend or sp.backend
        options: dict[str, Any] = {}
        for name in names.split(","):
            options |= SPEECH_BACKENDS.load_class(name.strip(), Recognizer).options(sp)
        return cls(graph, names, settings.wake_word, sp.wake_threshold, vad=sp.vad,
                   confidence=Confidence.of(sp), **options)

    @property
    def spotter(self) -> WakeWordSpotter:
        """The keyphrase spotter, built on first use (open-vocabulary backends need none)."""
        if self._spotter is None:
            self._spotter = WakeWordSpotter(self.wake_word, self.wake_threshold)
        return self._spotter

    def words(self, graph: SceneGraph) -> Words:
        """The command language's words over the scene as it is now (cached per vocabulary)."""
        vocab = Vocabulary.of(graph)
        if self._words is None or self._words[0] != vocab:
            self._words = (vocab, Words.of(graph, self.wake_word))
        return self._words[1]

    def refresh(self, graph: SceneGraph | None = None) -> None:
        """Regenerate the scene's grammar and prompt (call when names or zones change)."""
        self.graph = graph or self.graph
        for r in self.recognizers:
            r.set_scene(self.graph)
        self.words(self.graph)  # built here, not on the tick that decides the first command

    def hear(self, samples: Samples, interpreter: Interpreter | None = None) -> list[Heard]:
        """Every utterance in the recording addressed to the robot, each decided (a weak
        wake with nothing usable after it is taken as not addressed to it)."""
        interpreter = interpreter or Interpreter(self.graph, wake_word=self.wake_word,
                                                 rule_parser=draft_rule)
        self.refresh()
        self.awake_until = None
        out = []
        for utt in utterances(samples, self.segmenter):
            heard = self.recognise(utt)
            if heard is not None and not self.decide(heard, interpreter).ignored:
                out.append(heard)
        return out

    def recognise(self, utt: Utterance) -> Heard | None:
        """The utterance's hypotheses if it was addressed to the robot (a wake word, or
        soon after a bare one), else None. Reads no conversation state."""
        heard = self.hypotheses(utt)
        self.commit(heard)
        return heard

    def hypotheses(self, utt: Utterance) -> Heard | None:
        """What recognise() gives, without noting a bare wake word (for tentative ones)."""
        t0 = time.perf_counter()
        start_s, end_s = utt.start / SAMPLE_RATE, utt.speech_end / SAMPLE_RATE
        awake = self.awake_until is not None and start_s <= self.awake_until
        texts: list[str] = []
        scores: list[float] = []
        woke = awake
        first_wake = math.nan
        bare = False
        for i, asr in enumerate(self.recognizers):
            found = self._transcribe(asr, utt.samples, need_wake=not awake and i == 0)
            if found is None:
                if i == 0:
                    return None
                continue
            woke = woke or found.woke
            if i == 0:
                first_wake, bare = found.wake_score, found.bare and not awake
            for t, sc in zip(found.texts, found.scores, strict=True):
                if t and t not in texts:
                    texts.append(t)
                    scores.append(sc)
        heard = Heard(woke, n_best=texts, scores=scores, start_s=start_s, end_s=end_s,
                      wake_score=first_wake, bare=bare)
        heard.heard = texts[0] if texts else ""
        heard.seconds = time.perf_counter() - t0
        return heard

    def commit(self, heard: Heard | None) -> None:
        """Note what an utterance was: after a bare wake word the next one needs none."""
        if heard is not None and heard.bare:
            self.awake_until = heard.end_s + AWAKE_S
        elif heard is not None or self.awake_until != math.inf:
            self.awake_until = None

    def _transcribe(self, asr: Recognizer, samples: Samples, need_wake: bool) -> Found | None:
        """What one backend heard after the wake word; None when a needed one is missing."""
        if asr.whole_utterance:
            floor = self.confidence.wake if need_wake else None
            tr = asr.transcribe(samples, wake_floor=floor)
            wake = math.nan if tr.wake_score is None else tr.wake_score
            woke = wake >= self.confidence.wake
            if need_wake and not woke:
                return None
            # Said again after the forced phrase, the wake word is dropped: "hey fetch" alone
            # comes out "hey fetch" (a bare wake word).
            texts = [heard_in_text(t, self.wake_word)[0] for t in tr.n_best]
            # The best hypothesis decides: lower beams often invent more words after it.
            return Found(woke, texts, _scores(tr), wake, bare=not texts or not texts[0])
        # A grammar backend: keyphrase spotting finds a wake word followed by a pause; one
        # run into the command is found by the grammar itself (its sentences may start
        # with the wake word), so the whole utterance is decoded then.
        hit = self.spotter.find(samples) if need_wake else None
        command = samples[hit.end:] if hit is not None else samples
        speech = np.flatnonzero(speech_frames(command))
        if speech.size * 0.01 < MIN_COMMAND_S:
            return Found(True, [], [], math.nan, bare=True) if hit is not None else None
        # Up to the last speech frame: trailing silence lets a grammar search settle on a
        # whole sentence that was not said ("bump blue block rule the very top").
        command = command[:(int(speech[-1]) + 1) * SAMPLE_RATE // 100]
        tr = asr.transcribe(command)
        pairs = [heard_in_text(t, self.wake_word) for t in self._covered(tr, command)]
        woke = hit is not None or any(had for _, had in pairs)
        if need_wake and not woke:
            return None
        texts = [rest for rest, had in pairs if had or not need_wake or hit is not None]
        return Found(woke, texts, [math.nan] * len(texts), math.nan, bare=False)

    def decide(self, heard: Heard, interpreter: Interpreter) -> Heard:
        """Choose the first hypothesis the parser can use, and whether to confirm it first."""
        if heard.bare:
            return heard
        c = self.confidence
        chosen: str | None = None
        score = math.nan
        for text, sc in candidates_of(heard, self.words(interpreter.graph), c):
            if sc < c.reject:
                continue
            trial = interpret_trial(text, interpreter)
            if trial in (None, True):
                chosen, score = text, sc
                if trial is True and c.confirm_rules:
                    heard.unsure = True
                break
        if chosen is None and heard.n_best:
            top, sc = heard.n_best[0], _padded(heard.scores, 1)[0]
            # A sure hearing after a sure wake word of an unknown thing is said back ("I
            # don't see a spoon"); chatter that woke the robot weakly often reads so too.
            if not sc < c.sure and not heard.wake_score < c.strong_wake and interpret_trial(
                    top, interpreter) is not ErrorCode.NOT_UNDERSTOOD:
                chosen, score = top, sc
        heard.chosen = chosen
        heard.heard = chosen or heard.heard
        heard.unsure = heard.unsure or (chosen is not None and score < c.sure)
        if chosen is None:
            heard.error = Failure(ErrorCode.NOT_UNDERSTOOD, "that")
            heard.ignored = heard.wake_score < c.strong_wake
        return heard

    def _covered(self, transcript: Transcript, audio: Samples) -> list[str]:
        """The n-best, or none when the words leave most of the speech unexplained."""
        if transcript.words:
            speech_s = float(np.count_nonzero(speech_frames(audio))) * 0.01
            words_s = sum(end - start for _, start, end in transcript.words)
            if speech_s > 0 and words_s < MIN_COVERAGE * speech_s:
                return []
        return list(transcript.n_best)


class Hearing:
    """Drives a listener from a segmenter's output: a tentative utterance is recognised at
    once and its result kept when the final one covers the same speech."""

    def __init__(self, listener: Listener):
        self.listener = listener
        self._early: tuple[Utterance, Heard | None, float] | None = None

    def on_utterance(self, utt: Utterance) -> tuple[Heard | None, float] | None:
        """For a final utterance: (what was heard, seconds from the end of speech until it
        was ready, counting the segmenter's wait and recognition); None for a tentative."""
        t0 = time.perf_counter()
        if not utt.final:
            self._early = (utt, self.listener.hypotheses(utt), time.perf_counter() - t0)
            return None
        wait_s = (utt.closed_at - utt.speech_end) / SAMPLE_RATE
        early, self._early = self._early, None
        if early is not None and early[0].same_speech(utt):
            ready_s = max(wait_s, (early[0].closed_at - utt.speech_end) / SAMPLE_RATE
                          + early[2])
            heard = early[1]
        else:
            heard = self.listener.hypotheses(utt)
            ready_s = wait_s + time.perf_counter() - t0
        self.listener.commit(heard)
        return heard, ready_s


def candidates_of(heard: Heard, words: Words, confidence: Confidence
                  ) -> list[tuple[str, float]]:
    """The heard hypotheses and their repairs, in the order `Listener.decide` tries them:
    repairs by sound only after a wake phrase at least `confidence.repair_wake` sure."""
    return candidates(heard.n_best, _padded(heard.scores, len(heard.n_best)), words,
                      by_sound=not heard.wake_score < confidence.repair_wake)


def _scores(tr: Transcript) -> list[float]:
    return _padded(list(tr.scores), len(tr.n_best))


def _padded(scores: list[float], n: int) -> list[float]:
    """The scores, NaN (no confidence known: taken as sure) for hypotheses without one."""
    return [*scores[:n], *[math.nan] * max(0, n - len(scores))]
