"""Benchmark suites by name: each returns metric rows (name, value, unit, params)."""

from __future__ import annotations

import importlib
from collections.abc import Callable, Iterator, Mapping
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


class BenchSettingError(ValueError):
    """A suite setting (`--set KEY=VALUE`) that cannot be used; the message names it."""


@dataclass(frozen=True)
class BenchOptions:
    """Settings common to every suite."""

    quick: bool = False
    """Smaller problem sizes, for tests of the harness itself."""
    seed: int = 0
    extra: dict[str, Any] = field(default_factory=dict)
    """Suite-specific settings from the command line (e.g. an LLM base URL)."""


SuiteFn = Callable[[BenchOptions, Progress], list[Metric]]


class LazySuites(Registry[SuiteFn]):
    """Suites by name, each module imported at its first lookup: listing names imports nothing."""

    def __init__(self, modules: Mapping[str, str]):
        super().__init__("benchmark suite")
        # Suites pull in pybullet, viser, rospy or audio; `marcer --help` must not pay for that.
        self._modules = dict(modules)

    def get(self, name: str) -> SuiteFn:
        """The suite for a name, importing its module the first time; a KeyError names the rest."""
        if name not in self:
            raise KeyError(f"unknown {self.what} {name!r} (known: {', '.join(self.names())})")
        if not super().__contains__(name):
            importlib.import_module(self._modules[name])
        return super().get(name)

    def names(self) -> list[str]:
        """Every suite name, imported or not, sorted."""
        return sorted(set(self._modules) | set(super().__iter__()))

    def __contains__(self, name: object) -> bool:
        return name in self._modules or super().__contains__(name)

    def __iter__(self) -> Iterator[str]:
        return iter(self.names())

    def __len__(self) -> int:
        return len(self.names())


SUITES = LazySuites({name: f"marcer.bench.{name}" for name in (
    "fuzz", "language", "manipulation", "perception", "planning", "ros", "rules", "sim", "soak",
    "speech", "ui")})


def suite(name: str) -> Callable[[SuiteFn], SuiteFn]:
    """Register a benchmark suite under a name (once)."""
    def deco(fn: SuiteFn) -> SuiteFn:
        return SUITES.add(name, fn)
    return deco
