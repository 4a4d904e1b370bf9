"""The scene's static boxes: table tops, tray bottoms and rims, shelf boards and panels, areas.

Pure geometry from the layout (no pybullet, no ROS), the one definition that both the
simulator (`marcer.sim.world`, which makes a body of each box) and the RViz markers
(`marcer.ros.visual`) build from, so what is drawn is what the physics collides with.

Thicknesses that the layout itself needs (tables, boards, panels, rims) live in
`marcer.scene.layout`; what only the bodies need lives here.
"""

from __future__ import annotations

from dataclasses import dataclass

from marcer.scene.layout import (
    BOARD_THICKNESS_M,
    SHELF_PANEL_M,
    TABLE_THICKNESS_M,
    TRAY_RIM_HEIGHT_M,
    TRAY_RIM_M,
    Layout,
)
from marcer.scene.spec import SurfaceSpec, Vec3

RGBA = tuple[float, float, float, float]

WOOD: RGBA = (0.62, 0.47, 0.32, 1.0)
"""Table tops."""
SHELF_WOOD: RGBA = (0.55, 0.38, 0.22, 1.0)
"""Shelf boards and panels."""
TRAY_RGBA: RGBA = (0.3, 0.3, 0.3, 1.0)
"""Tray bottoms and rims."""
AREA_RGBA: RGBA = (0.3, 0.3, 0.35, 1.0)
"""Marked areas."""

TRAY_BOTTOM_M = 0.01
"""A tray's bottom plate, under its top."""
AREA_THICKNESS_M = 0.0015
AREA_LIFT_M = 0.0008
"""A marked area is drawn a hair above the surface it lies on."""


@dataclass(frozen=True)
class StaticBox:
    """One axis-aligned box of static scene geometry (a table top, board, panel, rim, area)."""

    name: str
    """The surface it belongs to."""
    center: Vec3
    """Box centre, world frame (m)."""
    size: Vec3
    """Full extents along x, y, z (m)."""
    rgba: RGBA
    """Colour, red, green, blue and alpha in [0, 1]."""
    collide: bool = True
    """False for a box that is drawn only (a marked area): objects rest on what is under it."""


def _table(s: SurfaceSpec) -> list[StaticBox]:
    return [StaticBox(s.name, (s.center[0], s.center[1], s.top - TABLE_THICKNESS_M / 2),
                      (s.size[0], s.size[1], TABLE_THICKNESS_M), WOOD)]


def _tray(s: SurfaceSpec) -> list[StaticBox]:
    (cx, cy), (sx, sy) = s.center, s.size
    out = [StaticBox(s.name, (cx, cy, s.top - TRAY_BOTTOM_M / 2), (sx, sy, TRAY_BOTTOM_M),
                     TRAY_RGBA)]
    zc, rim, h = s.top + TRAY_RIM_HEIGHT_M / 2, TRAY_RIM_M, TRAY_RIM_HEIGHT_M
    for side in (1, -1):
        out.append(StaticBox(s.name, (cx + side * (sx - rim) / 2, cy, zc), (rim, sy, h), TRAY_RGBA))
    for side in (1, -1):
        out.append(StaticBox(s.name, (cx, cy + side * (sy - rim) / 2, zc), (sx, rim, h), TRAY_RGBA))
    return out


def _shelf(layout: Layout, s: SurfaceSpec) -> list[StaticBox]:
    """The boards (low to high, ending at the back panel), then the back and two side panels,
    from the floor up to the highest board."""
    frame = layout.shelves[s.name]
    a, sign, height = frame.front_axis, frame.front_sign, frame.height
    across = 1 - a
    out = []
    for board in frame.boards:
        r = layout.regions[board]
        out.append(StaticBox(s.name, (r.center[0], r.center[1], r.top - BOARD_THICKNESS_M / 2),
                             (r.size[0], r.size[1], BOARD_THICKNESS_M), SHELF_WOOD))
    back, back_size = [s.center[0], s.center[1], height / 2], [0.0, 0.0, height]
    back[a] = s.center[a] - sign * (s.size[a] / 2 - SHELF_PANEL_M / 2)
    back_size[a], back_size[across] = SHELF_PANEL_M, s.size[across]
    out.append(StaticBox(s.name, (back[0], back[1], back[2]),
                         (back_size[0], back_size[1], back_size[2]), SHELF_WOOD))
    for side in (-1, 1):
        c, size = [s.center[0], s.center[1], height / 2], [0.0, 0.0, height]
        c[across] = s.center[across] + side * (s.size[across] / 2 - SHELF_PANEL_M / 2)
        size[a], size[across] = s.size[a], SHELF_PANEL_M
        out.append(StaticBox(s.name, (c[0], c[1], c[2]), (size[0], size[1], size[2]),
                             SHELF_WOOD))
    return out


def _area(layout: Layout, s: SurfaceSpec) -> list[StaticBox]:
    top = layout.regions[s.name].top
    return [StaticBox(s.name, (s.center[0], s.center[1], top + AREA_LIFT_M),
                      (s.size[0], s.size[1], AREA_THICKNESS_M), AREA_RGBA, collide=False)]


def static_boxes(layout: Layout) -> list[StaticBox]:
    """The scene's static boxes: the surfaces in spec order, then the marked areas.

    The order is the simulator's body order (its body ids follow it).
    """
    out: list[StaticBox] = []
    for s in layout.spec.surfaces:
        if s.kind == "table":
            out += _table(s)
        elif s.kind == "tray":
            out += _tray(s)
        elif s.kind == "shelf":
            out += _shelf(layout, s)
    for s in layout.spec.surfaces:
        if s.kind == "area":
            out += _area(layout, s)
    return out
