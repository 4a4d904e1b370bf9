"""Benchmark suites behind `marcer bench`. Importing this package registers every suite."""

from marcer.bench import (  # noqa: F401  (each module registers its suite)
    language,
    manipulation,
    perception,
    planning,
    ros,
    rules,
    sim,
    speech,
    ui,
)
from marcer.bench.registry import SUITES, BenchOptions, Metric, Progress, suite

__all__ = ["SUITES", "BenchOptions", "Metric", "Progress", "suite"]
