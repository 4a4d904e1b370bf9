"""Perception modes behind one interface: each turns the world into a list of detections."""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable
from typing import Any, TypeVar

from marcer.registry import Registry
from marcer.scene.detection import Detection


class PerceptionMode(ABC):
    """A sensor pipeline: `detect()` returns what it sees now; `due()` paces it to its rate."""

    name: str = ""
    """The registry key (mocap, rgbd)."""

    def __init__(self, rate_hz: float = 10.0):
        if rate_hz <= 0:
            raise ValueError("a perception rate must be positive")
        self.rate_hz = rate_hz
        self._last_s: float | None = None

    @abstractmethod
    def detect(self) -> list[Detection]:
        """Perceive the scene now and return one detection per object seen."""

    def due(self, time_s: float) -> bool:
        """Whether a new frame is due at time_s under this mode's rate (marks it taken if so)."""
        if self._last_s is not None and time_s - self._last_s < 1.0 / self.rate_hz - 1e-9:
            return False
        self._last_s = time_s
        return True

    def close(self) -> None:  # noqa: B027  (a documented no-op hook)
        """Release anything the mode holds (hook; nothing by default)."""


ModeT = TypeVar("ModeT", bound=type[PerceptionMode])
MODES: Registry[type[PerceptionMode]] = Registry("perception mode")
"""Perception modes by name; the CLI and the System choose from these keys."""


def register_mode(name: str) -> Callable[[ModeT], ModeT]:
    """Register a perception mode class under a name (once)."""
    def deco(cls: ModeT) -> ModeT:
        MODES.add(name, cls)
        cls.name = name
        return cls
    return deco


def create_mode(name: str, *args: Any, **kwargs: Any) -> PerceptionMode:
    """Build the perception mode registered under name (e.g. create_mode("rgbd", world))."""
    return MODES.get(name)(*args, **kwargs)
