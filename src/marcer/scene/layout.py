"""Static geometry of a scene: the regions objects rest on, shelf frames, zones, start poses.

Pure geometry from the spec, shared by the simulator (to build bodies), the physical
relations (to know where each surface is) and the scene graph (surfaces never move).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from marcer.scene.spec import ObjectSpec, SceneSpec, SurfaceSpec, Vec2, Vec3

TABLE_THICKNESS_M = 0.04
BOARD_THICKNESS_M = 0.015
SHELF_PANEL_M = 0.012
TRAY_RIM_HEIGHT_M = 0.03
TRAY_RIM_M = 0.01
AREA_HEIGHT_M = 0.4
"""How high above an area an object's centre may be and still count as in it."""


@dataclass(frozen=True)
class Region:
    """A flat, axis-aligned place objects rest on: table top, shelf board, tray floor, area."""

    name: str
    kind: str
    """table | board | tray | area"""
    center: Vec2
    size: Vec2
    top: float
    """Height of the resting face (m)."""
    parent: str | None = None
    """The shelf of a board, the surface under an area."""
    aliases: tuple[str, ...] = ()

    def contains_xy(self, x: float, y: float, margin: float = 0.0) -> bool:
        """Whether (x, y) lies over the region, shrunk by margin on every side."""
        return (abs(x - self.center[0]) <= self.size[0] / 2 - margin
                and abs(y - self.center[1]) <= self.size[1] / 2 - margin)

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """(x_min, x_max, y_min, y_max)."""
        hx, hy = self.size[0] / 2, self.size[1] / 2
        return (self.center[0] - hx, self.center[0] + hx, self.center[1] - hy, self.center[1] + hy)


@dataclass(frozen=True)
class ShelfFrame:
    """A shelf: its footprint, which side faces the robot, and its boards from low to high."""

    name: str
    center: Vec2
    size: Vec2
    front_axis: int
    """0 when the open side faces the robot along x, 1 along y."""
    front_sign: int
    """+1 or -1: the direction, along front_axis, from the back to the open front."""
    boards: tuple[str, ...]
    height: float


@dataclass(frozen=True)
class ZoneBox:
    """A virtual box: centre on the ground plane, extents and the height of its bottom."""

    name: str
    center: Vec2
    size: Vec3
    bottom: float = 0.0
    on: str | None = None

    def contains(self, x: float, y: float, z: float) -> bool:
        """Whether a point lies inside the box."""
        return (abs(x - self.center[0]) <= self.size[0] / 2
                and abs(y - self.center[1]) <= self.size[1] / 2
                and self.bottom <= z <= self.bottom + self.size[2])


@dataclass(frozen=True)
class Placement:
    """Where an object starts: centre position, yaw and extents."""

    name: str
    position: Vec3
    yaw_deg: float
    dims: Vec3
    support: str


def overlaps(a: Region, b: Region) -> bool:
    """Whether two regions' footprints overlap (touching edges do not count)."""
    ax0, ax1, ay0, ay1 = a.bounds
    bx0, bx1, by0, by1 = b.bounds
    return ax0 < bx1 and bx0 < ax1 and ay0 < by1 and by0 < ay1


def footprint_half_extents(dims: Vec3, yaw_deg: float) -> Vec2:
    """Half extents along x and y of an object's footprint rotated by yaw."""
    c, s = abs(math.cos(math.radians(yaw_deg))), abs(math.sin(math.radians(yaw_deg)))
    return (0.5 * (dims[0] * c + dims[1] * s), 0.5 * (dims[0] * s + dims[1] * c))


def shelf_frame(surface: SurfaceSpec) -> ShelfFrame:
    """The frame of a shelf: its open side faces the robot at the origin."""
    cx, cy = surface.center
    axis = 0 if abs(cx) >= abs(cy) else 1
    toward_robot = -1 if surface.center[axis] > 0 else 1
    levels = sorted(surface.levels or [], key=lambda lv: lv.top)
    height = (levels[-1].top if levels else 0.0)
    return ShelfFrame(surface.name, surface.center, surface.size, axis, toward_robot,
                      tuple(lv.name for lv in levels), height)


