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


def test_rules_suite_reports_tails_and_load_time_per_size() -> None:
    metrics = SUITES["rules"](BenchOptions(quick=True), Progress())
    for name in ("tick_ms_p99", "tick_cpu_ms_p99", "load_seconds"):
        rows = {m.params["rules"]: m for m in metrics if m.name == name}
        assert set(rows) == {10, 100}, name
        assert all(m.value >= 0 for m in rows.values())
    med = {m.params["rules"]: m.value for m in metrics if m.name == "tick_ms"}
    p99 = {m.params["rules"]: m.value for m in metrics if m.name == "tick_ms_p99"}
    assert all(p99[n] >= med[n] for n in med)
