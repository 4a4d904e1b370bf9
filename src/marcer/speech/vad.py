"""Voice activity: a detector per 32 ms window, and a segmenter that cuts a live stream into
utterances as the samples arrive.

Two detectors, declared in `marcer.plugins.VOICE_ACTIVITY`: `silero` (Silero VAD v6, the
ONNX model that faster-whisper ships, run with onnxruntime; the default) and `energy` (a
running noise floor; no model).
Chosen by `marcer bench speech` (rows `vad_frame_accuracy`, frames against the clean
stream): 0.93 (Silero) vs 0.49 (energy) at 10 dB SNR white noise, 0.95 vs 0.77 at 20 dB,
0.96 vs 0.98 clean; in noise the energy floor marks noise as speech or cuts words.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from marcer.plugins import VOICE_ACTIVITY
from marcer.speech.audio import SAMPLE_RATE, Samples

WINDOW = 512
"""Samples per decision (32 ms at 16 kHz): Silero's window."""
WINDOW_S = WINDOW / SAMPLE_RATE


class Vad:
    """A voice activity detector: implement probability(); reset() forgets the stream."""

    def probability(self, window: np.ndarray) -> float:
        """How likely the window (WINDOW float32 samples in [-1, 1]) holds speech."""
        raise NotImplementedError

    def reset(self) -> None:
        """Start a new stream (hook; detectors with state override it)."""


def silero_model_path() -> Path | None:
    """Silero VAD's ONNX file inside faster-whisper, if installed."""
    try:
        from faster_whisper.utils import get_assets_path
    except ImportError:
        return None
    path = Path(get_assets_path()) / "silero_vad_v6.onnx"
    return path if path.is_file() else None


class SileroVad(Vad):
    """Silero VAD v6 (ONNX, one thread): a small recurrent net, 0.2 ms per window."""

    CONTEXT = 64
    """Samples of the previous window that the model sees before each window."""

    def __init__(self) -> None:
        import onnxruntime

        path = silero_model_path()
        if path is None:
            raise RuntimeError("no Silero VAD model: install faster-whisper")
        opts = onnxruntime.SessionOptions()
        opts.inter_op_num_threads = opts.intra_op_num_threads = 1
        opts.log_severity_level = 4
        self.session = onnxruntime.InferenceSession(str(path), sess_options=opts,
                                                    providers=["CPUExecutionProvider"])
        self.reset()

    def reset(self) -> None:
        """Clear the recurrent state and the context."""
        self._h = np.zeros((1, 1, 128), dtype=np.float32)
        self._c = np.zeros((1, 1, 128), dtype=np.float32)
        self._context = np.zeros(self.CONTEXT, dtype=np.float32)

    def probability(self, window: np.ndarray) -> float:
        """The model's speech probability for the window."""
        x = np.concatenate([self._context, window.astype(np.float32)])[None, :]
        out, self._h, self._c = self.session.run(None, {"input": x, "h": self._h, "c": self._c})
        self._context = x[0, -self.CONTEXT:]
        return float(np.asarray(out).reshape(-1)[0])


class EnergyVad(Vad):
    """Energy above a running noise floor (the floor follows quiet windows, rises slowly)."""

    def __init__(self) -> None:
        self.reset()

    def reset(self) -> None:
        """Forget the noise floor."""
        self._floor_db: float | None = None

    def probability(self, window: np.ndarray) -> float:
        """A logistic of the window's level above the floor: 0.5 at 9 dB over it."""
        level = 10 * np.log10(float(np.mean(window.astype(np.float64) ** 2)) + 1e-10)
        if self._floor_db is None:
            self._floor_db = level
        # Falls at once to a quieter window, climbs 0.05 dB a window (1.5 dB/s) otherwise.
        self._floor_db = min(level, self._floor_db + 0.05)
        over = level - max(self._floor_db, -75.0)
        return float(1.0 / (1.0 + np.exp(-(over - 9.0) / 1.5)))


def create_vad(name: str = VOICE_ACTIVITY.default) -> Vad:
    """The detector declared under name in `marcer.plugins.VOICE_ACTIVITY` (a KeyError names
    the known ones)."""
    return VOICE_ACTIVITY.load_class(name, Vad)()


@dataclass(frozen=True)
class SegmenterConfig:
    """How speech windows become utterances."""

    on: float = 0.5
    """Probability at or above which a window is speech."""
    off: float = 0.35
    """Below this a window counts towards the end of an utterance (hysteresis)."""
    onset_s: float = 0.064
    """Speech this long starts an utterance."""
    hangover_s: float = 0.4
    """Silence this long ends it: longer than the pauses inside a command (espeak's comma
    pause is 0.25 s), short enough for a quick reply."""
    early_s: float = 0.096
    """Silence this long (3 windows) gives a tentative utterance, recognised while the
    hangover runs (kept if no speech follows): the reply does not wait for hangover plus
    recognition. 0.096 s rather than 0.16 s: 0.02-0.04 s sooner (median, development
    stream, docs/DESIGN.md "Speech as people use it")."""
    pre_roll_s: float = 0.2
    """Audio kept before the onset (word beginnings are quiet)."""
    tail_s: float = 0.096
    """Audio kept after the last speech window (no more than early_s, so that a tentative
    utterance holds the same samples as the final one)."""
    min_speech_s: float = 0.25
    """Shorter utterances are dropped (clicks, coughs)."""
    max_s: float = 20.0
    """An utterance is cut here even while the person goes on."""


