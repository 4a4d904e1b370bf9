"""Perception modes behind one interface: each turns the world into a list of detections."""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Sequence
from typing import Any, ClassVar

from marcer.perception.visibility import DepthView
from marcer.plugins import PERCEPTION_MODES
from marcer.scene.detection import Detection, Vec3


class PerceptionMode(ABC):
    """A sensor pipeline: `detect()` returns what it sees now; `due()` paces it to its rate."""

    default_rate_hz: ClassVar[float]
    """Frames per simulated second unless a setting chooses another."""

    def __init__(self, rate_hz: float | None = None):
        rate_hz = self.default_rate_hz if rate_hz is None else rate_hz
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

    def look_closely(self, near: Vec3) -> Detection | None:
        """Look at the object near a point with a close camera (the wrist's) and let the next
        frame use that view; the detection, or None. Modes without one (mocap, whose poses
        are exact) do nothing."""
        del near
        return None

    def views(self) -> Sequence[DepthView]:
        """The depth images the last detect() saw (hook; none by default: motion capture
        has no image, so the tracker cannot tell a hidden object from a gone one)."""
        return ()

    def close(self) -> None:  # noqa: B027  (a documented no-op hook)
        """Release anything the mode holds (hook; nothing by default)."""


def create_mode(name: str, *args: Any, **kwargs: Any) -> PerceptionMode:
    """Build the perception mode declared under name in `marcer.plugins.PERCEPTION_MODES`
    (e.g. create_mode("rgbd", world)); a KeyError names the known ones."""
    # mypy refuses an abstract class as type[T] (python/mypy#4717); the check is at run time.
    cls = PERCEPTION_MODES.load_class(name, PerceptionMode)  # type: ignore[type-abstract]
    return cls(*args, **kwargs)
