"""Free spots: where an object of a given footprint fits on a region without overlapping others."""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass

from marcer.scene.layout import Region, footprint_half_extents
from marcer.scene.spec import Vec2, Vec3


@dataclass(frozen=True)
class Footprint:
    """An axis-aligned rectangle on the ground plane: centre and half extents (m)."""

    center: Vec2
    half: Vec2

    @classmethod
    def of(cls, center: Vec2, dims: Vec3, yaw_deg: float) -> Footprint:
        """The footprint of an object with extents dims, turned by yaw."""
        return cls(center, footprint_half_extents(dims, yaw_deg))

    def gap(self, other: Footprint) -> float:
        """Clearance to another footprint (negative when they overlap)."""
        gx = abs(self.center[0] - other.center[0]) - (self.half[0] + other.half[0])
        gy = abs(self.center[1] - other.center[1]) - (self.half[1] + other.half[1])
        return max(gx, gy)


def free_spot(region: Region, dims: Vec3, yaw_deg: float, occupied: Iterable[Footprint], *,
              near: Vec2 | None = None, clearance_m: float = 0.02, step_m: float = 0.01,
              edge_margin_m: float = 0.01, within: tuple[float, float, float, float] | None = None,
              ) -> Vec2 | None:
    """The free point of region nearest to `near` (default: its centre), or None if full.

    A spot is free when the object's footprint stays inside the region (and inside
    `within` = x_min, x_max, y_min, y_max, if given) and keeps `clearance_m` from every
    occupied footprint.
    """
    half = footprint_half_extents(dims, yaw_deg)
    x0, x1, y0, y1 = region.bounds
    if within is not None:
        x0, x1 = max(x0, within[0]), min(x1, within[1])
        y0, y1 = max(y0, within[2]), min(y1, within[3])
    x0, x1 = x0 + half[0] + edge_margin_m, x1 - half[0] - edge_margin_m
    y0, y1 = y0 + half[1] + edge_margin_m, y1 - half[1] - edge_margin_m
    if x0 > x1 or y0 > y1:
        return None
    target = near or ((x0 + x1) / 2, (y0 + y1) / 2)
    others = list(occupied)
    nx, ny = int((x1 - x0) / step_m) + 1, int((y1 - y0) / step_m) + 1
    candidates = [(x0 + i * (x1 - x0) / max(nx - 1, 1), y0 + j * (y1 - y0) / max(ny - 1, 1))
                  for i in range(nx) for j in range(ny)]
    candidates.sort(key=lambda c: math.hypot(c[0] - target[0], c[1] - target[1]))
    for c in candidates:
        fp = Footprint(c, half)
        if all(fp.gap(o) >= clearance_m for o in others):
            return c
    return None
