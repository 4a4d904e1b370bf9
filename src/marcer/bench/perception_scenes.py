"""Seeded scenes for the perception benchmark and tests: random tables of blocks and boxes
(stacks and identical twins among them), the hard objects' table, and matching detections to
the true objects."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from scipy.optimize import linear_sum_assignment

from marcer.scene.detection import Detection
from marcer.scene.layout import Region
from marcer.scene.placement import Footprint, free_spot
from marcer.scene.spec import SceneSpec, parse_scene
from marcer.scene.state import ObjectState

COLORS = ("red", "green", "blue", "yellow", "orange", "purple", "pink", "cyan")
TABLE: dict[str, Any] = {"name": "table", "kind": "table", "center": [0.55, 0.0],
                         "size": [0.6, 0.9]}
WITHIN = (0.32, 0.78, -0.36, 0.36)
"""Where objects may stand: on the table and within the arm's reach."""
WIDE_TABLE: dict[str, Any] = {"name": "table", "kind": "table", "center": [0.52, 0.0],
                              "size": [0.64, 1.36]}
"""The table of the scale scenes: wrapped around the robot, room for 64 objects."""
WIDE_WITHIN = (0.22, 0.82, -0.66, 0.66)
WIDE_REACH_M = 0.8
"""How far from the robot's base an object on the wide table may stand (the Panda: 0.85 m)."""
WIDE_CLEARANCE_M = 0.02
"""Closer than on the small table, still far more than the 8 mm at which clusters merge."""
WIDE_TRIES = 10
MATCH_GATE_M = 0.03
CLEARANCE_M = 0.03


def random_xy(rng: np.random.Generator, within: tuple[float, float, float, float] = WITHIN,
               reach_m: float = math.inf) -> tuple[float, float]:
    while True:
        x, y = float(rng.uniform(within[0], within[1])), float(rng.uniform(within[2], within[3]))
        if math.hypot(x, y) <= reach_m:
            return x, y


def _dims(rng: np.random.Generator) -> tuple[str, list[float]]:
    if rng.random() < 0.7:
        edge = float(rng.choice([0.04, 0.05, 0.06]))
        return "block", [edge, edge, edge]
    while True:
        d = [round(float(v), 3) for v in rng.uniform(0.035, 0.07, 3)]
        if max(d) >= 1.25 * min(d):
            return "box", d


def _ground_spot(rng: np.random.Generator, region: Region, dims: tuple[float, float, float],
                 yaw: float, feet: list[Footprint], wide: bool) -> tuple[float, float] | None:
    """A free spot near a random point of the table; on the wide one, a few tries for one
    within reach (the free spot nearest a point in reach may lie beyond it)."""
    if not wide:
        return free_spot(region, dims, yaw, feet, near=random_xy(rng), clearance_m=CLEARANCE_M,
                         within=WITHIN)
    for _ in range(WIDE_TRIES):
        spot = free_spot(region, dims, yaw, feet, near=random_xy(rng, WIDE_WITHIN, WIDE_REACH_M),
                         clearance_m=WIDE_CLEARANCE_M, within=WIDE_WITHIN)
        if spot is None or math.hypot(*spot) <= WIDE_REACH_M:
            return spot
    return None


