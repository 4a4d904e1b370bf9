"""Rigid transforms (position + quaternion x, y, z, w) and grasp-frame helpers, numpy only."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

Vec3 = tuple[float, float, float]
Quat = tuple[float, float, float, float]


@dataclass(frozen=True)
class Transform:
    """A pose in some frame: position (m) and quaternion x, y, z, w."""

    position: Vec3
    orientation: Quat = (0.0, 0.0, 0.0, 1.0)

    @property
    def rotation(self) -> Rotation:
        """The orientation as a scipy Rotation."""
        return Rotation.from_quat(self.orientation)

    @property
    def matrix(self) -> np.ndarray:
        """The 3x3 rotation matrix."""
        return self.rotation.as_matrix()

    def axis(self, i: int) -> np.ndarray:
        """The frame's i-th axis (0 = x, 1 = y, 2 = z) in the parent frame."""
        return self.matrix[:, i]

    def compose(self, other: Transform) -> Transform:
        """self * other: other expressed in the parent frame of self."""
        r = self.rotation
        pos = np.asarray(self.position) + r.apply(other.position)
        return Transform(_vec(pos), _quat((r * other.rotation).as_quat()))

    def inverse(self) -> Transform:
        """The inverse transform."""
        r = self.rotation.inv()
        return Transform(_vec(-r.apply(self.position)), _quat(r.as_quat()))

    def translated(self, d: np.ndarray | Vec3) -> Transform:
        """The same orientation, moved by d in the parent frame."""
        return Transform(_vec(np.asarray(self.position) + np.asarray(d)), self.orientation)

    @property
    def yaw_deg(self) -> float:
        """Rotation about z in degrees (meaningful for upright frames)."""
        return float(math.degrees(self.rotation.as_euler("xyz")[2]))


def _vec(a: np.ndarray | list[float]) -> Vec3:
    return (float(a[0]), float(a[1]), float(a[2]))


def _quat(a: np.ndarray | list[float]) -> Quat:
    return (float(a[0]), float(a[1]), float(a[2]), float(a[3]))


def yaw_quat(yaw_deg: float) -> Quat:
    """An upright orientation turned by yaw about z."""
    return _quat(Rotation.from_euler("z", yaw_deg, degrees=True).as_quat())


def top_down(position: Vec3, close_axis_deg: float) -> Transform:
    """A gripper pose pointing straight down whose fingers close along the given world angle.

    The Panda's grasp frame has z along the approach and the fingers moving along y;
    pointing down is a half turn about x, and then a yaw turns the closing axis.
    """
    yaw = math.radians(close_axis_deg) - math.pi / 2
    r = Rotation.from_euler("z", yaw) * Rotation.from_euler("x", math.pi)
    return Transform(position, _quat(r.as_quat()))


def side(position: Vec3, approach_deg: float, tilt_deg: float = 0.0) -> Transform:
    """A gripper pose approaching horizontally along a world angle, fingers closing sideways."""
    a = math.radians(approach_deg)
    z = np.array([math.cos(a), math.sin(a), 0.0])
    y = np.array([-math.sin(a), math.cos(a), 0.0])
    x = np.cross(y, z)
    r = Rotation.from_matrix(np.column_stack([x, y, z]))
    if tilt_deg:
        r = Rotation.from_rotvec(z * math.radians(tilt_deg)) * r
    return Transform(position, _quat(r.as_quat()))


def angle_between(a: Quat, b: Quat) -> float:
    """The rotation angle (rad) from one orientation to another."""
    return float((Rotation.from_quat(a).inv() * Rotation.from_quat(b)).magnitude())


def slerp(a: Transform, b: Transform, s: float) -> Transform:
    """Interpolate position linearly and orientation spherically, s in 0..1."""
    pos = (1 - s) * np.asarray(a.position) + s * np.asarray(b.position)
    rel = a.rotation.inv() * b.rotation
    r = a.rotation * Rotation.from_rotvec(rel.as_rotvec() * s)
    return Transform(_vec(pos), _quat(r.as_quat()))
