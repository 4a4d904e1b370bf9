"""Benchmark suites by name: each returns metric rows (name, value, unit, params)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from typing import Any

from marcer.registry import Registry


@dataclass(frozen=True)
class Metric:
    """One measured number, with the parameters that it depends on."""

    name: str
    value: float
    unit: str
    params: dict[str, Any] = field(default_factory=dict)

    def to_json(self) -> dict[str, Any]:
        """The row as written in `marcer bench --json`."""
        return asdict(self)


class Progress:
    """What a suite reports while it runs: advance(n) after each unit of work."""

    def __init__(self, callback: Callable[[str, int, int], None] | None = None):
        self._callback = callback
        self.total = 0
        self.done = 0
        self.label = ""

    def start(self, label: str, total: int) -> None:
        """Begin a phase of `total` units."""
        self.label, self.total, self.done = label, total, 0
        self._notify()

    def advance(self, n: int = 1) -> None:
        """Mark n more units done."""
        self.done += n
        self._notify()

    def _notify(self) -> None:
        if self._callback:
            self._callback(self.label, self.done, self.total)


@dataclass(frozen=True)
class BenchOptions:
    """Settings common to every suite."""

    quick: bool = False
    """Smaller problem sizes, for tests of the harness itself."""
    seed: int = 0
    extra: dict[str, Any] = field(default_factory=dict)
    """Suite-specific settings from the command line (e.g. an LLM base URL)."""


SuiteFn = Callable[[BenchOptions, Progress], list[Metric]]
SUITES: Registry[SuiteFn] = Registry("benchmark suite")


def suite(name: str) -> Callable[[SuiteFn], SuiteFn]:
    """Register a benchmark suite under a name (once)."""
    def deco(fn: SuiteFn) -> SuiteFn:
        return SUITES.add(name, fn)
    return deco
