"""Spatial words as the person sees the scene: left and right, far and near, high and low.

The person stands where the scene file puts them and faces the robot (at the origin);
their left is that facing turned +90 degrees. Points are read in their frame as (left,
far, up) metres; a pairwise relation ("left of", "behind", "above") holds past a small
margin, and a superlative ("the leftmost") picks the extreme along the same axis.
"""

from __future__ import annotations

import math
from collections.abc import Iterable

from marcer.scene.graph import SceneGraph

SPATIAL_MARGIN_M = 0.01
"""How much farther left (right, ...) one object must be than another for the relation to hold."""

PersonPoint = tuple[float, float, float]
"""(left, far, up): metres to the person's left, ahead of them, and above the floor."""

# Each word is an axis of the person's frame and a direction along it.
_PAIRWISE: dict[str, tuple[int, float]] = {
    "left_of": (0, 1.0), "right_of": (0, -1.0), "farther": (1, 1.0), "closer": (1, -1.0),
    "higher": (2, 1.0), "lower": (2, -1.0)}
_SUPERLATIVE: dict[str, tuple[int, float]] = {
    "leftmost": (0, 1.0), "rightmost": (0, -1.0), "farthest": (1, 1.0), "closest": (1, -1.0),
    "highest": (2, 1.0), "lowest": (2, -1.0)}
PAIRWISE = frozenset(_PAIRWISE)
"""The pairwise relations `PersonView.holds` knows ("a is left of b", ...)."""
SUPERLATIVES = frozenset(_SUPERLATIVE)
"""The superlatives `PersonView.extreme` knows ("the leftmost", ...)."""


class PersonView:
    """A scene graph's objects in the person's frame, and the spatial words over them."""

    def __init__(self, graph: SceneGraph):
        self.graph = graph
        self.origin = graph.spec.user.position
        """Where the person stands (world x, y in m)."""
        ux, uy = self.origin
        norm = math.hypot(ux, uy)
        self.facing = (-ux / norm, -uy / norm) if norm > 1e-9 else (1.0, 0.0)
        """The unit vector the person looks along (world x, y)."""
        self.left = (-self.facing[1], self.facing[0])
        """The unit vector to the person's left (world x, y)."""

    def frame(self, name: str) -> PersonPoint:
        """An object's (left, far, up) coordinates from the person."""
        return self.coords(*self.graph.object(name).position)

    def coords(self, x: float, y: float, z: float = 0.0) -> PersonPoint:
        """A world point's (left, far, up) coordinates from the person."""
        dx, dy = x - self.origin[0], y - self.origin[1]
        return (dx * self.left[0] + dy * self.left[1],
                dx * self.facing[0] + dy * self.facing[1], z)

    def holds(self, relation: str, a: str, b: str) -> bool:
        """Whether a is `relation` b as the person sees it (one of PAIRWISE: a left_of b, ...)."""
        axis, sign = _PAIRWISE[relation]
        return sign * (self.frame(a)[axis] - self.frame(b)[axis]) > SPATIAL_MARGIN_M

    def extreme(self, superlative: str, names: Iterable[str]) -> str | None:
        """The object among names that is most `superlative` (one of SUPERLATIVES: the first
        of those tied), or None when names is empty."""
        axis, sign = _SUPERLATIVE[superlative]
        pool = list(names)
        return max(pool, key=lambda n: sign * self.frame(n)[axis]) if pool else None
