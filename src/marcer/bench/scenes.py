"""Seeded random block scenes for benchmarks: a table of blocks, some stacked, random yaw."""

from __future__ import annotations

import random

from marcer.scene.spec import NAMED_COLORS, SceneSpec

_COLORS = [c for c in NAMED_COLORS if c not in ("brown", "gray", "white", "black")]


def random_block_scene(n_blocks: int, seed: int, *, stack_prob: float = 0.3,
                       max_height: int = 3, edge_m: float = 0.045) -> SceneSpec:
    """n blocks on one table in a jittered grid; some are stacked on others."""
    rng = random.Random(seed)
    table = {"name": "table", "kind": "table", "center": [0.52, 0.0], "size": [0.5, 0.8]}
    cells = [(0.32 + 0.08 * i, -0.36 + 0.08 * j) for i in range(6) for j in range(10)]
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
