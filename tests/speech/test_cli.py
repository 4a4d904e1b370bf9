"""`marcer listen` and `marcer say-test`."""

from __future__ import annotations

import json

from marcer.cli import main
from tests.conftest import SCENES
from tests.speech.conftest import needs_espeak

pytestmark = needs_espeak


def test_listen_json(speak, capsys):
    wav = speak("hey fetch, pick up the yellow block")
    rc = main(["listen", "--wav", str(wav), "--scene", str(SCENES / "blocks.yaml"), "--json"])
    out = json.loads(capsys.readouterr().out)
    assert rc == 0
    assert out["woke"] is True and out["heard"] == "pick up the yellow block"
    assert out["intent"] == {"type": "goal", "literals": [["holding", "yellow block"]]}
    assert out["error"] is None and out["n_best"] and out["seconds"] > 0


def test_listen_without_a_microphone(capsys, monkeypatch):
    from marcer.speech import audio

    def no_device(device=None):
        raise audio.NoAudioDevice("no input device could be opened")

    monkeypatch.setattr(audio, "check_input_device", no_device)
    rc = main(["listen", "--scene", str(SCENES / "blocks.yaml"), "--json"])
    captured = capsys.readouterr()
    assert rc == 1 and json.loads(captured.out)["error"] == "NO_AUDIO_DEVICE"
    assert len(captured.err.strip().splitlines()) == 1 and "Traceback" not in captured.err


def test_say_test_writes_every_error_sentence(tmp_path, capsys):
    rc = main(["say-test", "--wav-dir", str(tmp_path), "--json"])
    out = json.loads(capsys.readouterr().out)
    assert rc == 0 and out["error"] is None
    assert len(out["spoken"]) == len(list(tmp_path.glob("*.wav"))) >= 17
    assert all(e["seconds"] > 0.3 for e in out["spoken"])


def test_listen_continuously_to_a_recording_as_a_stream(speak, tmp_path, capsys):
    import numpy as np

    from marcer.speech.audio import SAMPLE_RATE, read_wav, write_wav

    gap = np.zeros(SAMPLE_RATE, dtype=np.int16)
    parts = [read_wav(speak(t)) for t in ("hey fetch pick up the yellow block",
                                          "my grandmother knitted a purple scarf",
                                          "hey fetch put it on the red block")]
    wav = write_wav(tmp_path / "stream.wav", np.concatenate([gap, parts[0], gap, parts[1],
                                                             gap, parts[2], gap]))
    rc = main(["listen", "--continuous", "--wav", str(wav), "--scene",
               str(SCENES / "blocks.yaml"), "--json"])
    lines = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    assert rc == 0
    # One line per command; the second is understood in the conversation the first began.
    assert [line["heard"] for line in lines] == ["pick up the yellow block",
                                                 "put it on the red block"]
    assert lines[0]["intent"] == {"type": "goal", "literals": [["holding", "yellow block"]]}
    assert lines[1]["intent"]["literals"] == [["on", "yellow block", "red block"]]
    assert all(line["latency_s"] >= 0 for line in lines)


def test_listen_continuously_without_a_microphone(capsys, monkeypatch):
    from marcer.speech import audio

    def no_device(device=None):
        raise audio.NoAudioDevice("no input device could be opened")

    monkeypatch.setattr(audio, "check_input_device", no_device)
    rc = main(["listen", "--continuous", "--scene", str(SCENES / "blocks.yaml"), "--json"])
    captured = capsys.readouterr()
    assert rc == 1 and json.loads(captured.out)["error"] == "NO_AUDIO_DEVICE"
    assert len(captured.err.strip().splitlines()) == 1 and "Traceback" not in captured.err
