"""The `rules` benchmark suite reports the metric names of spec/cli-json.md (quick sizes)."""

from __future__ import annotations

from marcer.bench import SUITES, BenchOptions, Progress


def test_rules_suite_quick() -> None:
    metrics = SUITES["rules"](BenchOptions(quick=True), Progress())
    names = {m.name for m in metrics}
    assert {"tick_ms", "validate_ms_median", "trigger_to_dispatch_ticks"} <= names
    ticks = {m.params["rules"]: m.value for m in metrics if m.name == "tick_ms"}
    assert set(ticks) == {10, 100} and ticks[100] < 5.0
    latency = next(m for m in metrics if m.name == "trigger_to_dispatch_ticks")
    assert latency.value < 1
