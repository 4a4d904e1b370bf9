"""Voice activity and the live segmenter, on synthesised speech and on noise."""

from __future__ import annotations

import numpy as np
import pytest

from marcer.plugins import VOICE_ACTIVITY
from marcer.speech.audio import SAMPLE_RATE, add_noise, read_wav
from marcer.speech.vad import WINDOW, Segmenter, SegmenterConfig, Vad, create_vad, utterances
from tests.speech.conftest import needs_espeak


def quiet(seconds: float) -> np.ndarray:
    return np.zeros(int(seconds * SAMPLE_RATE), dtype=np.int16)


@pytest.fixture(scope="module")
def two_sentences(speak) -> tuple[np.ndarray, list[tuple[int, int]]]:
    a = read_wav(speak("pick up the yellow block"))
    b = read_wav(speak("the weather is nice today"))
    x = np.concatenate([quiet(0.5), a, quiet(1.2), b, quiet(0.5)])
    # Where speech is: espeak's own silence around each sentence is digital zero.
    loud = np.flatnonzero(np.abs(x) > 200)
    split = int(np.flatnonzero(np.diff(loud) > SAMPLE_RATE)[0])
    return x, [(int(loud[0]), int(loud[split])), (int(loud[split + 1]), int(loud[-1]))]


def test_both_detectors_are_declared_and_load_as_detectors():
    assert set(VOICE_ACTIVITY) == {"silero", "energy"} and VOICE_ACTIVITY.default == "silero"
    assert all(isinstance(create_vad(n), Vad) for n in VOICE_ACTIVITY)
    with pytest.raises(KeyError, match="unknown voice activity detector 'nope'"):
        create_vad("nope")


@needs_espeak
@pytest.mark.parametrize("vad", ["silero", "energy"])
def test_two_sentences_give_two_utterances_where_they_were_said(two_sentences, vad):
    x, said = two_sentences
    found = list(utterances(x, Segmenter(create_vad(vad))))
    assert len(found) == 2
    for u, (a, b) in zip(found, said, strict=True):
        assert u.final and abs(u.start - a) < 0.35 * SAMPLE_RATE
        assert abs(u.speech_end - b) < 0.2 * SAMPLE_RATE
        assert u.closed_at - u.speech_end >= SegmenterConfig().hangover_s * SAMPLE_RATE * 0.9


@needs_espeak
def test_a_tentative_copy_comes_first_and_covers_the_same_speech(two_sentences):
    x, _ = two_sentences
    seg = Segmenter()
    out = [u for i in range(0, len(x), 1600) for u in seg.feed(x[i:i + 1600])]
    out += seg.feed(quiet(1.0))
    finals = [u for u in out if u.final]
    tentative = [u for u in out if not u.final]
    assert len(finals) == 2 and len(tentative) == 2
    for t, f in zip(tentative, finals, strict=True):
        assert t.same_speech(f) and t.closed_at < f.closed_at
        assert np.array_equal(t.samples, f.samples)


@needs_espeak
def test_chunk_size_does_not_change_the_cut(two_sentences):
    x, _ = two_sentences
    a = [(u.start, u.speech_end) for u in utterances(x, chunk=WINDOW)]
    b = [(u.start, u.speech_end) for u in utterances(x, chunk=4000)]
    assert a == b


def test_silero_hears_no_speech_in_white_noise():
    noise = add_noise(np.full(5 * SAMPLE_RATE, 1000, dtype=np.int16), 0.0, seed=3)
    assert list(utterances(noise, Segmenter(create_vad("silero")))) == []


def test_clicks_are_too_short_to_be_utterances():
    click = (12000 * np.sin(np.arange(800) * 0.3)).astype(np.int16)  # 50 ms
    x = np.concatenate([quiet(1.0), click, quiet(1.0)])
    assert list(utterances(x, Segmenter(create_vad("energy")))) == []


@needs_espeak
def test_a_long_utterance_is_cut_at_max_s(speak):
    x = np.concatenate([read_wav(speak("one two three four five six seven eight nine ten"))] * 2)
    found = list(utterances(x, Segmenter(config=SegmenterConfig(max_s=2.0))))
    assert len(found) >= 2 and all(u.seconds <= 2.3 for u in found)
