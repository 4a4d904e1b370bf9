"""Physical relations computed from true poses: on, in, clear, holding.

These are the ground truth that scenario expectations and tests read. They take the
static layout and a WorldState snapshot, never the simulator itself.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from marcer.scene.layout import AREA_HEIGHT_M, Layout, ZoneBox
from marcer.scene.state import ObjectState, WorldState

ON_TOLERANCE_M = 0.012
"""How far a's bottom may be from b's top for a to rest on b."""
SETTLED_SPEED_M_S = 0.03
SETTLED_ANGULAR_RAD_S = 0.6


def _rotation(q: tuple[float, float, float, float]) -> np.ndarray:
    x, y, z, w = q
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


def world_aabb(obj: ObjectState) -> tuple[np.ndarray, np.ndarray]:
    """Axis-aligned bounds (min, max) of an object's box in the world frame."""
    half = np.abs(_rotation(obj.orientation)) @ (np.asarray(obj.dims) / 2)
    p = np.asarray(obj.position)
    return p - half, p + half


def is_upright(obj: ObjectState, tol_deg: float = 10.0) -> bool:
    """Whether the object's own z axis points up, within a tolerance."""
    return float(_rotation(obj.orientation)[2, 2]) >= np.cos(np.radians(tol_deg))


def is_settled(obj: ObjectState) -> bool:
    """Whether the object is (nearly) at rest."""
    return obj.linear_speed < SETTLED_SPEED_M_S and obj.angular_speed < SETTLED_ANGULAR_RAD_S


def _over_object(a: ObjectState, b: ObjectState) -> bool:
    """Whether a's centre lies over b's top face."""
    if is_upright(b):
        local = _rotation(b.orientation).T @ (np.asarray(a.position) - np.asarray(b.position))
        return bool(abs(local[0]) <= b.dims[0] / 2 and abs(local[1]) <= b.dims[1] / 2)
    lo, hi = world_aabb(b)
    return bool(lo[0] <= a.position[0] <= hi[0] and lo[1] <= a.position[1] <= hi[1])


class Relations:
    """Relations over one snapshot: ask on / inside / clear / holding by name."""

    def __init__(self, layout: Layout, state: WorldState,
                 zones: Mapping[str, ZoneBox] | None = None):
        self.layout = layout
        self.state = state
        self.zones = dict(layout.zones if zones is None else zones)
        self._bottoms = {n: float(world_aabb(o)[0][2]) for n, o in state.objects.items()}
        self._tops = {n: float(world_aabb(o)[1][2]) for n, o in state.objects.items()}

    def _obj(self, name: str) -> ObjectState:
        try:
            return self.state.objects[name]
        except KeyError:
            raise KeyError(f"no object named {name!r}") from None

    def rests_on(self, a: str, b: str) -> bool:
        """Geometric contact: a's bottom at b's top and a's centre over b (moving or not)."""
        oa = self._obj(a)
        x, y, _ = oa.position
        if b in self.state.objects:
            return (a != b and abs(self._bottoms[a] - self._tops[b]) <= ON_TOLERANCE_M
                    and _over_object(oa, self.state.objects[b]))
        if b in self.layout.shelves:
            return any(self.rests_on(a, board) for board in self.layout.shelves[b].boards)
        region = self.layout.regions.get(b)
        if region is None:
            raise KeyError(f"no object, surface, board or area named {b!r}")
        if region.kind == "area":
            return region.contains_xy(x, y) and self.rests_on(a, region.parent or "")
        return (abs(self._bottoms[a] - region.top) <= ON_TOLERANCE_M
                and region.contains_xy(x, y))

    def on(self, a: str, b: str) -> bool:
        """a rests on b (object, surface, board, shelf or area) and has settled."""
        return is_settled(self._obj(a)) and self.rests_on(a, b)

    def inside(self, a: str, place: str) -> bool:
        """a's centre lies inside the zone or area named place."""
        x, y, z = self._obj(a).position
        if place in self.zones:
            return self.zones[place].contains(x, y, z)
        region = self.layout.regions.get(place)
        if region is None:
            raise KeyError(f"no zone or area named {place!r}")
        return (region.contains_xy(x, y)
                and region.top - ON_TOLERANCE_M <= z <= region.top + AREA_HEIGHT_M)

    def clear(self, a: str) -> bool:
        """Nothing rests on a."""
        return not any(self.rests_on(b, a) for b in self.state.objects if b != a)

    def holding(self) -> str | None:
        """The object both fingers touch, if any."""
        both = self.state.gripper.touching_left & self.state.gripper.touching_right
        return min(both) if both else None

    def support_of(self, a: str) -> str | None:
        """What a rests on: an object first, else the highest region under it."""
        for b in self.state.objects:
            if b != a and self.rests_on(a, b):
                return b
        best = None
        for region in self.layout.support_regions():
            if self.rests_on(a, region.name) and (best is None or region.top > best.top):
                best = region
        return best.name if best else None
