"""The scene graph: the system's shared belief about surfaces, zones, objects and the gripper.

A directed graph as in MARCER (with NetworkX's interface, `scene.digraph`; `g.to_networkx()`
gives the real one). Nodes are surfaces (tables, trays, shelves and their boards, marked
areas), zones, objects and the gripper; edges carry a `relation`:

| relation    | from → to                     | meaning                                  |
|-------------|-------------------------------|------------------------------------------|
| `supports`  | surface, board or object → object | the object rests on it               |
| `has_inside`| zone or area → object         | the object's centre lies inside          |
| `holds`     | gripper → object              | the robot holds it                       |
| `has_part`  | shelf → board, surface → area | static structure                         |

Built from the scene spec at start, then changed only by `update()` with perceived
detections (never from the simulator) and by zone edits. Relations are derived
geometrically from the perceived poses, in each surface's, object's or zone's own frame,
by `scene.derived`: only for the objects that moved (past a fraction of a millimetre) and
their neighbours, so a frame of a still scene costs little at any size.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

from marcer.scene.derived import MOVE_THRESHOLD_M, Change, DerivedRelations
from marcer.scene.detection import BoxGeometry, Detection
from marcer.scene.digraph import DiGraph
from marcer.scene.layout import Layout, Region, ZoneBox
from marcer.scene.spec import SceneSpec, Vec2, Vec3
from marcer.scene.state import ObjectState, WorldState

GRIPPER = "gripper"
BIG_WORDS = frozenset({"big", "large", "bigger", "larger", "biggest", "largest"})
SMALL_WORDS = frozenset({"small", "little", "smaller", "smallest", "tiny"})


@dataclass(frozen=True)
class ObjectBelief(BoxGeometry):
    """What the graph believes about one object: identity from the scene, pose from perception."""

    name: str
    kind: str
    color: str
    position: Vec3
    """Centre of its box, world frame (m)."""
    yaw_deg: float
    size_m: Vec3
    """Extents along its own x, y, z (m)."""
    categories: tuple[str, ...] = ()
    aliases: tuple[str, ...] = ()
    confidence: float = 1.0
    seen_s: float = 0.0
    """When perception last saw it (s)."""


def _rounded(v: Iterable[float], nd: int = 4) -> list[float]:
    return [round(float(x), nd) for x in v]


class SceneGraph:
    """Surfaces, zones, objects and the gripper, with relations and queries over perceived poses."""

    def __init__(self, spec: SceneSpec, layout: Layout | None = None, *,
                 move_threshold_m: float = MOVE_THRESHOLD_M):
        self.spec = spec
        self.layout = layout or Layout(spec)
        self.g = DiGraph()
        self.zones: dict[str, ZoneBox] = {}
        self.regions: dict[str, Region] = dict(self.layout.regions)
        self._objects: dict[str, ObjectBelief] = {}
        self._held: str | None = None
        self.time_s = 0.0
        self.stale = False
        """Whether perception has sent no frame for a while: poses may be old (see System)."""
        self._build_static()
        for zone in self.layout.zones.values():
            self._add_zone_node(zone)
        self._derived = DerivedRelations(self.regions, self.zones,
                                         move_threshold_m=move_threshold_m)
        for obj in spec.objects:
            pl = self.layout.placements[obj.name]
            belief = ObjectBelief(obj.name, obj.kind, obj.color_name, pl.position, pl.yaw_deg,
                                  pl.dims, tuple(obj.categories), tuple(obj.aliases))
            self._objects[obj.name] = belief
            self._derived.put(obj.name, belief)
            self.g.add_node(obj.name, type="object", kind=obj.kind)
        # Who the scene's objects are, for when one is lost from view and comes back.
        self._known: dict[str, ObjectBelief] = dict(self._objects)
        self.g.add_node(GRIPPER, type="gripper", kind="gripper")
        self._settle()

    def _build_static(self) -> None:
        for shelf in self.layout.shelves.values():
            self.g.add_node(shelf.name, type="surface", kind="shelf")
        for r in self.regions.values():
            self.g.add_node(r.name, type="surface", kind=r.kind)
        for r in self.regions.values():
            if r.parent and r.parent in self.g:
                self.g.add_edge(r.parent, r.name, relation="has_part")

    def _add_zone_node(self, zone: ZoneBox) -> None:
        self.zones[zone.name] = zone
        self.g.add_node(zone.name, type="zone", kind="zone")

    # -- perception in ------------------------------------------------------------------
    def update(self, detections: Iterable[Detection], time_s: float | None = None, *,
               remove_missing: bool = True) -> None:
        """Take perceived objects (tracked ids) as the new belief and update the relations.

        Known objects keep their scene identity (kind, colour, categories) and take the
        perceived pose and size (the held one keeps its size); unknown ids become new
        objects. With remove_missing, objects absent from the detections are dropped,
        except the one held.
        """
        seen: set[str] = set()
        objects, put = self._objects, self._derived.put
        for d in detections:
            seen.add(d.id)
            old = objects.get(d.id)
            if old is None:
                old = self._known.get(d.id)
                self.g.add_node(d.id, type="object", kind=(old or d).kind)
            if old is None:
                belief = ObjectBelief(d.id, d.kind, d.color, d.position, d.yaw_deg, d.size_m,
                                      confidence=d.confidence, seen_s=d.timestamp_s)
            else:
                # The held object is off its support: its perceived height is not its size.
                size = old.size_m if d.id == self._held else d.size_m
                # Built field by field: dataclasses.replace costs several times more, per object
                # per frame.
                belief = ObjectBelief(old.name, old.kind, old.color, d.position, d.yaw_deg, size,
                                      old.categories, old.aliases, d.confidence, d.timestamp_s)
            objects[d.id] = belief
            put(d.id, belief)
        # Every id seen is in the belief now: as many as seen means none is missing.
        if remove_missing and len(objects) > len(seen):
            for name in [n for n in objects if n not in seen and n != self._held]:
                del self._objects[name]
                self._derived.remove(name)
                self.g.remove_node(name)
        if time_s is not None:
            self.time_s = time_s
        self._settle()

    def set_held(self, name: str | None) -> None:
        """Record what the gripper holds (from the robot's own grasp state), or None."""
        if name is not None and name not in self._objects:
            raise KeyError(f"no object named {name!r}")
        if self._held is not None and self.g.has_edge(GRIPPER, self._held):
            self.g.remove_edge(GRIPPER, self._held)
        if name is not None:
            self.g.add_edge(GRIPPER, name, relation="holds")
        self._held = name
        self._derived.set_held(name)
        self._settle()

    # -- zones at run time ----------------------------------------------------------------
    def set_zone(self, name: str, center: Vec2, size: Vec3, on: str | None = None) -> ZoneBox:
        """Create or replace a zone (the person drew or dragged it); its bottom rests on `on`."""
        if name in self._objects or name in self.regions or name in self.layout.shelves:
            raise ValueError(f"{name!r} already names an object or surface")
        if on is not None and on not in self.regions:
            raise KeyError(f"no surface named {on!r}")
        zone = self.layout.zone_box(name, center, size, on)
        self._add_zone_node(zone)
        self._derived.zones_changed()
        self._settle()
        return zone

    def move_zone(self, name: str, center: Vec2) -> ZoneBox:
        """Move a zone to a new centre, keeping its size and surface."""
        z = self._zone(name)
        return self.set_zone(name, center, z.size, z.on)

    def resize_zone(self, name: str, size: Vec3) -> ZoneBox:
        """Give a zone new extents, keeping its centre and surface."""
        z = self._zone(name)
        return self.set_zone(name, z.center, size, z.on)

    def remove_zone(self, name: str) -> None:
        """Delete a zone and its relations."""
        self._zone(name)
        del self.zones[name]
        self.g.remove_node(name)
        self._derived.zones_changed()
        self._settle()

    def _zone(self, name: str) -> ZoneBox:
        try:
            return self.zones[name]
        except KeyError:
            raise KeyError(f"no zone named {name!r}") from None

    # -- relations ------------------------------------------------------------------------
    def _settle(self) -> None:
        """Recompute the relations that can have changed and rewrite only their edges."""
        for change in self._derived.settle():
            self._rewrite(change)

    def _rewrite(self, c: Change) -> None:
        old_support = c.old.support if c.old else None
        old_inside = set(c.old.inside) if c.old else set()
        if old_support != c.new.support:
            # An edge from a node removed this frame went with it: remove_edges_from skips it.
            self.g.remove_edges_from([(old_support, c.name)] if old_support else [])
            if c.new.support is not None:
                self.g.add_edge(c.new.support, c.name, relation="supports")
        self.g.remove_edges_from((p, c.name) for p in old_inside - set(c.new.inside))
        for place in c.new.inside:
            if place not in old_inside:
                self.g.add_edge(place, c.name, relation="has_inside")

    def _related(self, node: str, relation: str, out: bool = True) -> list[str]:
        edges = self.g.out_edges(node, data="relation") if out else self.g.in_edges(
            node, data="relation")
        return sorted((v if out else u) for u, v, r in edges if r == relation)

    def _check(self, name: str) -> str:
        if name not in self.g:
            raise KeyError(f"nothing named {name!r} in the scene graph")
        return name

    # -- queries --------------------------------------------------------------------------
    def supported_by(self, x: str) -> list[str]:
        """The objects resting directly on x (a shelf: on any of its boards)."""
        self._check(x)
        if x in self.layout.shelves:
            return sorted(o for b in self.layout.shelves[x].boards for o in self.supported_by(b))
        if x in self.regions and self.regions[x].kind == "area":
            # An area has no geometry: what rests in it rests on the surface under it.
            parent = self.regions[x].parent
            return [o for o in self.objects_in(x) if self.support_of(o) == parent]
        return self._related(x, "supports")

    def support_of(self, x: str) -> str | None:
        """What x rests on (an object, surface or board), or None (held, falling, unknown)."""
        found = self._related(self._check(x), "supports", out=False)
        return found[0] if found else None

    def objects_in(self, place: str) -> list[str]:
        """Objects inside a zone or area; on a surface, board or shelf: everything stacked on it."""
        self._check(place)
        if place in self.zones or (place in self.regions and self.regions[place].kind == "area"):
            return self._related(place, "has_inside")
        out: set[str] = set()
        todo = self.supported_by(place)
        while todo:
            o = todo.pop()
            if o not in out:
                out.add(o)
                todo.extend(self._related(o, "supports"))
        return sorted(out)

    def is_clear(self, x: str) -> bool:
        """Nothing rests on x."""
        return not self.supported_by(x)

    def held(self) -> str | None:
        """The object in the gripper, if any."""
        return self._held

    def object(self, name: str) -> ObjectBelief:
        """The belief about one object."""
        try:
            return self._objects[name]
        except KeyError:
            raise KeyError(f"no object named {name!r}") from None

    def detections(self) -> list[Detection]:
        """The current beliefs as detections under their names (to seed a tracker)."""
        return [Detection(o.name, o.kind, o.color, o.position, o.yaw_deg, o.size_m,
                          o.confidence, o.seen_s) for o in self._objects.values()]

    def surfaces(self) -> list[str]:
        """Names of the surfaces, shelves, boards and areas."""
        return [n for n, t in self.g.nodes(data="type") if t == "surface"]

    def resolve(self, word: str) -> str | None:
        """The node a name or alias refers to, or None."""
        w = " ".join(word.lower().split())
        if w in self.g:
            return w
        for o in self._objects.values():
            if w in o.aliases:
                return o.name
        for r in self.regions.values():
            if w in r.aliases:
                return r.name
        aliases = {a: z.name for z in self.spec.zones for a in z.aliases}
        aliases |= {a: s.name for s in self.spec.surfaces for a in s.aliases}
        return aliases.get(w) if aliases.get(w) in self.g else None

    def objects(self, kind: str | None = None, color: str | None = None,
                category: str | None = None, size: str | float | None = None) -> list[str]:
        """Names of the objects matching every given filter (size: big/small/medium or metres)."""
        found = [o for o in self._objects.values()
                 if (kind is None or o.kind == kind) and (color is None or o.color == color)
                 and (category is None or category in o.categories)]
        if size is not None and found:
            found = _by_size(found, size)
        return sorted(o.name for o in found)

    # -- out ------------------------------------------------------------------------------
    def edges(self, relation: str | None = None) -> list[tuple[str, str, str]]:
        """Every (from, to, relation) edge, optionally of one relation, sorted."""
        return sorted((u, v, r) for u, v, r in self.g.edges(data="relation")
                      if relation is None or r == relation)

    def snapshot(self) -> dict[str, Any]:
        """The whole belief as JSON-ready data."""
        objects = []
        for name, o in sorted(self._objects.items()):
            objects.append({
                "name": name, "kind": o.kind, "color": o.color, "categories": list(o.categories),
                "aliases": list(o.aliases),
                "position": _rounded(o.position), "yaw_deg": round(o.yaw_deg, 2),
                "size_m": _rounded(o.size_m), "confidence": round(o.confidence, 3),
                "seen_s": round(o.seen_s, 3), "support": self.support_of(name),
                "inside": self._related(name, "has_inside", out=False)})
        surfaces: list[dict[str, Any]] = [
            {"name": r.name, "kind": r.kind, "center": _rounded(r.center),
             "size": _rounded(r.size), "top": round(r.top, 4), "parent": r.parent}
            for r in self.regions.values()]
        surfaces += [{"name": s.name, "kind": "shelf", "center": _rounded(s.center),
                      "size": _rounded(s.size), "boards": list(s.boards)}
                     for s in self.layout.shelves.values()]
        zones = [{"name": z.name, "center": _rounded(z.center), "size": _rounded(z.size),
                  "bottom": round(z.bottom, 4), "on": z.on} for z in self.zones.values()]
        return {"time_s": round(self.time_s, 3), "held": self._held, "surfaces": surfaces,
                "zones": zones, "objects": objects,
                "edges": [{"from": u, "to": v, "relation": r} for u, v, r in self.edges()]}


def _by_size(found: list[ObjectBelief], size: str | float) -> list[ObjectBelief]:
    """Filter by a size word relative to the others found, or by an edge length in metres."""
    if isinstance(size, int | float):
        return [o for o in found if abs(max(o.size_m) - size) <= 0.25 * size]
    word = size.lower()
    vols = sorted(o.volume_m3 for o in found)
    if word in BIG_WORDS:
        return [o for o in found if o.volume_m3 >= 0.8 * vols[-1]]
    if word in SMALL_WORDS:
        return [o for o in found if o.volume_m3 <= 1.25 * vols[0]]
    if word == "medium":
        mid = vols[len(vols) // 2]
        return [o for o in found if 0.8 * mid <= o.volume_m3 <= 1.25 * mid]
    raise ValueError(f"unknown size {size!r} (expected big, small, medium or metres)")


def belief_state(graph: SceneGraph) -> WorldState:
    """The scene graph's objects as a WorldState snapshot, for motion planning."""
    objects = {}
    for name in graph.objects():
        o = graph.object(name)
        h = math.radians(o.yaw_deg) / 2
        objects[name] = ObjectState(name, o.kind, o.position, (0.0, 0.0, math.sin(h), math.cos(h)),
                                    o.size_m)
    return WorldState(graph.time_s, objects)
