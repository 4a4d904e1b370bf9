"""The perception node: detections at the mode's rate, from what the sim node publishes.

mocap: in the lab, motion capture streams rigid-body poses; here the sim node's /sim/state
carries the true poses and the mode adds its noise and dropout. With `--robot-interface ros`
the poses come from TransformStamped topics per object (`ros/mocap.py`), as from a real
mocap system or the robot_sim node. rgbd: the RGB-D pipeline on
the sim's camera topics. Either way the tracker keeps identities (and carries the held
object with the hand), exactly as in one process.
"""

from __future__ import annotations

import threading
import time
from typing import Any

from marcer.perception import Tracker, create_mode
from marcer.plugins import PERCEPTION_MODES
from marcer.ros import names
from marcer.ros.codec import detection_to_wire, state_from_wire
from marcer.ros.env import rospy, sensor_msgs
from marcer.ros.mocap import MocapFeed, mocap_topics
from marcer.ros.node import Part
from marcer.ros.parts import camera
from marcer.ros.parts.camera import CameraFeed
from marcer.ros.wire import Awaited, JsonPublisher, serve, subscribe
from marcer.scene.detection import Detection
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
        self.ee: tuple[float, float, float] | None = (0.0, 0.0, 0.0)

    @property
    def layout(self) -> Layout:
        """The scene's geometry."""
        return self._layout

    def state(self) -> WorldState:
        """The true poses last published by the sim node."""
        if self.world is None:
            raise RuntimeError("no /sim/state received yet")
        return self.world

    @property
    def ready(self) -> bool:
        """Whether a /sim/state came."""
        return self.world is not None

    def take(self, d: dict[str, Any]) -> None:
        """Keep one /sim/state message."""
        world = state_from_wire(d["world"])
        ee = d["ee_position"]
        self.world, self.held = world, d.get("held")
        self.ee = (float(ee[0]), float(ee[1]), float(ee[2]))


class PerceptionPart(Part):
    """mocap or rgbd detections + tracking on /perception/detections; a fresh frame on request."""

    name = "perception"

    def __init__(self, spec: SceneSpec, mode: str = PERCEPTION_MODES.default,
                 rate_hz: float | None = None, noise_m: float = 0.0, robot_interface: str = "sim"):
        layout = Layout(spec)
        self.sim_feed = SimFeed(layout)
        self.feed: SimFeed | MocapFeed = self.sim_feed
        self.camera: CameraFeed | None = None
        self.mocap: MocapFeed | None = None
        if robot_interface == "ros":
            if mode != "mocap":
                raise ValueError(f"perception {mode!r} has no feed with --robot-interface ros "
                                 "(only mocap: the TransformStamped topics)")
            self.feed = self.mocap = MocapFeed(layout, mocap_topics(spec))
        # Each mode reads its own feed here: a new mode needs its topics wired in this node.
        if mode == "rgbd":
            self.camera = CameraFeed(layout)
            self.mode = create_mode(mode, self.camera, rate_hz=camera.CAMERA_HZ,
                                    cameras=[self.camera.camera])
            self.rate_hz = 2 * camera.CAMERA_HZ  # look for a new image twice a camera frame
        elif mode == "mocap":
            self.mode = create_mode(mode, self.feed, rate_hz=rate_hz, noise_m=noise_m)
            self.rate_hz = self.mode.rate_hz  # a frame each step
        else:
            PERCEPTION_MODES.check(mode)  # an unknown name: the message lists the known ones
            raise ValueError(f"perception mode {mode!r} has no feed in the ROS perception node")
        self.tracker = Tracker()
        self.tracker.seed(SceneGraph(spec, layout).detections())
        self.lock = threading.Lock()
        self.sim_up = (
            Awaited(f"{names.SIM_STATE} (the sim node)", lambda: self.feed.ready)
            if self.mocap is None else
            Awaited(f"a pose of every object on {names.MOCAP_PREFIX}/... (mocap)",
                    lambda: self.feed.ready))
        self.frames_up = Awaited(f"frames on {camera.COLOR} and {camera.DEPTH} (the sim node)",
                                 lambda: self.camera is None or self.camera.frame is not None)
        self._used = 0
        """Camera frames already turned into detections."""

    def start(self) -> None:
        """Topics and the detect service."""
        self.pub = JsonPublisher(names.DETECTIONS, "detections", queue_size=2)
        if self.mocap is not None:
            self.mocap.start()
            subscribe(names.DRIVER_STATE, "driver_state", self._on_driver, queue_size=1)
        else:
            subscribe(names.SIM_STATE, "sim_state", self.sim_feed.take, queue_size=1)
        if self.camera is not None:
            for topic, depth in ((camera.COLOR, False), (camera.DEPTH, True)):
                rospy.Subscriber(topic, sensor_msgs.Image, self._on_image, callback_args=depth,
                                 queue_size=1, buff_size=2**24)
        serve(names.DETECT, "detect", self._detect)

    def _on_driver(self, d: dict[str, Any]) -> None:
        """What the hand holds, by the robot_driver (mocap still sees the held object)."""
        self.feed.held = d.get("held")

    def _on_image(self, msg: Any, depth: bool) -> None:
        assert self.camera is not None
        try:
            self.camera.take(msg, depth)
        except ValueError as exc:
            rospy.logwarn("dropped a camera image: %s", exc)

    def step(self, dt: float) -> None:
        """Publish a frame at the mode's rate (rgbd: each new camera frame) once fed."""
        if not (self.sim_up() and self.frames_up()):
            return
        if self.camera is None or self.camera.frames > self._used:
            self.frame()

    def _detect(self, d: dict[str, Any]) -> dict[str, Any]:
        """A frame now; with the camera, from the next image pair (at most a second away)."""
        if self.camera is not None:
            wanted, end = self.camera.frames + 1, time.monotonic() + 1.0
            while self.camera.frames < wanted and time.monotonic() < end:
                time.sleep(0.01)
        return self.frame()

    def frame(self) -> dict[str, Any]:
        """Detect and track now, publish the frame and return it."""
        with self.lock:
            world = self.feed.state()
            held = self.feed.held
            if self.camera is not None:
                self._used = self.camera.frames
                self.camera.time_s = world.time_s
            if held and self.feed.ee is not None:
                self.tracker.carry(held, self.feed.ee, world.time_s)
            detections: list[Detection] = self.tracker.update(
                self.mode.detect(), world.time_s, keep=[held] if held else [])
            data = {"time_s": world.time_s, "held": held,
                    "detections": [detection_to_wire(d) for d in detections]}
        self.pub.publish(data)
        return data
