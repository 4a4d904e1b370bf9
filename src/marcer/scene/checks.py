"""Cross-entry checks of a scene: names, references, stacks, reach, fit and overlap."""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass

from marcer.scene.layout import Layout, footprint_half_extents
from marcer.scene.spec import (
    NOT_SUPPORTING_KINDS,
    ObjectSpec,
    SceneError,
    SceneSpec,
)

_OVERLAP_TOLERANCE_M = 0.002


@dataclass(frozen=True)
class RobotFit:
    """What a scene must fit of its robot (the caller reads it from the robot's model)."""

    reach_m: float
    """Horizontal distance from the base within which objects may be placed."""
    gripper_opening_m: float
    """Widest object the open gripper fits around."""


def _label(section: str, index: int, name: str) -> str:
    return f"{section}[{index}] {name!r}"


def _entries(spec: SceneSpec) -> Iterable[tuple[str, str, list[str]]]:
    for i, s in enumerate(spec.surfaces):
        yield _label("surfaces", i, s.name), s.name, list(s.aliases)
        for j, lv in enumerate(s.levels or []):
            yield f"{_label('surfaces', i, s.name)}.levels[{j}] {lv.name!r}", lv.name, lv.aliases
    for i, z in enumerate(spec.zones):
        yield _label("zones", i, z.name), z.name, list(z.aliases)
    for i, o in enumerate(spec.objects):
        yield _label("objects", i, o.name), o.name, list(o.aliases)


def _check_names(spec: SceneSpec, file: str) -> None:
    seen: dict[str, str] = {}
    for entry, name, aliases in _entries(spec):
        for field, word in [("name", name), *(("aliases", a.lower()) for a in aliases)]:
            if word in seen:
                raise SceneError(f"name {word!r} is already used by {seen[word]}",
                                 file=file, entry=entry, field=field)
            seen[word] = entry


def _check_surfaces(spec: SceneSpec, layout: Layout, file: str) -> None:
    tables = {s.name for s in spec.surfaces if s.kind in ("table", "tray")}
    boards = {lv.name for s in spec.surfaces for lv in (s.levels or [])}
    for i, s in enumerate(spec.surfaces):
        entry = _label("surfaces", i, s.name)
        if s.kind == "shelf":
            if not s.levels:
                raise SceneError("a shelf needs at least one level", file=file, entry=entry,
                                 field="levels")
        elif s.levels:
            raise SceneError(f"only a shelf has levels, not a {s.kind}", file=file, entry=entry,
                             field="levels")
        if s.kind == "area":
            if s.on is None or s.on not in tables | boards:
                raise SceneError(f"an area must be on a table, tray or board; {s.on!r} is none",
                                 file=file, entry=entry, field="on")
            parent = layout.regions[s.on]
            hx, hy = s.size[0] / 2, s.size[1] / 2
            corners = [(s.center[0] + dx, s.center[1] + dy) for dx in (-hx, hx) for dy in (-hy, hy)]
            if not all(parent.contains_xy(x, y, -1e-6) for x, y in corners):
                raise SceneError(f"the area reaches beyond {s.on!r}", file=file, entry=entry,
                                 field="center")
        elif s.on is not None:
            raise SceneError("only an area rests on another surface", file=file, entry=entry,
                             field="on")
    for i, z in enumerate(spec.zones):
        if z.on is not None and z.on not in layout.regions:
            raise SceneError(f"{z.on!r} is not a surface, board or area", file=file,
                             entry=_label("zones", i, z.name), field="on")


def _check_references(spec: SceneSpec, layout: Layout, file: str) -> None:
    objects = {o.name: o for o in spec.objects}
    for i, o in enumerate(spec.objects):
        entry = _label("objects", i, o.name)
        if o.on in layout.shelves:
            boards = ", ".join(layout.shelves[o.on].boards)
            raise SceneError(f"{o.on!r} is a shelf: name one of its boards ({boards})",
                             file=file, entry=entry, field="on")
        if o.on not in objects and o.on not in layout.regions:
            what = "a zone, not a surface" if o.on in layout.zones else "nothing in the scene"
            raise SceneError(f"{o.on!r} is {what}", file=file, entry=entry, field="on")
        if o.on == o.name:
            raise SceneError("an object cannot rest on itself", file=file, entry=entry, field="on")
        if o.on in objects:
            base = objects[o.on]
            if base.kind in NOT_SUPPORTING_KINDS:
                raise SceneError(f"nothing can rest on {o.on!r}, a {base.kind}", file=file,
                                 entry=entry, field="on")
            if o.at is not None:
                raise SceneError(f"'at' is not used on an object: {o.name!r} is centred on "
                                 f"{o.on!r}", file=file, entry=entry, field="at")
        elif o.at is None:
            raise SceneError(f"give 'at' [x, y] on {o.on!r}", file=file, entry=entry, field="at")
    # Stack cycles: follow each chain of `on` until a surface or a repeat.
    for i, o in enumerate(spec.objects):
        chain, cur = [o.name], o.on
        while cur in objects:
            if cur in chain:
                loop = " -> ".join([*chain[chain.index(cur):], cur])
                raise SceneError(f"stack cycle: {loop}", file=file,
                                 entry=_label("objects", i, o.name), field="on")
            chain.append(cur)
            cur = objects[cur].on


