"""Spoken feedback: valid WAVs whose length fits the sentence, spoken with the mic muted."""

from __future__ import annotations

import wave

import pytest

from marcer.speech import tts
from marcer.speech.audio import MicGate, wav_seconds
from tests.speech.conftest import needs_espeak

pytestmark = needs_espeak


def test_wav_is_valid_and_its_length_matches_the_sentence(tmp_path):
    speaker = tts.Speaker("wav", tmp_path)
    short = speaker.speak("Okay.")
    long = speaker.speak("Sorry, I did not understand that. Please say again.")
    assert short is not None and long is not None
    with wave.open(str(long)) as w:
        assert w.getnchannels() == 1 and w.getsampwidth() == 2 and w.getnframes() > 0
    words = 9
    seconds = wav_seconds(long)
    # espeak-ng at 165 words per minute: about 0.36 s a word, plus pauses at punctuation.
    assert 0.2 * words < seconds < 0.7 * words
    assert wav_seconds(short) < seconds / 3


def test_microphone_is_muted_while_speaking(tmp_path, monkeypatch):
    gate = MicGate()
    seen = []

    def fake(text, path, voice="en-us", speed_wpm=165):
        seen.append(gate.muted)
        return path

    monkeypatch.setattr(tts, "synthesize", fake)
    tts.Speaker("wav", tmp_path, gate).speak("Picking up the red block.")
    assert seen == [True] and not gate.muted


def test_off_speaks_nothing(tmp_path):
    speaker = tts.Speaker("off", tmp_path)
    assert speaker.speak("Hello.") is None and not speaker.spoken


@pytest.mark.parametrize("mode", ["speaker"])
def test_no_output_device_is_reported(tmp_path, mode, monkeypatch):
    import sounddevice as sd

    from marcer.speech.audio import NoAudioDevice

    def fail(*a, **k):
        raise sd.PortAudioError("Error querying device -1")

    monkeypatch.setattr(sd, "play", fail)
    with pytest.raises(NoAudioDevice):
        tts.Speaker(mode, tmp_path).speak("Hello.")