def board_regions(surface: SurfaceSpec) -> list[Region]:
    """The boards of a shelf as regions, inside the side and back panels."""
    frame = shelf_frame(surface)
    a, s = frame.front_axis, frame.front_sign
    across = 1 - a
    back = surface.center[a] - s * surface.size[a] / 2 + s * SHELF_PANEL_M
    width = surface.size[across] - 2 * SHELF_PANEL_M
    out = []
    for lv in sorted(surface.levels or [], key=lambda lv: lv.top):
        depth = min(lv.depth or surface.size[a], surface.size[a]) - SHELF_PANEL_M
        mid_a = back + s * depth / 2
        center = [0.0, 0.0]
        size = [0.0, 0.0]
        center[a], center[across] = mid_a, surface.center[across]
        size[a], size[across] = depth, width
        out.append(Region(lv.name, "board", (center[0], center[1]), (size[0], size[1]), lv.top,
                          parent=surface.name, aliases=tuple(lv.aliases)))
    return out


def _tray_region(surface: SurfaceSpec) -> Region:
    inner = (surface.size[0] - 2 * TRAY_RIM_M, surface.size[1] - 2 * TRAY_RIM_M)
    return Region(surface.name, "tray", surface.center, inner, surface.top,
                  aliases=tuple(surface.aliases))


class Layout:
    """The static geometry of one scene: regions, shelves, zones and start placements."""

    def __init__(self, spec: SceneSpec):
        self.spec = spec
        self.regions: dict[str, Region] = {}
        self.shelves: dict[str, ShelfFrame] = {}
        self.zones: dict[str, ZoneBox] = {}
        for surface in spec.surfaces:
            if surface.kind in ("table", "tray"):
                self.regions[surface.name] = (
                    _tray_region(surface) if surface.kind == "tray" else
                    Region(surface.name, "table", surface.center, surface.size, surface.top,
                           aliases=tuple(surface.aliases)))
            elif surface.kind == "shelf":
                self.shelves[surface.name] = shelf_frame(surface)
                for board in board_regions(surface):
                    self.regions[board.name] = board
        for surface in spec.surfaces:
            if surface.kind == "area":
                parent = self.regions.get(surface.on or "")
                top = parent.top if parent else surface.top
                self.regions[surface.name] = Region(surface.name, "area", surface.center,
                                                    surface.size, top, parent=surface.on,
                                                    aliases=tuple(surface.aliases))
        for zone in spec.zones:
            self.zones[zone.name] = self.zone_box(zone.name, zone.center, zone.size, zone.on)
        self.objects: dict[str, ObjectSpec] = {o.name: o for o in spec.objects}
        self.placements: dict[str, Placement] = {}
        for obj in spec.objects:
            self._place(obj, set())

    def zone_box(self, name: str, center: Vec2, size: Vec3, on: str | None) -> ZoneBox:
        """A zone box resting on the named region (z = 0 when it names none)."""
        region = self.regions.get(on or "")
        return ZoneBox(name, center, size, region.top if region else 0.0, on)

    def _place(self, obj: ObjectSpec, seen: set[str]) -> Placement:
        if obj.name in self.placements:
            return self.placements[obj.name]
        if obj.name in seen:
            raise ValueError(f"stack cycle through {obj.name!r}")
        seen.add(obj.name)
        dx, dy, dz = obj.dims
        if obj.on in self.objects:
            base = self._place(self.objects[obj.on], seen)
            x, y, _ = base.position
            z = base.position[2] + base.dims[2] / 2 + dz / 2
        else:
            region = self.regions[obj.on]
            x, y = obj.at if obj.at is not None else region.center
            z = region.top + dz / 2
        placement = Placement(obj.name, (x, y, z), obj.yaw, (dx, dy, dz), obj.on)
        self.placements[obj.name] = placement
        return placement

    def support_regions(self) -> list[Region]:
        """Regions with geometry of their own (tables, trays, boards), not areas."""
        return [r for r in self.regions.values() if r.kind != "area"]

    def region_at(self, x: float, y: float, z: float | None = None) -> Region | None:
        """The highest non-area region over (x, y) whose top is at or below z."""
        best: Region | None = None
        for r in self.support_regions():
            if r.contains_xy(x, y) and (z is None or r.top <= z + 1e-6) and (
                    best is None or r.top > best.top):
                best = r
        return best

    def clearance_above(self, region: Region, x: float, y: float) -> float:
        """Free height above a point of a region, up to the underside of the next board."""
        free = math.inf
        for other in self.support_regions():
            if other.top > region.top and other.contains_xy(x, y):
                free = min(free, other.top - BOARD_THICKNESS_M - region.top)
        return free

    def names(self) -> list[str]:
        """Every name in the scene: surfaces, boards, areas, zones and objects."""
        return [*self.regions, *self.shelves, *self.zones, *self.objects]
