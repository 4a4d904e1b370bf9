"""The `speech` benchmark suite runs (quick sizes) and reports the metric names of the spec."""

from __future__ import annotations

import pytest

from marcer.bench import SUITES, BenchOptions, Progress
from tests.speech.conftest import needs_espeak

pytestmark = needs_espeak


@pytest.mark.slow
def test_quick_speech_suite_reports_every_metric():
    rows = SUITES["speech"](BenchOptions(quick=True, extra={"backends": "pocketsphinx"}),
                            Progress())
    names = {r.name for r in rows}
    assert names == {"word_error_rate", "exact_intent_rate", "realtime_factor",
                     "wake_detection_rate", "false_wakes_per_minute"}
    overall = {r.name: r.value for r in rows
               if r.params.get("voice") == "all" and r.params.get("noise") == "clean"}
    # Speed is the benchmark's target, not this test's: the real-time factor must only be
    # measured (it reached 0.55-1.09 against 0.5 when the machine was loaded, with no change).
    assert overall["exact_intent_rate"] >= 0.8 and 0.0 < overall["realtime_factor"] < 100.0
