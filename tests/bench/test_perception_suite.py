"""The `perception` benchmark suite in quick mode: every metric named in cli-json.md."""

from __future__ import annotations

import pytest

from marcer.bench import SUITES, BenchOptions, Progress
from marcer.bench.perception_scenes import random_scene

NAMES = {"recall", "precision", "color_accuracy", "position_error_mm_mean",
         "position_error_mm_max", "yaw_error_deg_mean", "size_error_mm_mean",
         "pipeline_ms_median", "render_ms_median", "pipeline_cpu_ms_median"}
TICK_NAMES = {"tick_ms_median", "tick_ms_p95", "tick_cpu_ms_median", "tick_cpu_ms_p95",
              "tick_render_ms_median", "tick_without_render_ms_median",
              "tick_pipeline_ms_median", "tick_tracking_ms_median"}


def test_random_scenes_have_twins_and_stacks() -> None:
    stacked = 0
    for seed in range(10):
        spec = random_scene(seed)
        assert 3 <= len(spec.objects) <= 10
        a, b = spec.objects[0], spec.objects[1]
        assert (a.color, a.size, a.kind) == (b.color, b.size, b.kind)
        names = {o.name for o in spec.objects}
        stacked += sum(o.on in names for o in spec.objects)
    assert stacked >= 5
    assert random_scene(3) == random_scene(3)


@pytest.mark.slow
def test_quick_suite_reports_every_metric() -> None:
    metrics = SUITES["perception"](BenchOptions(quick=True), Progress())
    by_noise: dict[float, set[str]] = {}
    for m in metrics:
        if m.name != "id_switches" and not m.name.startswith(("tick_", "hard_",
                                                                "closed_loop_")):
            by_noise.setdefault(m.params["noise_mm"], set()).add(m.name)
    assert by_noise == {0.0: NAMES, 2.0: NAMES}
    ticks = {m.name: m for m in metrics if m.name.startswith("tick_")}
    assert set(ticks) == TICK_NAMES
    assert ticks["tick_ms_median"].params == {"objects": 16, "cameras": 2, "rate_hz": 5.0,
                                              "target_ms": 100.0}
    hard = {m.name: m.value for m in metrics if m.name.startswith("hard_")}
    assert hard["hard_recall"] == 1.0 and hard["hard_kind_accuracy"] == 1.0
    # The parts add up: the whole tick is the render and the rest.
    assert ticks["tick_render_ms_median"].value > 0
    assert ticks["tick_without_render_ms_median"].value < ticks["tick_ms_median"].value
    without_render = ticks["tick_without_render_ms_median"].value
    assert 0 < ticks["tick_pipeline_ms_median"].value <= without_render
    assert ticks["tick_tracking_ms_median"].value > 0
    assert ticks["tick_ms_p95"].value >= ticks["tick_ms_median"].value
    rows = {(m.name, m.params.get("noise_mm")): m.value for m in metrics}
    assert rows[("recall", 0.0)] >= 0.95
    assert rows[("position_error_mm_mean", 0.0)] <= 3.0
    assert rows[("id_switches", None)] == 0
