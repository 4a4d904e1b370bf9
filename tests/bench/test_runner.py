"""`marcer bench` runs each suite in its own process and adds that process's peak RSS."""

from __future__ import annotations

import json
import resource

import pytest

from marcer.bench import BenchOptions
from marcer.bench.runner import _run_isolated, run_bench

BALLAST_MB = 200


def _rows(capsys: pytest.CaptureFixture[str]) -> dict[str, dict[str, float]]:
    report = json.loads(capsys.readouterr().out)
    return {suite: {m["name"]: m["value"] for m in body["metrics"]}
            for suite, body in report["suites"].items()}


def test_each_suite_reports_its_own_peak_rss(capsys: pytest.CaptureFixture[str]) -> None:
    # The runner holds more than the suite will: a peak measured in the runner's process
    # (or in a fork of it) would include this.
    ballast = b"x" * (BALLAST_MB * 10**6)
    runner_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024 / 1e6
    assert run_bench(["rules"], as_json=True, quick=True) == 0
    rules = _rows(capsys)["rules"]
    assert 0 < rules["import_rss_mb"] <= rules["peak_rss_mb"] < runner_mb
    assert "tick_ms_p99" in rules
    del ballast


def test_a_failing_suite_names_itself_and_its_error() -> None:
    with pytest.raises(RuntimeError, match=r"'no such suite' failed:(.|\n)*KeyError"):
        _run_isolated("no such suite", BenchOptions(quick=True), lambda *args: None)


def test_a_setting_a_suite_cannot_use_is_one_line_and_exit_2(
        capsys: pytest.CaptureFixture[str]) -> None:
    assert run_bench(["speech"], as_json=True, quick=True,
                     extra={"corpus": "dev", "wake_score": "loud"}) == 2
    out = capsys.readouterr()
    assert out.out == ""
    assert "marcer bench speech: --set wake_score=loud: Input should be a valid number" in \
        out.err and "Traceback" not in out.err
