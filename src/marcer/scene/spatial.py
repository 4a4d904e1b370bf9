"""A uniform grid over axis-aligned boxes in the plane: which boxes hold a point or meet a box."""

from __future__ import annotations

import math
from collections.abc import Iterator

Box2 = tuple[float, float, float, float]
"""An axis-aligned box in the world's x-y plane: (x_min, y_min, x_max, y_max) in metres."""


class GridIndex:
    """Named boxes filed under every grid cell they touch; queries read only the cells asked for."""

    def __init__(self, cell_m: float = 0.1):
        if cell_m <= 0:
            raise ValueError("a grid cell must have a positive size")
        self.cell_m = cell_m
        self._cells: dict[tuple[int, int], set[str]] = {}
        self._boxes: dict[str, Box2] = {}

    def _span(self, box: Box2) -> Iterator[tuple[int, int]]:
        c = self.cell_m
        for i in range(math.floor(box[0] / c), math.floor(box[2] / c) + 1):
            for j in range(math.floor(box[1] / c), math.floor(box[3] / c) + 1):
                yield i, j

    def put(self, name: str, box: Box2) -> None:
        """File a box under a name, replacing the name's earlier box."""
        if name in self._boxes:
            self.remove(name)
        self._boxes[name] = box
        for key in self._span(box):
            self._cells.setdefault(key, set()).add(name)

    def remove(self, name: str) -> None:
        """Forget a name's box (nothing happens for an unknown name)."""
        box = self._boxes.pop(name, None)
        if box is None:
            return
        for key in self._span(box):
            cell = self._cells[key]
            cell.discard(name)
            if not cell:
                del self._cells[key]

    def at(self, x: float, y: float) -> list[str]:
        """The names whose box holds the point (edges included)."""
        cell = self._cells.get((math.floor(x / self.cell_m), math.floor(y / self.cell_m)), ())
        return [n for n in cell if _holds(self._boxes[n], x, y)]

    def meeting(self, box: Box2) -> set[str]:
        """The names whose box overlaps the given one (touching counts)."""
        out: set[str] = set()
        for key in self._span(box):
            for n in self._cells.get(key, ()):
                b = self._boxes[n]
                if b[0] <= box[2] and box[0] <= b[2] and b[1] <= box[3] and box[1] <= b[3]:
                    out.add(n)
        return out


def _holds(box: Box2, x: float, y: float) -> bool:
    return box[0] <= x <= box[2] and box[1] <= y <= box[3]
