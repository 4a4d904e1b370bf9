"""Benchmark suites behind `marcer bench`. Importing this package registers every suite."""

from marcer.bench import manipulation, perception, planning, sim  # noqa: F401  (register suites)
from marcer.bench.registry import SUITES, BenchOptions, Metric, Progress, suite

__all__ = ["SUITES", "BenchOptions", "Metric", "Progress", "suite"]
