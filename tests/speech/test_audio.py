"""Audio in: WAV reading and resampling, noise, voice activity, the mic gate, no device."""

from __future__ import annotations

import numpy as np
import pytest

from marcer.errors import ErrorCode
from marcer.speech.audio import (
    SAMPLE_RATE,
    MicGate,
    NoAudioDevice,
    PcmSource,
    WavSource,
    add_noise,
    check_input_device,
    read_wav,
    write_wav,
)


def _tone(seconds: float, rate: int = SAMPLE_RATE) -> np.ndarray:
    t = np.arange(int(seconds * rate)) / rate
    return (8000 * np.sin(2 * np.pi * 440 * t)).astype(np.int16)


def test_wav_round_trip_resamples_to_16k(tmp_path):
    path = write_wav(tmp_path / "a.wav", _tone(1.0, 22050), rate=22050)
    x = read_wav(path)
    assert x.dtype == np.int16 and abs(len(x) - SAMPLE_RATE) <= 1


def test_noise_has_the_asked_snr():
    x = _tone(1.0)
    noisy = add_noise(x, 15.0)
    noise = noisy.astype(float) - x
    snr = 10 * np.log10(np.mean(x.astype(float) ** 2) / np.mean(noise ** 2))
    assert 14.0 < snr < 16.0


def test_muted_gate_gives_silence(tmp_path):
    gate = MicGate()
    src = WavSource(write_wav(tmp_path / "t.wav", _tone(0.3)), gate)
    with gate:
        assert gate.muted
        assert not np.any(src.read_all())
    assert not gate.muted
    assert np.any(src.read_all())


def test_pcm_stream_source():
    import io

    raw = _tone(0.25).astype("<i2").tobytes()
    assert len(PcmSource(io.BytesIO(raw)).read_all()) == SAMPLE_RATE // 4


def test_no_device_is_a_one_line_failure():
    with pytest.raises(NoAudioDevice) as info:
        check_input_device(device=987)
    failure = info.value.failure
    assert failure.code is ErrorCode.NO_AUDIO_DEVICE
    assert "\n" not in failure.sentence and failure.sentence.startswith("There is no microphone")
