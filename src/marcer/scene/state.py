"""Snapshots of the physical state, as plain data: what the relations are computed from."""

from __future__ import annotations

from dataclasses import dataclass, field

from marcer.scene.spec import Vec3


@dataclass(frozen=True)
class ObjectState:
    """One object's true pose and motion."""

    name: str
    kind: str
    position: Vec3
    orientation: tuple[float, float, float, float]
    """Quaternion x, y, z, w."""
    dims: Vec3
    """Extents in the object's own frame (cylinders: d, d, h)."""
    linear_speed: float = 0.0
    angular_speed: float = 0.0


@dataclass(frozen=True)
class GripperState:
    """What the two fingers touch, and how far apart they are."""

    touching_left: frozenset[str] = frozenset()
    touching_right: frozenset[str] = frozenset()
    width_m: float = 0.0


@dataclass(frozen=True)
class WorldState:
    """All objects and the gripper at one simulation time."""

    time_s: float
    objects: dict[str, ObjectState]
    gripper: GripperState = field(default_factory=GripperState)
