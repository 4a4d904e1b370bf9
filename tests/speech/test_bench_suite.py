"""The `speech` benchmark suite runs (quick sizes) and reports the metric names of the spec."""

from __future__ import annotations

import json
import shutil

import numpy as np
import pytest

from marcer.bench import SUITES, BenchOptions, Progress
from marcer.bench.speech import build_stream, load_chatter, mix_noise
from marcer.language.corpus import Entry
from marcer.speech.audio import speech_power
from tests.speech.conftest import needs_espeak

pytestmark = needs_espeak


def test_the_chatter_set_is_frozen_at_eighty_sentences():
    chatter = load_chatter()
    assert len(chatter) == 80 and len(set(chatter)) == 80


@pytest.mark.skipif(shutil.which("sox") is None, reason="sox is not installed")
def test_sox_mixes_noise_at_the_asked_snr(tmp_path):
    entries = [Entry("dev", "blocks", "pick up the yellow block", {})]
    clean, placed = build_stream(entries, load_chatter(), tmp_path)
    assert [p.entry is None for p in placed] == [True, False]
    noisy = mix_noise(clean, 10.0, tmp_path)
    noise = noisy.astype(float) - clean
    snr = 10 * np.log10(speech_power(clean) / np.mean(noise ** 2))
    assert 9.0 < snr < 11.0


@pytest.mark.slow
def test_quick_speech_suite_reports_every_metric(tmp_path):
    report = tmp_path / "speech.json"
    rows = SUITES["speech"](BenchOptions(quick=True, extra={"commands": 6, "corpus": "dev",
                                                            "report": str(report)}),
                            Progress())
    names = {r.name for r in rows}
    assert names == {"vad_frame_accuracy", "exact_intent_rate", "asked_rate", "word_error_rate",
                     "wake_detection_rate", "false_wakes_per_minute",
                     "chatter_wakes_per_minute", "end_of_speech_to_intent_s",
                     "realtime_factor"}
    clean = {r.name: r.value for r in rows if r.params.get("noise") == "clean"
             and r.params.get("voice", "all") == "all" and r.params.get("stat") != "p90"}
    assert clean["wake_detection_rate"] >= 0.8 and clean["exact_intent_rate"] >= 0.5
    # Measured, not held to a target: a loaded machine moves it (the benchmark reports it).
    assert clean["realtime_factor"] > 0
    vad = {r.params["vad"]: r.value for r in rows if r.name == "vad_frame_accuracy"
           and r.params["noise"] == "10"}
    assert vad["silero"] > vad["energy"]
    # The report holds every command once per condition; a miss says whose it was.
    heard = json.loads(report.read_text())["conditions"]
    exact = {r.params["noise"]: r.value for r in rows if r.name == "exact_intent_rate"
             and r.params.get("voice") == "all"}
    assert set(heard) == {"clean", "10"}
    for condition, found in heard.items():
        commands = found["commands"]
        assert len(commands) == 6
        assert sum(c.get("exact", False) for c in commands) == round(exact[condition] * 6)
        for c in commands:
            assert ("miss" in c) != c.get("exact", False)
            assert c.get("miss", "wake") in {"wake", "bare", "recogniser", "chooser", "parser"}
        assert sum(found["misses"].values()) == sum("miss" in c for c in commands)
    # The report's choices made again (`--set replay`, no stream heard): with the same
    # thresholds the same outcomes (within a command: the report keeps scores to 3 places);
    # with a wake floor no wake phrase reaches, nothing is acted on.
    again = SUITES["speech"](BenchOptions(quick=True, extra={"replay": str(report)}),
                             Progress())
    replayed = {r.params["noise"]: r.value for r in again if r.name == "exact_intent_rate"}
    assert set(replayed) == set(exact)
    assert all(abs(replayed[c] - exact[c]) <= 1 / 6 + 1e-9 for c in exact), (replayed, exact)
    deaf = SUITES["speech"](BenchOptions(quick=True, extra={"replay": str(report),
                                                            "wake_score": 0.0}), Progress())
    assert {r.value for r in deaf if r.name in ("exact_intent_rate", "false_wakes_per_minute")} \
        == {0}


def test_a_replay_of_a_report_that_is_not_one_is_refused(tmp_path):
    from marcer.bench.registry import BenchSettingError

    bad = tmp_path / "old.json"
    bad.write_text('{"settings": {}, "conditions": {"clean": {"commands": []}}}')
    with pytest.raises(BenchSettingError, match="not a speech report of this version"):
        SUITES["speech"](BenchOptions(quick=True, extra={"replay": str(bad)}), Progress())
    with pytest.raises(BenchSettingError, match="cannot read it"):
        SUITES["speech"](BenchOptions(quick=True, extra={"replay": str(tmp_path / "none")}),
                         Progress())


def test_a_threshold_set_for_the_benchmark_is_checked_by_its_speech_setting():
    from marcer.bench.registry import BenchSettingError

    with pytest.raises(BenchSettingError, match="wake_score=loud"):
        SUITES["speech"](BenchOptions(quick=True, extra={"corpus": "dev", "wake_score": "loud"}),
                         Progress())
