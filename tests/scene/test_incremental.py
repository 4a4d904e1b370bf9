"""The incremental scene graph against a full O(n^2) recompute, over random scenes and moves.

The reference below is the scene graph's relation code as it was before relations became
incremental: every object against every other, every frame. Seeded random scenes (a
table with an area and a tray, a two-board shelf, zones; blocks and boxes at random yaw,
stacked) go through random sequences of moves: onto the table, onto other objects near
the edges of their top faces and of the height tolerance, into the shelf and the tray,
into the air, onto another object's exact pose (ties), tiny jitter; objects leave view
and come back, new ones appear, the gripper takes and releases objects, zones are drawn,
moved, resized and removed. After every step the graph's edges must equal the
reference's.
"""

from __future__ import annotations

import math
import random
from collections.abc import Iterable, Mapping
from dataclasses import replace

import pytest

from marcer.scene.derived import MOVE_THRESHOLD_M, ON_TOLERANCE_M, OVER_MARGIN_M, moved_past
from marcer.scene.detection import BoxGeometry, Detection
from marcer.scene.graph import GRIPPER, SceneGraph
from marcer.scene.layout import AREA_HEIGHT_M, Region, ZoneBox
from marcer.scene.spatial import GridIndex
from marcer.scene.spec import SceneSpec

Edge = tuple[str, str, str]


# -- the reference: a full recompute, every pair -------------------------------------------
def _over(b: BoxGeometry, x: float, y: float) -> bool:
    lx, ly = b.local_xy(x, y)
    return (abs(lx) <= b.size_m[0] / 2 + OVER_MARGIN_M
            and abs(ly) <= b.size_m[1] / 2 + OVER_MARGIN_M)


def _support(name: str, objs: Mapping[str, BoxGeometry], held: str | None,
             regions: Iterable[Region]) -> str | None:
    obj = objs[name]
    x, y, _ = obj.position
    best: tuple[float, str] | None = None
    for other_name, other in objs.items():
        if other_name in (name, held) or other.top_z >= obj.top_z:
            continue
        gap = abs(obj.bottom_z - other.top_z)
        if gap <= ON_TOLERANCE_M and _over(other, x, y) and (best is None or gap < best[0]):
            best = (gap, other_name)
    if best is not None:
        return best[1]
    for r in regions:
        if r.kind == "area":
            continue
        lx, ly, lz = x - r.center[0], y - r.center[1], obj.bottom_z - r.top
        over = abs(lx) <= r.size[0] / 2 + OVER_MARGIN_M and abs(ly) <= r.size[1] / 2 + OVER_MARGIN_M
        if over and abs(lz) <= ON_TOLERANCE_M and (best is None or abs(lz) < best[0]):
            best = (abs(lz), r.name)
    return best[1] if best else None


def reference_edges(objs: Mapping[str, BoxGeometry], held: str | None,
                    regions: Mapping[str, Region], zones: Mapping[str, ZoneBox]) -> set[Edge]:
    """Every relation edge from scratch (objects in belief order, for ties)."""
    out: set[Edge] = {(r.parent, r.name, "has_part") for r in regions.values() if r.parent}
    if held is not None:
        out.add((GRIPPER, held, "holds"))
    for name, obj in objs.items():
        if name != held:
            s = _support(name, objs, held, regions.values())
            if s is not None:
                out.add((s, name, "supports"))
        x, y, z = obj.position
        out |= {(zn.name, name, "has_inside") for zn in zones.values() if zn.contains(x, y, z)}
        out |= {(r.name, name, "has_inside") for r in regions.values()
                if r.kind == "area" and r.contains_xy(x, y)
                and r.top - ON_TOLERANCE_M <= obj.bottom_z and z <= r.top + AREA_HEIGHT_M}
    return out


def _graph_edges(g: SceneGraph) -> set[Edge]:
    return set(g.edges())


def _beliefs(g: SceneGraph) -> dict[str, BoxGeometry]:
    return {d.id: d for d in g.detections()}


