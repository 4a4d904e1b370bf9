"""Audio in: WAV files, raw PCM streams and the microphone, as 16 kHz mono int16 samples.

Also the microphone gate that keeps the robot from hearing itself, speech frames by energy
(how much of a recording a grammar decode explains), and noise at a given SNR.
"""

from __future__ import annotations

import threading
import wave
from collections.abc import Iterator
from math import gcd
from pathlib import Path
from typing import BinaryIO

import numpy as np
from scipy.signal import resample_poly

from marcer.errors import ErrorCode, Failure

SAMPLE_RATE = 16000
"""Every part of speech works on 16 kHz mono 16-bit samples."""
FRAME_S = 0.01
"""Voice activity is judged on 10 ms frames."""

Samples = np.ndarray
"""A 1-D int16 array at SAMPLE_RATE."""


class NoAudioDevice(RuntimeError):
    """No microphone or speaker could be opened; carries the NO_AUDIO_DEVICE failure."""

    def __init__(self, explanation: str):
        super().__init__(explanation)
        self.failure = Failure(ErrorCode.NO_AUDIO_DEVICE, explanation)


def resample(x: np.ndarray, rate_in: int, rate_out: int = SAMPLE_RATE) -> Samples:
    """Resample int16 (or float) samples to another rate, as int16."""
    if rate_in == rate_out:
        return np.asarray(x, dtype=np.int16)
    g = gcd(rate_in, rate_out)
    y = resample_poly(np.asarray(x, dtype=np.float32), rate_out // g, rate_in // g)
    return np.clip(y, -32768, 32767).astype(np.int16)


def read_wav(path: str | Path) -> Samples:
    """A WAV file as 16 kHz mono int16 samples (any rate, mono or stereo, 8/16/32-bit)."""
    with wave.open(str(path), "rb") as w:
        rate, channels, width = w.getframerate(), w.getnchannels(), w.getsampwidth()
        raw = w.readframes(w.getnframes())
    dtype = {1: np.uint8, 2: np.int16, 4: np.int32}[width]
    x = np.frombuffer(raw, dtype=dtype).astype(np.float32)
    if width == 1:
        x = (x - 128.0) * 256.0
    elif width == 4:
        x = x / 65536.0
    if channels > 1:
        x = x.reshape(-1, channels).mean(axis=1)
    return resample(x, rate)


def write_wav(path: str | Path, samples: np.ndarray, rate: int = SAMPLE_RATE) -> Path:
    """Write mono int16 samples to a WAV file."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with wave.open(str(path), "wb") as w:
        w.setnchannels(1)
        w.setsampwidth(2)
        w.setframerate(rate)
        w.writeframes(np.asarray(samples, dtype=np.int16).tobytes())
    return path


def wav_seconds(path: str | Path) -> float:
    """Duration of a WAV file (s)."""
    with wave.open(str(path), "rb") as w:
        return w.getnframes() / float(w.getframerate())


def speech_power(samples: Samples) -> float:
    """Mean power of the samples that are not near silence (what an SNR is measured on)."""
    x = np.asarray(samples, dtype=np.float64)
    active = x[np.abs(x) > 0.02 * (np.abs(x).max() or 1.0)]
    return float(np.mean(active ** 2)) if active.size else 1.0


def add_noise(samples: Samples, snr_db: float, seed: int = 0) -> Samples:
    """The samples with white Gaussian noise added at the given signal-to-noise ratio."""
    x = samples.astype(np.float64)
    power = speech_power(samples)
    noise = np.random.default_rng(seed).normal(0.0, np.sqrt(power / 10 ** (snr_db / 10)), x.size)
    return np.clip(x + noise, -32768, 32767).astype(np.int16)


def frame_energy(samples: Samples) -> np.ndarray:
    """RMS energy of each 10 ms frame."""
    n = int(SAMPLE_RATE * FRAME_S)
    frames = samples[: len(samples) // n * n].astype(np.float64).reshape(-1, n)
    return np.sqrt((frames ** 2).mean(axis=1)) if frames.size else np.zeros(0)


def speech_frames(samples: Samples) -> np.ndarray:
    """Which 10 ms frames hold speech (energy well above the recording's noise floor)."""
    e = frame_energy(samples)
    if e.size == 0:
        return np.zeros(0, dtype=bool)
    floor = float(np.percentile(e, 10))
    peak = float(np.percentile(e, 99))
    thresh = max(floor * 3.0, floor + 0.08 * (peak - floor), 60.0)
    return e > thresh


class MicGate:
    """Mutes the microphone while the robot speaks, so it never hears itself."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._depth = 0

    @property
    def muted(self) -> bool:
        """Whether input is being dropped now."""
        return self._depth > 0

    def __enter__(self) -> MicGate:
        with self._lock:
            self._depth += 1
        return self

    def __exit__(self, *exc: object) -> None:
        with self._lock:
            self._depth -= 1

    def filter(self, chunk: Samples) -> Samples:
        """The chunk, or silence of the same length while muted."""
        return np.zeros_like(chunk) if self.muted else chunk


class AudioSource:
    """Where samples come from: chunks() yields int16 chunks at 16 kHz until the end."""

    def __init__(self, gate: MicGate | None = None):
        self.gate = gate or MicGate()

    def chunks(self, chunk_s: float = 0.1) -> Iterator[Samples]:
        """Chunks of samples (silence while the gate is muted)."""
        for chunk in self._read(int(SAMPLE_RATE * chunk_s)):
            yield self.gate.filter(chunk)

    def _read(self, n: int) -> Iterator[Samples]:
        raise NotImplementedError

    def read_all(self) -> Samples:
        """Every sample to the end, joined."""
        parts = list(self.chunks())
        return np.concatenate(parts) if parts else np.zeros(0, dtype=np.int16)


class WavSource(AudioSource):
    """A WAV file (any rate; resampled to 16 kHz mono)."""

    def __init__(self, path: str | Path, gate: MicGate | None = None):
        super().__init__(gate)
        self.samples = read_wav(path)

    def _read(self, n: int) -> Iterator[Samples]:
        for i in range(0, len(self.samples), n):
            yield self.samples[i:i + n]


class PcmSource(AudioSource):
    """A raw stream of 16 kHz mono little-endian int16 PCM (a pipe, a socket, a file)."""

    def __init__(self, stream: BinaryIO, gate: MicGate | None = None):
        super().__init__(gate)
        self.stream = stream

    def _read(self, n: int) -> Iterator[Samples]:
        while True:
            data = self.stream.read(n * 2)
            if not data:
                return
            yield np.frombuffer(data[: len(data) // 2 * 2], dtype="<i2").astype(np.int16)


class Microphone(AudioSource):
    """The default input device through sounddevice, for max_s seconds (None: until stopped)."""

    def __init__(self, max_s: float | None = 10.0, gate: MicGate | None = None,
                 device: int | str | None = None):
        super().__init__(gate)
        self.max_s, self.device = max_s, device
        check_input_device(device)

    def _read(self, n: int) -> Iterator[Samples]:
        import sounddevice as sd

        total = int(self.max_s * SAMPLE_RATE) if self.max_s is not None else None
        try:
            with sd.InputStream(samplerate=SAMPLE_RATE, channels=1, dtype="int16",
                                device=self.device, blocksize=n) as stream:
                while total is None or total > 0:
                    data, _ = stream.read(n if total is None else min(n, total))
                    if total is not None:
                        total -= len(data)
                    yield data[:, 0].copy()
        except sd.PortAudioError as exc:
            raise NoAudioDevice(f"the microphone stopped ({exc})") from None


def check_input_device(device: int | str | None = None) -> None:
    """Raise NoAudioDevice (one line, no traceback) unless a microphone can be opened."""
    try:
        import sounddevice as sd
    except OSError as exc:  # libportaudio2 missing
        raise NoAudioDevice(f"the audio library is missing ({exc}); install libportaudio2") \
            from None
    try:
        sd.check_input_settings(device=device, samplerate=SAMPLE_RATE, channels=1,
                                dtype="int16")
    except (sd.PortAudioError, ValueError) as exc:
        raise NoAudioDevice(f"no input device could be opened ({exc})") from None
