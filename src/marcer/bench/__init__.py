"""Benchmark suites behind `marcer bench`. Each suite's module is imported when it is run."""

from marcer.bench.registry import SUITES, BenchOptions, Metric, Progress, suite

__all__ = ["SUITES", "BenchOptions", "Metric", "Progress", "suite"]
