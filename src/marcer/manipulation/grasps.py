"""Generators: grasp poses for an object and place poses for the held object.

Top-down grasps close across a face narrow enough for the fingers; side grasps approach
horizontally from the robot's side (and straight into a shelf), which is what a board
with another board above it needs. Candidates come sorted by how little the wrist must
turn; IK and collision filter them later, in the task.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from marcer.manipulation.geometry import Transform, side, top_down, yaw_quat
from marcer.scene.layout import Layout, Region
from marcer.scene.placement import Footprint, free_spot
from marcer.scene.relations import Relations, world_aabb
from marcer.scene.spec import BOX_KINDS
from marcer.scene.state import ObjectState, WorldState

MAX_GRASP_WIDTH_M = 0.072
"""Widest face the 8 cm gripper closes around with room to spare."""
FINGER_BELOW_EE_M = 0.012
"""How far the fingertips reach below the grasp point (the Panda's; profiles say theirs)."""
HAND_HALF_THICKNESS_M = 0.035
"""Half the hand's extent across its fingers' plane (matters for side grasps)."""
PALM_BEHIND_EE_M = 0.035
PLACE_GAP_M = 0.004
"""How far above its support the held object is let go."""


@dataclass(frozen=True)
class Grasp:
    """A candidate grasp: the grasp-frame pose, its kind and the width it closes on."""

    pose: Transform
    kind: str
    """top | side"""
    width_m: float
    approach: tuple[float, float, float]
    """Unit direction the hand moves in to reach the grasp."""
    label: str


def _yaw(obj: ObjectState) -> float:
    return Transform(obj.position, obj.orientation).yaw_deg


def _wrap(deg: float) -> float:
    return (deg + 180.0) % 360.0 - 180.0


def top_grasps(obj: ObjectState, support_top: float,
               fingertips_m: float = FINGER_BELOW_EE_M) -> list[Grasp]:
    """Top-down grasps across each narrow horizontal axis, both hand orientations
    (fingertips_m: how far the fingertips reach past the grasp point)."""
    lo, hi = world_aabb(obj)
    h = float(hi[2] - lo[2])
    depth = min(0.03, max(h - 0.012, 0.01))
    z = max(float(hi[2]) - depth, support_top + fingertips_m + 0.008)
    theta = _yaw(obj)
    axes: list[tuple[float, float]] = []
    if obj.kind in BOX_KINDS:
        axes = [(theta, obj.dims[0]), (theta + 90.0, obj.dims[1])]
    else:
        axes = [(theta + a, obj.dims[0]) for a in range(0, 180, 30)]
    out = []
    for axis, width in axes:
        if width > MAX_GRASP_WIDTH_M:
            continue
        for flip in (0.0, 180.0):
            close = _wrap(axis + flip)
            pose = top_down((obj.position[0], obj.position[1], z), close)
            out.append(Grasp(pose, "top", width, (0.0, 0.0, -1.0), f"top {close:.0f}"))
    return out


def side_grasps(obj: ObjectState, support_top: float, extra_dirs: list[float]) -> list[Grasp]:
    """Horizontal grasps from the robot's side and from the given extra directions (deg)."""
    lo, hi = world_aabb(obj)
    h = float(hi[2] - lo[2])
    base_dir = math.degrees(math.atan2(obj.position[1], obj.position[0]))
    # Tall objects are held near the top so that the wide hand clears short neighbours.
    z = max(float(lo[2]) + max(min(h * 0.5, 0.07), h - 0.05),
            support_top + HAND_HALF_THICKNESS_M + 0.008)
    if z > float(hi[2]) - 0.01:
        return []
    dirs = [*extra_dirs, *(base_dir + d for d in (0.0, 25.0, -25.0, 50.0, -50.0))]
    theta = _yaw(obj)
    out = []
    for d in dirs:
        width, depth = float(obj.dims[0]), float(obj.dims[0])
        if obj.kind in BOX_KINDS:
            # Square up with a face: approach along the box axis nearest to d.
            k = round((d - theta) / 90.0)
            d = theta + 90.0 * k
            width = float(obj.dims[1] if k % 2 == 0 else obj.dims[0])
            depth = float(obj.dims[0] if k % 2 == 0 else obj.dims[1])
        if width > MAX_GRASP_WIDTH_M:
            continue
        a = np.array([math.cos(math.radians(d)), math.sin(math.radians(d)), 0.0])
        back = max(0.0, depth / 2 + 0.006 - PALM_BEHIND_EE_M)
        pos = np.array([obj.position[0], obj.position[1], z]) - a * back
        # Both rolls: the wrist then sits above or below the hand (matters under a board).
        for roll in (0.0, 180.0):
            pose = side((float(pos[0]), float(pos[1]), float(pos[2])), d, roll)
            out.append(Grasp(pose, "side", width, (float(a[0]), float(a[1]), 0.0),
                             f"side {_wrap(d):.0f} roll {roll:.0f}"))
    return _unique(out)


def _unique(grasps: list[Grasp]) -> list[Grasp]:
    seen, out = set(), []
    for g in grasps:
        if g.label not in seen:
            seen.add(g.label)
            out.append(g)
    return out


def grasp_candidates(obj: ObjectState, support_top: float, clearance_above_m: float,
                     prefer: str, extra_dirs: list[float],
                     fingertips_m: float = FINGER_BELOW_EE_M) -> list[Grasp]:
    """All grasp candidates in the order to try them."""
    tops = top_grasps(obj, support_top, fingertips_m)
    sides = side_grasps(obj, support_top, extra_dirs)
    base_dir = math.degrees(math.atan2(obj.position[1], obj.position[0]))
    # The least wrist twist first: a top grasp whose hand yaw matches the arm's direction.
    tops.sort(key=lambda g: abs(_wrap(g.pose.yaw_deg - base_dir)))
    top_room = clearance_above_m > (obj.dims[2] + 0.16)
    if prefer == "side" or not top_room:
        return sides + (tops if top_room else [])
    if prefer == "top":
        return tops + sides
    return tops + sides if obj.kind in ("block", "box", "sponge") else sides + tops


def support_name(layout: Layout, state: WorldState, name: str) -> str | None:
    """What the object rests on: an object or a region (None when it rests on nothing known)."""
    return Relations(layout, state).support_of(name)


def body_label(layout: Layout, name: str) -> str:
    """The name the world gives the bodies of a support: a board's shelf, an area's surface."""
    region = layout.regions.get(name)
    while region is not None and region.kind in ("board", "area") and region.parent:
        if region.kind == "board":
            return region.parent
        name = region.parent
        region = layout.regions.get(name)
    return name


def support_top(layout: Layout, objects: Mapping[str, ObjectState], support: str | None) -> float:
    """The height of a support's top face."""
    if support is None:
        return 0.0
    if support in objects:
        return float(world_aabb(objects[support])[1][2])
    return layout.regions[support].top


def occupied(region: Region, objects: Mapping[str, ObjectState],
             exclude: set[str]) -> list[Footprint]:
    """Footprints of objects standing on a region (tops of stacks included, via their base)."""
    out = []
    for n, o in objects.items():
        if n in exclude:
            continue
        lo, hi = world_aabb(o)
        if region.contains_xy(o.position[0], o.position[1], -0.05) and lo[2] < region.top + 0.3 \
                and hi[2] > region.top:
            out.append(Footprint((o.position[0], o.position[1]),
                                 (float(hi[0] - lo[0]) / 2, float(hi[1] - lo[1]) / 2)))
    return out


@dataclass(frozen=True)
class PlaceSpot:
    """Where the held object should stand: centre position and yaw."""

    position: tuple[float, float, float]
    yaw_deg: float

    def pose(self) -> Transform:
        """The object's pose at the spot."""
        return Transform(self.position, yaw_quat(self.yaw_deg))


def yaw_options(current_deg: float, square: bool, align_deg: float | None) -> list[float]:
    """Object yaws to try: aligned with what it stands on, else near its current yaw."""
    if align_deg is not None:
        opts = [align_deg + k * (90.0 if square else 60.0) for k in range(-2, 4)]
    else:
        steps = (0.0, 90.0, -90.0, 180.0, 45.0, -45.0) if square else tuple(
            float(d) for d in range(-150, 181, 30))
        opts = [current_deg + d for d in steps]
    opts.sort(key=lambda y: abs(_wrap(y - current_deg)))
    return [_wrap(y) for y in opts]


def region_spots(region: Region, held: ObjectState, yaws: list[float],
                 objects: Mapping[str, ObjectState], near: tuple[float, float] | None,
                 within: tuple[float, float, float, float] | None) -> list[PlaceSpot]:
    """Free spots on a region for each yaw, nearest the requested point (or the centre)."""
    others = occupied(region, objects, {held.name})
    spots: list[PlaceSpot] = []
    targets = [near] if near is not None else [None, _toward_robot(region, within),
                                                *_corners(region, within)]
    for target in targets:
        for yaw in yaws:
            for clearance in (0.035, 0.02):
                xy = free_spot(region, held.dims, yaw, others, near=target,
                               clearance_m=clearance, within=within)
                if xy is not None:
                    z = region.top + held.dims[2] / 2 + PLACE_GAP_M
                    spot = PlaceSpot((xy[0], xy[1], z), yaw)
                    if not any(_same(spot, o) for o in spots):
                        spots.append(spot)
                    break
    return spots


def _same(a: PlaceSpot, b: PlaceSpot) -> bool:
    return (math.dist(a.position[:2], b.position[:2]) < 0.01
            and abs(_wrap(a.yaw_deg - b.yaw_deg)) < 1.0)


def _corners(region: Region, within: tuple[float, float, float, float] | None,
             ) -> list[tuple[float, float]]:
    x0, x1, y0, y1 = within or region.bounds
    return [(x0, y0), (x0, y1), (x1, y0), (x1, y1)]


def _toward_robot(region: Region, within: tuple[float, float, float, float] | None,
                  ) -> tuple[float, float]:
    x0, x1, y0, y1 = within or region.bounds
    # The point of the region nearest the base (a far board's front edge).
    return (min(max(0.0, x0), x1), min(max(0.0, y0), y1))


def hand_twist_deg(ee: Transform) -> float:
    """How far a hand pose is turned from pointing along the arm's reach (deg, 0..180)."""
    z = ee.axis(2)
    axis = ee.axis(0) if z[2] < -0.7 else z  # top-down: the hand's x; side: its approach
    base = math.degrees(math.atan2(ee.position[1], ee.position[0]))
    return abs(_wrap(math.degrees(math.atan2(axis[1], axis[0])) - base))