# -- random scenes and moves ---------------------------------------------------------------
def random_scene(rng: random.Random, n: int) -> SceneSpec:
    """A table (with an area and a zone), a tray and a shelf; n objects, some stacked."""
    objects: list[dict[str, object]] = []
    for k in range(n):
        yaw = round(rng.uniform(-90, 90), 2)
        if rng.random() < 0.7:
            size: object = round(rng.uniform(0.03, 0.06), 4)
            kind = "block"
        else:
            size = [round(rng.uniform(0.03, 0.07), 4) for _ in range(3)]
            kind = "box"
        obj: dict[str, object] = {"name": f"o{k}", "kind": kind, "color": "red", "size": size,
                                  "yaw": yaw}
        if objects and rng.random() < 0.35:
            obj["on"] = rng.choice(objects)["name"]
        else:
            obj["on"] = "table"
            obj["at"] = [round(rng.uniform(0.32, 0.68), 4), round(rng.uniform(-0.38, 0.38), 4)]
        objects.append(obj)
    # Validated field by field only: random objects may overlap, as perceived ones can.
    return SceneSpec.model_validate({
        "name": "random", "user": {"position": [1.2, 0.0]},
        "surfaces": [
            {"name": "table", "kind": "table", "center": [0.5, 0.0], "size": [0.4, 0.8]},
            {"name": "tray", "kind": "tray", "center": [0.0, -0.55], "size": [0.2, 0.2],
             "top": 0.01},
            {"name": "shelf", "kind": "shelf", "center": [0.0, 0.6], "size": [0.36, 0.36],
             "levels": [{"name": "bottom shelf", "top": 0.02},
                        {"name": "top shelf", "top": 0.30, "depth": 0.14}]},
            {"name": "mat", "kind": "area", "on": "table", "center": [0.55, 0.1],
             "size": [0.15, 0.15]}],
        "zones": [{"name": "zone 1", "center": [0.45, -0.2], "size": [0.15, 0.15, 0.2],
                   "on": "table"}],
        "objects": objects,
    })


class Mover:
    """Random changes to a graph's belief, applied through its public calls."""

    def __init__(self, rng: random.Random, g: SceneGraph):
        self.rng, self.g = rng, g
        self.hidden: dict[str, Detection] = {}
        self.made = 0

    def _pose_on(self, d: Detection) -> tuple[float, float, float]:
        """A new centre for d: on something, near the edges of its face and tolerance."""
        rng, g = self.rng, self.g
        h = d.size_m[2]
        gap = rng.choice([0.0, 0.0, rng.uniform(-0.02, 0.02),
                          rng.choice([-1, 1]) * (ON_TOLERANCE_M + rng.uniform(-1e-3, 1e-3))])
        others = [o for o in g.detections() if o.id != d.id]
        pick = rng.random()
        if pick < 0.4 and others:
            base = rng.choice(others)
            edge = rng.choice([0.3, 0.9, 1.0, 1.1])
            lx = rng.uniform(-1, 1) * (base.size_m[0] / 2 + OVER_MARGIN_M) * edge
            ly = rng.uniform(-1, 1) * (base.size_m[1] / 2 + OVER_MARGIN_M) * edge
            if rng.random() < 0.3:  # right on the rim of what counts as over it
                lx = rng.choice([-1, 1]) * (base.size_m[0] / 2 + OVER_MARGIN_M)
            c, s = math.cos(math.radians(base.yaw_deg)), math.sin(math.radians(base.yaw_deg))
            x, y = base.position[0] + c * lx - s * ly, base.position[1] + s * lx + c * ly
            return x, y, base.top_z + h / 2 + gap
        r = rng.choice([g.regions[n] for n in ("table", "tray", "bottom shelf", "top shelf")])
        x = r.center[0] + rng.uniform(-0.55, 0.55) * r.size[0]
        y = r.center[1] + rng.uniform(-0.55, 0.55) * r.size[1]
        if pick > 0.9:
            return x, y, rng.uniform(0.05, 0.5)  # in the air
        return x, y, r.top + h / 2 + gap

    def moved(self, d: Detection) -> Detection:
        """d somewhere else, jittered, or on another object's exact pose."""
        rng = self.rng
        kind = rng.random()
        if kind < 0.15:  # tiny jitter, below and about the threshold
            e = rng.choice([1e-5, 2e-4, 1e-3])
            pos = tuple(v + rng.uniform(-e, e) for v in d.position)
            return replace(d, position=pos, yaw_deg=d.yaw_deg + rng.uniform(-e, e))  # type: ignore[arg-type]
        if kind < 0.22:  # perceived on top of another: equal candidates for what rests there
            twin = rng.choice(self.g.detections())
            return replace(d, position=twin.position, yaw_deg=twin.yaw_deg, size_m=twin.size_m)
        yaw = d.yaw_deg if rng.random() < 0.5 else rng.uniform(-180, 180)
        return replace(d, position=self._pose_on(d), yaw_deg=yaw)

    def step(self) -> None:
        """One random event: a perception frame, a grasp or release, or a zone edit."""
        rng, g = self.rng, self.g
        event = rng.random()
        if event < 0.1:
            held = g.held()
            if held is None:
                g.set_held(rng.choice(g.objects()))
            else:
                g.set_held(None)
            return
        if event < 0.17:
            self._zone_edit()
            return
        dets = g.detections()
        for i in rng.sample(range(len(dets)), k=min(len(dets), rng.randint(1, 4))):
            dets[i] = self.moved(dets[i])
        held = g.held()
        if held is not None:  # carried through the air
            dets = [replace(d, position=(d.position[0] + 0.01, d.position[1], 0.3))
                    if d.id == held else d for d in dets]
        if rng.random() < 0.15 and len(dets) > 2:  # out of view, often from under a stack
            bases = [d for d in dets if d.id != held and g.supported_by(d.id)]
            gone = rng.choice(bases if bases and rng.random() < 0.5
                              else [d for d in dets if d.id != held])
            self.hidden[gone.id] = gone
            dets.remove(gone)
        if self.hidden and rng.random() < 0.3:  # back in view
            back = self.hidden.pop(rng.choice(sorted(self.hidden)))
            dets.append(self.moved(back))
        if rng.random() < 0.05:  # something new
            self.made += 1
            dets.append(Detection(f"new {self.made}", "block", "blue", (0.5, 0.0, 0.02), 0.0,
                                  (0.04, 0.04, 0.04)))
            dets[-1] = self.moved(dets[-1])
        rng.shuffle(dets)
        g.update(dets, time_s=g.time_s + 0.1)

    def _zone_edit(self) -> None:
        rng, g = self.rng, self.g
        name = rng.choice(["zone 1", "zone 2", "zone 3"])
        center = (rng.uniform(0.35, 0.65), rng.uniform(-0.35, 0.35))
        if name in g.zones and rng.random() < 0.3:
            g.remove_zone(name)
        elif name in g.zones and rng.random() < 0.5:
            g.move_zone(name, center)
        else:
            g.set_zone(name, center, (rng.uniform(0.05, 0.3), rng.uniform(0.05, 0.3),
                                      rng.uniform(0.02, 0.3)), on="table")