def _check_sizes(o: ObjectSpec, entry: str, file: str, opening: float) -> None:
    s = o.size
    n: int | str = "edge" if isinstance(s, int | float) else len(s)  # one number: a cube
    want: tuple[int | str, ...] = {"block": ("edge", 3), "box": ("edge", 3),
                                   "sponge": ("edge", 3)}.get(o.kind, (2,))
    if n not in want:
        shape = "[diameter, height]" if o.kind not in ("block", "box", "sponge") else "[x, y, z]"
        raise SceneError(f"a {o.kind} has size {shape}", file=file, entry=entry, field="size")
    if min(o.dims) <= 0:
        raise SceneError("sizes must be positive", file=file, entry=entry, field="size")
    narrow = min(o.dims[0], o.dims[1])
    if narrow > opening:
        raise SceneError(f"{narrow * 100:.1f} cm across: wider than the gripper's "
                         f"{opening * 100:.0f} cm opening", file=file, entry=entry, field="size")


def _check_objects(spec: SceneSpec, layout: Layout, robot: RobotFit, file: str) -> None:
    for i, o in enumerate(spec.objects):
        entry = _label("objects", i, o.name)
        p = layout.placements[o.name]
        x, y, _ = p.position
        if o.on in layout.regions:
            region = layout.regions[o.on]
            if not region.contains_xy(x, y):
                raise SceneError(f"[{x:.2f}, {y:.2f}] is off {o.on!r}, which spans x "
                                 f"{region.bounds[0]:.2f}..{region.bounds[1]:.2f}, y "
                                 f"{region.bounds[2]:.2f}..{region.bounds[3]:.2f}",
                                 file=file, entry=entry, field="at")
        if math.hypot(x, y) > robot.reach_m:
            raise SceneError(f"out of the robot's reach ({math.hypot(x, y):.2f} m from its base,"
                             f" at most {robot.reach_m:.2f} m)", file=file, entry=entry,
                             field="at")
        ground = layout.regions.get(_ground_of(o.name, layout))
        if ground is not None and ground.kind == "board":
            free = layout.clearance_above(ground, x, y)
            top = p.position[2] + p.dims[2] / 2
            if top > ground.top + free:
                raise SceneError(f"too tall for {ground.name!r}: {free * 100:.0f} cm free below "
                                 "the board above", file=file, entry=entry, field="size")
    _check_overlaps(spec, layout, file)


def _ground_of(name: str, layout: Layout) -> str:
    cur = name
    while cur in layout.objects:
        cur = layout.objects[cur].on
    return cur


def _check_overlaps(spec: SceneSpec, layout: Layout, file: str) -> None:
    objs = spec.objects
    for i, a in enumerate(objs):
        pa = layout.placements[a.name]
        ha = footprint_half_extents(pa.dims, pa.yaw_deg)
        for b in objs[i + 1:]:
            pb = layout.placements[b.name]
            if a.on == b.name or b.on == a.name:
                continue
            za = (pa.position[2] - pa.dims[2] / 2, pa.position[2] + pa.dims[2] / 2)
            zb = (pb.position[2] - pb.dims[2] / 2, pb.position[2] + pb.dims[2] / 2)
            if za[1] <= zb[0] + _OVERLAP_TOLERANCE_M or zb[1] <= za[0] + _OVERLAP_TOLERANCE_M:
                continue
            hb = footprint_half_extents(pb.dims, pb.yaw_deg)
            gap_x = abs(pa.position[0] - pb.position[0]) - (ha[0] + hb[0])
            gap_y = abs(pa.position[1] - pb.position[1]) - (ha[1] + hb[1])
            if gap_x < -_OVERLAP_TOLERANCE_M and gap_y < -_OVERLAP_TOLERANCE_M:
                raise SceneError(f"overlaps {b.name!r}: objects cannot be inside each other",
                                 file=file, entry=_label("objects", i, a.name), field="at")


def check_scene(spec: SceneSpec, robot: RobotFit, file: str = "<scene>") -> Layout:
    """Check a parsed scene as a whole against its robot and return its layout; raise
    SceneError if unusable."""
    _check_names(spec, file)
    # Surfaces first: areas and zones refer to them; then objects can be placed.
    partial = SceneSpec.model_construct(**{**dict(spec), "objects": []})
    layout = Layout(partial)
    _check_surfaces(spec, layout, file)
    _check_references(spec, layout, file)
    # Sizes before the layout: it reads every object's extents (a [d] block has no y, z).
    for i, o in enumerate(spec.objects):
        _check_sizes(o, _label("objects", i, o.name), file, robot.gripper_opening_m)
    layout = Layout(spec)
    _check_objects(spec, layout, robot, file)
    return layout
