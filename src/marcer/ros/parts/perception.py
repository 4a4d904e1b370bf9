"""The perception node: detections at the mode's rate, from what the sim node publishes.

In the lab, motion capture streams rigid-body poses; here the sim node's /sim/state carries
the true poses, and the mocap mode adds its noise and dropout to them, then the tracker keeps
identities (and carries the held object with the hand), exactly as in one process.
"""

from __future__ import annotations

import threading
from typing import Any

from marcer.perception import Tracker, create_mode
from marcer.perception.detection import Detection
from marcer.ros import names
from marcer.ros.codec import detection_to_wire, state_from_wire
from marcer.ros.node import Part
from marcer.ros.wire import Awaited, JsonPublisher, serve, subscribe
from marcer.scene.graph import SceneGraph
from marcer.scene.layout import Layout
from marcer.scene.spec import SceneSpec
from marcer.scene.state import WorldState


class SimFeed:
    """The latest /sim/state: true poses as a TruthSource, plus the hand's state."""

    def __init__(self, layout: Layout):
        self._layout = layout
        self.world: WorldState | None = None
        self.held: str | None = None
        self.ee: tuple[float, float, float] = (0.0, 0.0, 0.0)

    @property
    def layout(self) -> Layout:
        """The scene's geometry."""
        return self._layout

    def state(self) -> WorldState:
        """The true poses last published by the sim node."""
        if self.world is None:
            raise RuntimeError("no /sim/state received yet")
        return self.world

    def take(self, d: dict[str, Any]) -> None:
        """Keep one /sim/state message."""
        world = state_from_wire(d["world"])
        ee = d["ee_position"]
        self.world, self.held = world, d.get("held")
        self.ee = (float(ee[0]), float(ee[1]), float(ee[2]))


class PerceptionPart(Part):
    """mocap detections + tracking on /perception/detections, and a fresh frame on request."""

    name = "perception"

    def __init__(self, spec: SceneSpec, rate_hz: float = 10.0, noise_m: float = 0.0):
        self.rate_hz = rate_hz
        layout = Layout(spec)
        self.feed = SimFeed(layout)
        self.mode = create_mode("mocap", self.feed, rate_hz=rate_hz, noise_m=noise_m)
        self.tracker = Tracker()
        self.tracker.seed(SceneGraph(spec, layout).detections())
        self.lock = threading.Lock()
        self.sim_up = Awaited(f"{names.SIM_STATE} (the sim node)",
                              lambda: self.feed.world is not None)

    def start(self) -> None:
        """Topics and the detect service."""
        self.pub = JsonPublisher(names.DETECTIONS, "detections", queue_size=2)
        subscribe(names.SIM_STATE, "sim_state", self.feed.take, queue_size=1)
        serve(names.DETECT, "detect", lambda d: self.frame())

    def step(self, dt: float) -> None:
        """Publish a frame at the mode's rate once the sim is heard."""
        if self.sim_up():
            self.frame()

    def frame(self) -> dict[str, Any]:
        """Detect and track now, publish the frame and return it."""
        with self.lock:
            world = self.feed.state()
            held = self.feed.held
            if held:
                self.tracker.carry(held, self.feed.ee, world.time_s)
            detections: list[Detection] = self.tracker.update(
                self.mode.detect(), world.time_s, keep=[held] if held else [])
            data = {"time_s": world.time_s, "held": held,
                    "detections": [detection_to_wire(d) for d in detections]}
        self.pub.publish(data)
        return data
