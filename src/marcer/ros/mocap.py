"""Motion capture over ROS the way labs run it: one geometry_msgs/TransformStamped topic per
tracked body (vicon_bridge's /vicon/<subject>/<segment>), mapped to scene objects by the
scene file's `mocap:` table. The robot_sim node publishes them; the perception node reads
them (as `MocapFeed`, a TruthSource for the mocap perception mode).
"""

from __future__ import annotations

import threading
import time
from typing import Any

from marcer.ros import names
from marcer.ros.env import geometry_msgs, rospy
from marcer.scene.layout import Layout
from marcer.scene.spec import SceneSpec
from marcer.scene.state import ObjectState, WorldState


def mocap_topics(spec: SceneSpec) -> dict[str, str]:
    """Every object's pose topic: the scene's table, else /vicon/<name>/<name>."""
    out = {}
    for obj in spec.objects:
        subject = names.frame_name(obj.name)
        out[obj.name] = spec.mocap.get(obj.name, f"{names.MOCAP_PREFIX}/{subject}/{subject}")
    return out


def transform(position: tuple[float, float, float],
              orientation: tuple[float, float, float, float], stamp: Any,
              child: str, frame: str = "world") -> Any:
    """A TransformStamped for one tracked body."""
    (x, y, z), (qx, qy, qz, qw) = position, orientation
    msg = geometry_msgs.TransformStamped()
    msg.header.stamp, msg.header.frame_id, msg.child_frame_id = stamp, frame, child
    msg.transform.translation = geometry_msgs.Vector3(x=x, y=y, z=z)
    msg.transform.rotation = geometry_msgs.Quaternion(x=qx, y=qy, z=qz, w=qw)
    return msg


class MocapFeed:
    """The latest pose of every tracked object, from its TransformStamped topic.

    Kind and size come from the scene file (markers carry no shape). Time is the newest
    message's ROS time. An object never seen is left out, as a mocap system would.
    """

    def __init__(self, layout: Layout, topics: dict[str, str]):
        self._layout = layout
        self.topics = topics
        self._poses: dict[str, tuple[tuple[float, float, float],
                                     tuple[float, float, float, float]]] = {}
        self._time_s = 0.0
        self._lock = threading.Lock()
        self.heard = 0.0
        """time.monotonic() of the last message."""
        self.held: str | None = None
        """What the hand holds (the robot_driver says)."""
        self.ee: tuple[float, float, float] | None = None
        """Not known here: the held object is tracked by its own markers."""

    @property
    def layout(self) -> Layout:
        """The scene's geometry."""
        return self._layout

    def start(self) -> None:
        """Subscribe to every object's topic."""
        for name, topic in self.topics.items():
            rospy.Subscriber(topic, geometry_msgs.TransformStamped, self._take,
                             callback_args=name, queue_size=1)

    def _take(self, msg: Any, name: str) -> None:
        t, r = msg.transform.translation, msg.transform.rotation
        with self._lock:
            self._poses[name] = ((t.x, t.y, t.z), (r.x, r.y, r.z, r.w))
            self._time_s = max(self._time_s, msg.header.stamp.to_sec())
            self.heard = time.monotonic()

    @property
    def ready(self) -> bool:
        """Whether every object has been seen at least once."""
        return len(self._poses) == len(self.topics)

    def state(self) -> WorldState:
        """Every tracked object's last pose."""
        objects = self._layout.objects
        with self._lock:
            return WorldState(self._time_s, {
                name: ObjectState(name, objects[name].kind, pos, quat, objects[name].dims)
                for name, (pos, quat) in self._poses.items()})
