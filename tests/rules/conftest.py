"""Helpers for the rules tests: the kitchen scene graph, moving beliefs, ticking a monitor."""

from __future__ import annotations

from dataclasses import replace
from datetime import datetime

import pytest

from marcer.clock import SimClock
from marcer.rules import Firing, RuleMonitor
from marcer.scene.graph import SceneGraph
from marcer.scene.spec import load_scene
from tests.conftest import SCENES

DT_S = 1.0 / 240.0


@pytest.fixture
def kitchen() -> SceneGraph:
    """The real scene graph of examples/scenes/kitchen.yaml."""
    return SceneGraph(load_scene(SCENES / "kitchen.yaml"))


def put(graph: SceneGraph, name: str, place: str) -> None:
    """Move an object's belief (as perception would report it) to the middle of a place."""
    if place in graph.zones:
        zone = graph.zones[place]
        x, y = zone.center
        top = graph.regions[zone.on].top if zone.on else 0.0
    else:
        region = graph.regions[place]
        (x, y), top = region.center, region.top
    dets = [replace(d, position=(x, y, top + d.size_m[2] / 2)) if d.id == name else d
            for d in graph.detections()]
    graph.update(dets)


class Driver:
    """Ticks a monitor on a simulated clock; optionally plays the dispatcher (finishes at once)."""

    def __init__(self, monitor: RuleMonitor, graph: SceneGraph, start: datetime | None = None,
                 step_s: float = DT_S):
        self.monitor = monitor
        self.graph = graph
        self.clock = SimClock(start=start) if start else SimClock()
        self.step_s = step_s
        self.ticks = 0
        self.dispatched: list[Firing] = []

    def tick(self, busy: bool = False) -> list[Firing]:
        """One tick at the current time, then the clock moves on by one step."""
        out = self.monitor.tick(self.clock.sim_s, self.clock.now, self.graph, busy)
        self.dispatched += out
        self.ticks += 1
        self.clock.sim_s = self.ticks * self.step_s  # multiply, not add: no drift
        return out

    def run(self, seconds: float, finish: bool = True, busy: bool = False) -> list[Firing]:
        """Tick for `seconds`; with finish, every dispatched firing finishes right away."""
        out: list[Firing] = []
        for _ in range(round(seconds / self.step_s)):
            got = self.tick(busy)
            out += got
            if finish:
                for f in got:
                    self.monitor.finished(f.id)
        return out
