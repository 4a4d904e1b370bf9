"""A person acting on the world: putting an object somewhere by hand (tests, UI, ROS)."""

from __future__ import annotations

from marcer.scene.layout import Layout, Region
from marcer.scene.placement import Footprint, free_spot
from marcer.scene.relations import world_aabb
from marcer.sim.world import World

Bounds = tuple[float, float, float, float]


class MoveError(ValueError):
    """A person's move that cannot be done: unknown object or place, or no free spot."""


def move_object(world: World, layout: Layout, name: str, to: str | tuple[float, float]) -> None:
    """Move an object as a person would: onto a place at a free spot, or onto an object."""
    if name not in world.objects:
        raise MoveError(f"no object named {name!r}")
    dims = layout.placements[name].dims
    yaw = world.object_pose(name).yaw_deg
    x, y, z = _drop_point(world, layout, name, to, dims, yaw)
    world.teleport(name, (x, y, z + dims[2] / 2 + 0.001), yaw)


def _drop_point(world: World, layout: Layout, name: str, to: str | tuple[float, float],
                dims: tuple[float, float, float], yaw: float) -> tuple[float, float, float]:
    if not isinstance(to, str):
        region = layout.region_at(to[0], to[1])
        if region is None:
            raise MoveError(f"[{to[0]:.2f}, {to[1]:.2f}] is not over any surface")
        # Set down there, it rests on whatever already stands at that spot, never inside it.
        return (to[0], to[1], _top_under(world, name, to, max(dims[0], dims[1]) / 2,
                                         region.top))
    if to in world.objects:
        if to == name:
            raise MoveError(f"cannot put {name!r} on itself")
        pos = world.object_pose(to).position
        top = float(world_aabb(world.object_state(to))[1][2])
        return (pos[0], pos[1], top)
    region, within = _target_region(world, layout, to)
    spot = free_spot(region, dims, yaw, _occupied(world, name, region), within=within,
                     near=_center(within) if within else None)
    if spot is None:
        raise MoveError(f"no free spot for {name!r} on {to!r}")
    return (spot[0], spot[1], region.top)


def _top_under(world: World, name: str, xy: tuple[float, float], reach: float,
               floor: float) -> float:
    """The highest top among other objects within reach of a spot, or the floor's height."""
    top = floor
    for other in world.objects:
        if other == name:
            continue
        lo, hi = world_aabb(world.object_state(other))
        if lo[0] - reach < xy[0] < hi[0] + reach and lo[1] - reach < xy[1] < hi[1] + reach:
            top = max(top, float(hi[2]))
    return top


def _target_region(world: World, layout: Layout, to: str) -> tuple[Region, Bounds | None]:
    if to in world.zones:
        zone = world.zones[to]
        region = layout.regions.get(zone.on or "") or layout.region_at(*zone.center)
        if region is None:
            raise MoveError(f"zone {to!r} is not over any surface")
        if region.kind == "area":
            region = layout.regions[region.parent or ""]
        hx, hy = zone.size[0] / 2, zone.size[1] / 2
        cx, cy = zone.center
        return region, (cx - hx, cx + hx, cy - hy, cy + hy)
    if to in layout.shelves:
        return layout.regions[layout.shelves[to].boards[0]], None
    region = layout.regions.get(to)
    if region is None:
        raise MoveError(f"no zone, surface, board, area or object named {to!r}")
    if region.kind == "area":
        return layout.regions[region.parent or ""], region.bounds
    return region, None


def _occupied(world: World, name: str, region: Region) -> list[Footprint]:
    out = []
    for other in world.objects:
        if other == name:
            continue
        st = world.object_state(other)
        lo, hi = world_aabb(st)
        if hi[2] > region.top + 0.002 and lo[2] < region.top + 0.3:
            half = ((hi[0] - lo[0]) / 2, (hi[1] - lo[1]) / 2)
            out.append(Footprint((st.position[0], st.position[1]), half))
    return out


def _center(b: Bounds) -> tuple[float, float]:
    return ((b[0] + b[1]) / 2, (b[2] + b[3]) / 2)
