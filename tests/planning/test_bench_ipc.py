"""The benchmark that times `marcer plan` against Fast Downward's own driver."""

from __future__ import annotations

from marcer.bench import planning_cli
from marcer.bench.planning_cli import Run
from marcer.bench.registry import Metric, Progress


def _by_name(metrics: list[Metric]) -> dict[str, list[Metric]]:
    out: dict[str, list[Metric]] = {}
    for m in metrics:
        out.setdefault(m.name, []).append(m)
    return out


def test_metrics_report_ratio_startup_lengths_and_solved_rates() -> None:
    runs = [Run(4, "probBLOCKS-4-0", 0.3, 0.2, 10, "seq-opt-lmcut", 0.2, 10),
            Run(30, "probBLOCKS-30-0", 0.5, 0.4, 92, "lama-first", 0.4, 90),
            Run(30, "probBLOCKS-30-1", 0.9, 0.8, None, "", 0.3, 138)]
    got = _by_name(planning_cli.metrics(runs))
    assert got["ipc_cli_to_driver_ratio_median"][0].value == 1.5
    assert got["ipc_cli_startup_seconds_median"][0].value == 0.1
    assert got["ipc_plan_length_excess_max"][0].value == 2
    rates = {m.params["tool"]: m.value for m in got["ipc_solved_rate"]}
    assert rates == {"marcer plan": 2 / 3, "fd lama-first": 1.0}
    assert got["ipc_cli_seconds"][0].params == {"instance": "probBLOCKS-4-0", "blocks": 4,
                                                "config": "seq-opt-lmcut"}
    assert len(got["ipc_plan_length"]) == 5  # the unsolved run has no length


def test_quick_measure_solves_both_ways_and_is_never_longer() -> None:
    runs = planning_cli.measure(quick=True, progress=Progress())
    assert [r.blocks for r in runs] == list(planning_cli.QUICK_SIZES)
    for r in runs:
        assert r.cli_length is not None and r.driver_length is not None, r
        assert r.cli_length <= r.driver_length and 0 < r.cli_planning_s < r.cli_s, r
    assert [r.config for r in runs] == ["seq-opt-lmcut", "lama-first", "lama-first"]
