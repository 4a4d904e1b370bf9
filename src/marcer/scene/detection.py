"""What perception reports and the belief is built from: one detected object (in the spirit of
vision_msgs/Detection3D) and its box geometry. Owned by the scene layer, so the belief never
imports the perception edge."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

Vec3 = tuple[float, float, float]


class BoxGeometry:
    """Heights, volume and local frame of an upright box with position, yaw_deg and size_m."""

    position: Vec3
    yaw_deg: float
    size_m: Vec3

    @property
    def bottom_z(self) -> float:
        """Height of the object's underside (m)."""
        return self.position[2] - self.size_m[2] / 2

    @property
    def top_z(self) -> float:
        """Height of the object's top face (m)."""
        return self.position[2] + self.size_m[2] / 2

    @property
    def volume_m3(self) -> float:
        """Volume of the bounding box (m^3)."""
        return self.size_m[0] * self.size_m[1] * self.size_m[2]

    def local_xy(self, x: float, y: float) -> tuple[float, float]:
        """A world point's x, y in this object's own frame (origin at its centre)."""
        c, s = math.cos(math.radians(self.yaw_deg)), math.sin(math.radians(self.yaw_deg))
        dx, dy = x - self.position[0], y - self.position[1]
        return (c * dx + s * dy, -s * dx + c * dy)


@dataclass(frozen=True)
class Detection(BoxGeometry):
    """One object seen at one time: identity, class, colour, pose and size (world frame)."""

    id: str
    """Track or object id; "" until the tracker assigns one (rgbd), the object's name (mocap)."""
    kind: str
    """The class: block | box | cylinder | cup | bottle | sponge (vision_msgs class_id)."""
    color: str
    """A named colour (red, green, ...)."""
    position: Vec3
    """Centre of the object's box in the world frame (m)."""
    yaw_deg: float
    """Rotation about the world z axis (deg); upright objects only."""
    size_m: Vec3
    """Extents along the object's own x, y and z axes (m)."""
    confidence: float = 1.0
    """0..1: how sure the mode is that this object is really there."""
    timestamp_s: float = 0.0
    """Simulation time of the frame the detection came from (s)."""
    camera: str = ""
    """The scene camera whose view gave this detection (the best of several); "" for mocap."""

    def with_id(self, new_id: str) -> Detection:
        """The same detection under another id."""
        return replace(self, id=new_id)