def random_scene(seed: int, n_objects: int | None = None, *, wide: bool = False) -> SceneSpec:
    """A seeded table of 3-10 objects with random yaw, stacks and one pair of identical twins.

    wide: the wide table, objects within the arm's reach (for scenes of many objects).
    """
    rng = np.random.default_rng(seed)
    n = int(n_objects or rng.integers(3, 11))
    twin_color = str(rng.choice(COLORS))
    twin_edge = float(rng.choice([0.04, 0.05, 0.06]))
    table = WIDE_TABLE if wide else TABLE
    region = Region("table", "table", tuple(table["center"]), tuple(table["size"]), 0.0)
    objects: list[dict[str, Any]] = []
    feet: list[Footprint] = []
    tops: dict[str, tuple[str, list[float], int]] = {}  # tower top → colour, dims, height
    for k in range(n):
        if k < 2:
            kind, dims, color = "block", [twin_edge] * 3, twin_color
        else:
            (kind, dims), color = _dims(rng), str(rng.choice(COLORS))
        yaw = round(float(rng.uniform(0.0, 90.0)), 1)
        name = f"{color} {kind} {k + 1}"
        obj: dict[str, Any] = {"name": name, "kind": kind, "color": color,
                               "size": dims if kind == "box" else dims[0], "yaw": yaw}
        bases = [b for b, (c, d, h) in tops.items()
                 if c != color and h < 3 and min(d[:2]) >= max(dims[:2])]
        if k >= 2 and bases and rng.random() < 0.35:
            base = str(rng.choice(bases))
            obj["on"] = base
            tops[name] = (color, dims, tops.pop(base)[2] + 1)
        else:
            spot = _ground_spot(rng, region, (dims[0], dims[1], dims[2]), yaw, feet, wide)
            if spot is None:
                continue
            feet.append(Footprint.of(spot, (dims[0], dims[1], dims[2]), yaw))
            obj.update(on="table", at=[round(spot[0], 4), round(spot[1], 4)])
            tops[name] = (color, dims, 1)
        objects.append(obj)
    return parse_scene({"name": f"perception-{seed}", "surfaces": [table], "objects": objects},
                       file=f"perception-{seed}")


def match(truth: dict[str, ObjectState], dets: list[Detection]) -> list[tuple[str, int]]:
    """Pairs (object name, detection index) by nearest position, within the 3 cm gate."""
    names = list(truth)
    if not names or not dets:
        return []
    cost = np.array([[float(np.linalg.norm(np.subtract(truth[n].position, d.position)))
                      for d in dets] for n in names])
    rows, cols = linear_sum_assignment(np.where(cost <= MATCH_GATE_M, cost, 1e3))
    return [(names[i], int(j)) for i, j in zip(rows, cols, strict=True)
            if cost[i, j] <= MATCH_GATE_M]


HARD_OBJECTS: list[dict[str, Any]] = [
    {"name": "glass", "kind": "cup", "color": [0.7, 0.85, 0.95], "size": [0.065, 0.10]},
    {"name": "white mug", "kind": "cup", "color": "white", "size": [0.08, 0.09]},
    {"name": "grey can", "kind": "cylinder", "color": "gray", "size": [0.066, 0.12]},
    {"name": "black box", "kind": "box", "color": "black", "size": [0.06, 0.09, 0.12]},
    {"name": "sponge", "kind": "sponge", "color": "yellow", "size": [0.09, 0.06, 0.025]},
    {"name": "grey sponge", "kind": "sponge", "color": "gray", "size": [0.08, 0.055, 0.03]},
    {"name": "white bottle", "kind": "bottle", "color": "white", "size": [0.05, 0.16]},
    {"name": "black block", "kind": "block", "color": "black", "size": 0.05},
    {"name": "red block", "kind": "block", "color": "red", "size": 0.05},
]
"""Objects a saturation gate misses (pale, grey, black, glass-like) or that are thin, and a
coloured block among them."""


def hard_scene(seed: int, spacing_m: float = 0.13) -> SceneSpec:
    """The hard objects at random spots and yaws on one table, centres spacing_m apart or more."""
    rng = np.random.default_rng(seed)
    spots: list[tuple[float, float]] = []
    while len(spots) < len(HARD_OBJECTS):
        x, y = float(rng.uniform(0.35, 0.72)), float(rng.uniform(-0.34, 0.34))
        if all(math.hypot(x - a, y - b) > spacing_m for a, b in spots):
            spots.append((x, y))
    objects = [{**o, "on": "table", "at": [round(x, 3), round(y, 3)],
                "yaw": round(float(rng.uniform(-80, 80)), 1)}
               for o, (x, y) in zip(HARD_OBJECTS, spots, strict=True)]
    return parse_scene({"surfaces": [TABLE], "objects": objects})