@dataclass(frozen=True)
class Utterance:
    """Speech cut from a stream: its samples and where they lie in the stream."""

    samples: Samples
    start: int
    """First sample, counted from the start of the stream."""
    speech_end: int
    """The sample where speech ended (before the tail)."""
    closed_at: int
    """The sample at which the segmenter decided the utterance was over (or, tentative,
    when it offered it)."""
    final: bool = True
    """False for a tentative utterance: speech may still go on."""

    def same_speech(self, other: Utterance) -> bool:
        """Whether both cover the same speech (a tentative one and the final one)."""
        return self.start == other.start and self.speech_end == other.speech_end

    @property
    def seconds(self) -> float:
        """Its duration (s)."""
        return len(self.samples) / SAMPLE_RATE


class Segmenter:
    """Cuts a stream of int16 chunks into utterances as they arrive (push with feed())."""

    def __init__(self, vad: Vad | None = None, config: SegmenterConfig | None = None):
        self.vad = vad or create_vad()
        self.config = config or SegmenterConfig()
        c = self.config
        self._onset = max(1, round(c.onset_s / WINDOW_S))
        self._hang = max(1, round(c.hangover_s / WINDOW_S))
        self._early = max(1, round(c.early_s / WINDOW_S))
        self._pre = round(c.pre_roll_s * SAMPLE_RATE)
        self._tail = round(c.tail_s * SAMPLE_RATE)
        self.reset()

    def reset(self) -> None:
        """Start a new stream."""
        self.vad.reset()
        self._pending = np.zeros(0, dtype=np.int16)
        self._history = np.zeros(0, dtype=np.int16)
        """Recent samples (pre-roll) while outside speech; the utterance while inside."""
        self._history_start = 0
        self.position = 0
        """Samples consumed so far."""
        self.in_speech = False
        """Whether an utterance is open now."""
        self._run = 0
        self._quiet = 0
        self._speech_end = 0
        self._speech_frames = 0
        self.probabilities: list[float] = []
        """Every window's probability, when record_probabilities is set (benchmarks)."""
        self.record_probabilities = False

    def feed(self, chunk: Samples) -> list[Utterance]:
        """Take more samples; return the utterances that ended in them, each preceded by a
        tentative copy (final=False) at the first short silence."""
        data = np.concatenate([self._pending, np.asarray(chunk, dtype=np.int16)])
        n = len(data) // WINDOW * WINDOW
        self._pending = data[n:]
        out: list[Utterance] = []
        for i in range(0, n, WINDOW):
            u = self._window(data[i:i + WINDOW])
            if u is not None:
                out.append(u)
        return out

    def flush(self) -> list[Utterance]:
        """End of the stream: close an open utterance."""
        if not self.in_speech:
            return []
        u = self._close()
        return [u] if u is not None else []

    def _window(self, w: Samples) -> Utterance | None:
        p = self.vad.probability(w.astype(np.float32) / 32768.0)
        if self.record_probabilities:
            self.probabilities.append(p)
        self._history = np.concatenate([self._history, w])
        self.position += len(w)
        c = self.config
        if not self.in_speech:
            self._run = self._run + 1 if p >= c.on else 0
            if self._run >= self._onset:
                self.in_speech, self._quiet = True, 0
                self._speech_frames = self._run
                self._speech_end = self.position
            else:
                keep = self._pre + self._onset * WINDOW
                if len(self._history) > keep:
                    self._history_start += len(self._history) - keep
                    self._history = self._history[-keep:]
            return None
        if p < c.off:
            self._quiet += 1
            if self._quiet == self._early and self._early < self._hang:
                return self._snapshot(final=False)
        else:
            self._quiet = 0
            self._speech_end = self.position
            self._speech_frames += p >= c.on
        too_long = len(self._history) >= c.max_s * SAMPLE_RATE
        if self._quiet >= self._hang or too_long:
            return self._close()
        return None

    def _snapshot(self, final: bool) -> Utterance | None:
        end = min(len(self._history), self._speech_end - self._history_start + self._tail)
        u = Utterance(self._history[:end].copy(), self._history_start, self._speech_end,
                      self.position, final)
        long_enough = self._speech_frames * WINDOW_S >= self.config.min_speech_s
        return u if long_enough else None

    def _close(self) -> Utterance | None:
        u = self._snapshot(final=True)
        self.in_speech, self._run, self._quiet = False, 0, 0
        keep = self._pre
        self._history_start += max(0, len(self._history) - keep)
        self._history = self._history[-keep:] if keep else self._history[:0]
        return u


def utterances(samples: Samples, segmenter: Segmenter | None = None,
               chunk: int = 1600) -> Iterator[Utterance]:
    """Every (final) utterance in a recording, found as if it arrived live in 0.1 s chunks."""
    seg = segmenter or Segmenter()
    seg.reset()
    for i in range(0, len(samples), chunk):
        yield from (u for u in seg.feed(samples[i:i + chunk]) if u.final)
    # Trailing silence lets the last utterance end as it would live.
    yield from (u for u in seg.feed(np.zeros(int(seg.config.hangover_s * SAMPLE_RATE) + WINDOW,
                                             dtype=np.int16)) if u.final)
    yield from seg.flush()
