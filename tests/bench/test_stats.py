"""The benchmarks' one percentile: nearest rank, so every reported value was measured."""

from __future__ import annotations

import math

from marcer.bench.stats import percentile


def test_the_percentile_is_a_measured_value_by_nearest_rank() -> None:
    values = [float(v) for v in range(20, 0, -1)]  # 20..1, any order
    assert percentile(values, 0.95) == 19.0  # 19 of the 20 are at or below it
    assert percentile(values, 0.99) == 20.0
    assert percentile(values, 0.5) == 10.0
    assert percentile([3.5], 0.95) == 3.5


def test_no_values_give_what_the_caller_says() -> None:
    assert math.isnan(percentile([], 0.95))
    assert percentile([], 0.95, empty=0.0) == 0.0
