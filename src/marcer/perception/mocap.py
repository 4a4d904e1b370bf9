"""The motion-capture stand-in (MARCER's Vicon): true poses plus Gaussian noise and dropout."""

from __future__ import annotations

import math
from typing import Protocol

import numpy as np

from marcer.perception.base import PerceptionMode
from marcer.scene.detection import Detection
from marcer.scene.layout import Layout
from marcer.scene.state import WorldState


class TruthSource(Protocol):
    """Where true poses come from: the simulated World, or the sim node's state topic."""

    @property
    def layout(self) -> Layout:
        """The scene's geometry (object kinds and colours)."""

    def state(self) -> WorldState:
        """Every object's true pose now."""


def _yaw_deg(q: tuple[float, float, float, float]) -> float:
    x, y, z, w = q
    return math.degrees(math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z)))


class MocapPerception(PerceptionMode):
    """Reads every object's true pose from the simulator, then corrupts it like a real tracker.

    Markers identify objects, so each detection already carries the object's name as id.
    """

    default_rate_hz = 10.0
    """The belief changes only at perception's rate; 10 Hz keeps zone triggers within 0.1 s."""

    def __init__(self, world: TruthSource, *, noise_m: float = 0.0, yaw_noise_deg: float = 0.0,
                 dropout: float = 0.0, rate_hz: float | None = None, seed: int = 0):
        super().__init__(rate_hz)
        if not 0.0 <= dropout < 1.0:
            raise ValueError("dropout must be in [0, 1)")
        self.world = world
        self.noise_m, self.yaw_noise_deg, self.dropout = noise_m, yaw_noise_deg, dropout
        self.rng = np.random.default_rng(seed)

    def detect(self) -> list[Detection]:
        """True poses with noise; each object is missing with probability `dropout`."""
        state = self.world.state()
        specs = self.world.layout.objects
        out = []
        # Plain floats, no arrays, when there is no noise: this runs for every object at the
        # perception rate, and numpy's per-call cost dominates for three numbers.
        for name, obj in state.objects.items():
            if self.dropout and self.rng.random() < self.dropout:
                continue
            spec = specs[name]
            pos = tuple(obj.position)
            if self.noise_m:
                noise = self.rng.normal(0.0, self.noise_m, 3).tolist()
                pos = (pos[0] + noise[0], pos[1] + noise[1], pos[2] + noise[2])
            yaw = _yaw_deg(obj.orientation)
            if self.yaw_noise_deg:
                yaw += float(self.rng.normal(0.0, self.yaw_noise_deg))
            out.append(Detection(name, spec.kind, spec.color_name, pos,  # type: ignore[arg-type]
                                 yaw, obj.dims, 1.0, state.time_s))
        return out
