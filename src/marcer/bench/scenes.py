"""Seeded random block scenes for benchmarks: a table of blocks, some stacked, random yaw."""

from __future__ import annotations

import math
import random

from marcer.scene.spec import NAMED_COLORS, SceneSpec

_COLORS = [c for c in NAMED_COLORS if c not in ("brown", "gray", "white", "black")]
PITCH_M = 0.08
"""Grid spacing: blocks at any yaw never touch their neighbours."""
WIDE_REACH_M = 0.80
"""How far from the robot's base a block in the wide scene may stand (the Panda reaches 0.85 m)."""


def _small_table() -> tuple[dict[str, object], list[tuple[float, float]]]:
    table: dict[str, object] = {"name": "table", "kind": "table", "center": [0.52, 0.0],
                                "size": [0.5, 0.8]}
    return table, [(0.32 + PITCH_M * i, -0.36 + PITCH_M * j) for i in range(6) for j in range(10)]


def _wide_table() -> tuple[dict[str, object], list[tuple[float, float]]]:
    """A table wrapped around the robot: every grid cell within its reach (106 cells)."""
    table: dict[str, object] = {"name": "table", "kind": "table", "center": [0.52, 0.0],
                                "size": [0.64, 1.36]}
    cells = [(0.24 + PITCH_M * i, -0.64 + PITCH_M * j) for i in range(8) for j in range(17)]
    return table, [(x, y) for x, y in cells if math.hypot(x, y) <= WIDE_REACH_M]


def random_block_scene(n_blocks: int, seed: int, *, stack_prob: float = 0.3,
                       max_height: int = 3, edge_m: float = 0.045) -> SceneSpec:
    """n blocks on one table in a jittered grid; some are stacked on others.

    The small table (60 cells) while its towers can hold them all, so that a seed gives the
    same scene as ever; beyond, the wide table (106 cells).
    """
    rng = random.Random(seed)
    table, cells = _small_table()
    if n_blocks > len(cells) * max_height:
        table, cells = _wide_table()
    rng.shuffle(cells)
    objects: list[dict[str, object]] = []
    towers: list[list[str]] = []
    for k in range(n_blocks):
        name = f"block {k + 1}"
        color = _COLORS[k % len(_COLORS)]
        obj: dict[str, object] = {"name": name, "kind": "block", "color": color, "size": edge_m,
                                  "yaw": rng.uniform(-45, 45)}
        open_towers = [t for t in towers if len(t) < max_height]
        if open_towers and (rng.random() < stack_prob or not cells):
            tower = rng.choice(open_towers)
            obj["on"] = tower[-1]
            tower.append(name)
        else:
            if not cells:
                raise ValueError(f"{n_blocks} blocks do not fit on the benchmark table")
            x, y = cells.pop()
            obj["on"] = "table"
            obj["at"] = [round(x + rng.uniform(-0.005, 0.005), 4),
                         round(y + rng.uniform(-0.005, 0.005), 4)]
            towers.append([name])
        objects.append(obj)
    return SceneSpec.model_validate({"name": f"random-{n_blocks}-{seed}", "surfaces": [table],
                                     "objects": objects})
