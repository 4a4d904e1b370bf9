"""Support and containment derived from perceived boxes, recomputed only where something moved.

The scene graph hands every perceived object to `DerivedRelations` and then calls
`settle()`, which recomputes the relations of the objects that moved past a small
threshold since their relations were last computed, and of those whose relations can
depend on them: the objects that rested on them, and the objects whose centre now lies
over them. Support candidates come from a uniform grid over footprints, so a frame costs
what moved and its neighbours, not every pair of objects.

Each object's relations are computed from its *anchor*: its box when it last moved past
the threshold. The result always equals a full recompute over the anchors; with a
threshold of 0 every change counts and it equals a full recompute over the latest boxes.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping
from dataclasses import dataclass

from marcer.scene.detection import BoxGeometry
from marcer.scene.layout import AREA_HEIGHT_M, Region, ZoneBox, footprint_half_extents
from marcer.scene.spatial import Box2, GridIndex

ON_TOLERANCE_M = 0.015
"""How far an object's underside may be from a top face and still rest on it (perceived poses)."""
OVER_MARGIN_M = 0.005
"""How far past a top face's edge an object's centre may be and still rest on it."""
MOVE_THRESHOLD_M = 0.0005
"""How far an object (a face, a corner) must move before its relations are recomputed."""
CELL_M = 0.1
"""Grid cell edge: about two tabletop objects wide."""
_SLACK_M = 1e-6
"""Footprint boxes are this much larger than exact, so rounding never drops a candidate."""


@dataclass(frozen=True)
class Derived:
    """One object's relations to the things around it."""

    support: str | None
    """What it rests on (an object, surface or board); None when held or unsupported."""
    inside: tuple[str, ...]
    """The zones, then the areas, that its centre lies in."""


@dataclass(frozen=True)
class Change:
    """An object whose relations changed in a settle."""

    name: str
    old: Derived | None
    """Before (None: new to the relations)."""
    new: Derived


def over(box: BoxGeometry, x: float, y: float, margin: float = OVER_MARGIN_M) -> bool:
    """Whether a world point lies over a box's top face (in the box's own frame)."""
    lx, ly = box.local_xy(x, y)
    return abs(lx) <= box.size_m[0] / 2 + margin and abs(ly) <= box.size_m[1] / 2 + margin


def top_face_box(box: BoxGeometry) -> Box2:
    """The world-axis box around every point `over` accepts for this box."""
    hx, hy = footprint_half_extents((box.size_m[0] + 2 * OVER_MARGIN_M,
                                     box.size_m[1] + 2 * OVER_MARGIN_M, box.size_m[2]),
                                    box.yaw_deg)
    x, y = box.position[0], box.position[1]
    return (x - hx - _SLACK_M, y - hy - _SLACK_M, x + hx + _SLACK_M, y + hy + _SLACK_M)


def moved_past(a: BoxGeometry, b: BoxGeometry, threshold_m: float) -> bool:
    """Whether b is more than threshold_m from a: its centre, a face, or a footprint corner."""
    # Written out, not looped: this runs for every object in every perception frame.
    pa, pb, sa, sb = a.position, b.position, a.size_m, b.size_m
    if max(abs(pa[0] - pb[0]), abs(pa[1] - pb[1]), abs(pa[2] - pb[2]),
           abs(sa[0] - sb[0]), abs(sa[1] - sb[1]), abs(sa[2] - sb[2])) > threshold_m:
        return True
    if a.yaw_deg == b.yaw_deg:
        return False
    corner_m = 0.5 * math.hypot(sb[0], sb[1])
    return abs(math.radians(a.yaw_deg - b.yaw_deg)) * corner_m > threshold_m