@pytest.mark.parametrize("seed", range(30))
def test_incremental_equals_full_recompute(seed: int) -> None:
    """Threshold 0: after every step, exactly the edges of a full recompute."""
    rng = random.Random(seed)
    g = SceneGraph(random_scene(rng, rng.randint(3, 25)), move_threshold_m=0.0)
    mover = Mover(rng, g)
    assert _graph_edges(g) == reference_edges(_beliefs(g), g.held(), g.regions, g.zones)
    for step in range(60):
        mover.step()
        want = reference_edges(_beliefs(g), g.held(), g.regions, g.zones)
        assert _graph_edges(g) == want, f"seed {seed}, step {step}"


@pytest.mark.parametrize("seed", range(15))
def test_threshold_relations_follow_the_anchors(seed: int) -> None:
    """Default threshold: exactly a full recompute over each object's pose when it last
    moved past the threshold (jitter below it leaves the relations as they were)."""
    rng = random.Random(1000 + seed)
    g = SceneGraph(random_scene(rng, rng.randint(3, 25)))
    anchors: dict[str, BoxGeometry] = {}

    def follow() -> dict[str, BoxGeometry]:
        latest = _beliefs(g)
        for name, b in latest.items():
            if name not in anchors or moved_past(anchors[name], b, MOVE_THRESHOLD_M):
                anchors[name] = b
        for name in [n for n in anchors if n not in latest]:
            del anchors[name]  # out of view: when it returns, it is new
        return {n: anchors[n] for n in latest}

    mover = Mover(rng, g)
    assert _graph_edges(g) == reference_edges(follow(), g.held(), g.regions, g.zones)
    for step in range(60):
        mover.step()
        want = reference_edges(follow(), g.held(), g.regions, g.zones)
        assert _graph_edges(g) == want, f"seed {seed}, step {step}"


def test_jitter_below_the_threshold_changes_nothing() -> None:
    g = SceneGraph(random_scene(random.Random(5), 12))
    before = _graph_edges(g)
    g.update([replace(d, position=(d.position[0] + 1e-4, d.position[1], d.position[2] - 1e-4))
              for d in g.detections()])
    assert _graph_edges(g) == before
    start_x = g.layout.placements["o0"].position[0]
    assert g.object("o0").position[0] == pytest.approx(start_x + 1e-4)  # the belief moved


def test_grid_index_points_and_boxes() -> None:
    grid = GridIndex(cell_m=0.1)
    grid.put("a", (0.0, 0.0, 0.25, 0.05))
    grid.put("b", (-0.3, -0.3, -0.21, -0.2))
    assert sorted(grid.at(0.2, 0.05)) == ["a"] and grid.at(0.26, 0.0) == []
    assert grid.meeting((-0.21, -0.2, 0.0, 0.0)) == {"a", "b"}
    grid.put("a", (1.0, 1.0, 1.1, 1.1))  # moved: filed under its new cells only
    assert grid.at(0.2, 0.05) == [] and grid.at(1.05, 1.05) == ["a"]
    grid.remove("b")
    assert grid.meeting((-1.0, -1.0, 2.0, 2.0)) == {"a"}