class DerivedRelations:
    """Each object's support and containers, kept up to date as objects move."""

    def __init__(self, regions: Mapping[str, Region], zones: Mapping[str, ZoneBox], *,
                 move_threshold_m: float = MOVE_THRESHOLD_M, cell_m: float = CELL_M):
        self._surfaces = [r for r in regions.values() if r.kind != "area"]
        self._areas = [r for r in regions.values() if r.kind == "area"]
        self._zones = zones
        """The graph's own zone table, read live (zone edits call zones_changed)."""
        self.move_threshold_m = move_threshold_m
        self._anchor: dict[str, BoxGeometry] = {}
        self._order: dict[str, int] = {}
        """When each object came: ties go to the earlier one, as a scan in belief order does."""
        self._counter = itertools.count()
        self._grid = GridIndex(cell_m)
        self._derived: dict[str, Derived] = {}
        self._resting_on: dict[str, set[str]] = {}
        self._held: str | None = None
        self._moved: set[str] = set()
        self._gone: set[str] = set()
        self._everything = False

    # -- changes in ------------------------------------------------------------------------
    def put(self, name: str, box: BoxGeometry) -> None:
        """Take an object's latest box; it counts only when new or moved past the threshold."""
        old = self._anchor.get(name)
        if old is not None and not moved_past(old, box, self.move_threshold_m):
            return
        if old is None:
            self._order[name] = next(self._counter)
        self._anchor[name] = box
        self._grid.put(name, top_face_box(box))
        self._moved.add(name)

    def remove(self, name: str) -> None:
        """Forget an object (no longer perceived)."""
        del self._anchor[name], self._order[name]
        self._grid.remove(name)
        self._moved.discard(name)
        self._gone.add(name)

    def set_held(self, name: str | None) -> None:
        """Record what the gripper holds: it rests on nothing and holds nothing up."""
        if name == self._held:
            return
        self._moved.update(n for n in (self._held, name) if n in self._anchor)
        self._held = name

    def zones_changed(self) -> None:
        """A zone was added, moved, resized or removed: every object's containers are due."""
        self._everything = True

    # -- recompute -------------------------------------------------------------------------
    def settle(self) -> list[Change]:
        """Recompute what moved and what depends on it; return whose relations changed."""
        todo = set(self._anchor) if self._everything else set(self._moved)
        for name in self._gone:
            todo |= self._resting_on.pop(name, set())
            self._unlink(name, self._derived.pop(name, None))
        for name in self._moved:
            todo |= self._resting_on.get(name, set())
            if name != self._held:
                todo |= self._over(name)
        self._moved.clear()
        self._gone.clear()
        self._everything = False
        changes = []
        for name in todo & self._anchor.keys():
            new = Derived(None if name == self._held else self._find_support(name),
                          self._containers_of(name))
            old = self._derived.get(name)
            if new != old:
                self._unlink(name, old)
                self._derived[name] = new
                if new.support is not None:
                    self._resting_on.setdefault(new.support, set()).add(name)
                changes.append(Change(name, old, new))
        return changes

    def _unlink(self, name: str, old: Derived | None) -> None:
        # What it rested on may be gone already, its own list with it.
        if old is not None and old.support in self._resting_on:
            self._resting_on[old.support].discard(name)

    def _over(self, name: str) -> set[str]:
        """The objects whose centre lies over this one's top face: those it may hold up."""
        box = top_face_box(self._anchor[name])
        return {n for n in self._grid.meeting(box) if n != name
                and box[0] <= self._anchor[n].position[0] <= box[2]
                and box[1] <= self._anchor[n].position[1] <= box[3]}

    def _find_support(self, name: str) -> str | None:
        """What it rests on: the object under it (in that object's frame), else a surface."""
        obj = self._anchor[name]
        x, y, _ = obj.position
        best: tuple[float, str] | None = None
        for other_name in sorted(self._grid.at(x, y), key=self._order.__getitem__):
            other = self._anchor[other_name]
            if other_name in (name, self._held) or other.top_z >= obj.top_z:
                continue
            gap = abs(obj.bottom_z - other.top_z)
            if gap <= ON_TOLERANCE_M and over(other, x, y) and (best is None or gap < best[0]):
                best = (gap, other_name)
        if best is not None:
            return best[1]
        for r in self._surfaces:
            # In the surface's frame: the centre over its top, the underside at its height.
            lx, ly, lz = x - r.center[0], y - r.center[1], obj.bottom_z - r.top
            inside = (abs(lx) <= r.size[0] / 2 + OVER_MARGIN_M
                      and abs(ly) <= r.size[1] / 2 + OVER_MARGIN_M)
            if inside and abs(lz) <= ON_TOLERANCE_M and (best is None or abs(lz) < best[0]):
                best = (abs(lz), r.name)
        return best[1] if best else None

    def _containers_of(self, name: str) -> tuple[str, ...]:
        obj = self._anchor[name]
        x, y, z = obj.position
        out = [zone.name for zone in self._zones.values() if zone.contains(x, y, z)]
        out += [r.name for r in self._areas
                if r.contains_xy(x, y) and r.top - ON_TOLERANCE_M <= obj.bottom_z
                and z <= r.top + AREA_HEIGHT_M]
        return tuple(out)
