"""Views of an object whose size is known (a seeded block or box): whether a view shows all
of it, and the pose a partial or whole view gives it.

A view that disagrees with the known size is read for what it shows: one cut short (by the
arm, or what stands in front) only says the object covers what was seen, and one taller than
the object (a tower seen from above reads as one column) has it on top.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import replace

import numpy as np

from marcer.scene.detection import Detection

PARTIAL_M = 0.006
"""How much smaller than its known footprint an object may look and still be seen whole (m):
a smaller view is partial, so its yaw is not taken."""
FLAT_SIDED = ("block", "box")
"""Kinds whose every view is a box inside the object's box (`fit_known`)."""
MOVED_M = 0.02
"""How far beyond the poses a view allows the belief may lie and still be refined by it
(m); farther, the object moved and the view is taken as it is."""


def footprint_key(size: Iterable[float]) -> np.ndarray:
    """Extents with x and y sorted: the same box reads alike at any yaw."""
    s = list(size)
    return np.array([*sorted(s[:2]), s[2]])


def shows_whole(size_m: np.ndarray, d: Detection) -> bool:
    """Whether a view shows the whole footprint of an object of size_m (a footprint key):
    nothing cut, nothing added."""
    return not np.any(np.abs(footprint_key(d.size_m)[:2] - size_m[:2]) > PARTIAL_M)


def fit_known(size_m: np.ndarray, belief: Detection, d: Detection) -> Detection:
    """The detection with the pose it gives a flat-sided object of known size (size_m, a
    footprint key) believed at `belief`: the believed pose moved as little as makes the
    object cover what was seen (a partial view allows a range of poses; a whole one, just its
    own; heights within PARTIAL_M), and on top of a column taller than it. A detection
    farther off than that in x, y is taken as it is: the object moved."""
    lo, hi, h = (float(v) for v in size_m)
    seen = np.asarray(d.size_m, dtype=float)
    known_xy = np.array([hi, lo] if seen[0] >= seen[1] else [lo, hi])
    partial = bool(np.any(known_xy - seen[:2] > PARTIAL_M))
    # A partial view's own yaw means little: bound it in the believed box's frame instead.
    yaw = belief.yaw_deg if partial else d.yaw_deg
    turn = math.radians(d.yaw_deg - yaw)
    ac, as_ = abs(math.cos(turn)), abs(math.sin(turn))
    extent = np.array([ac * seen[0] + as_ * seen[1], as_ * seen[0] + ac * seen[1]])
    box = np.asarray(belief.size_m[:2], dtype=float) if partial else known_xy
    slack = np.maximum(0.0, (box - extent) / 2)
    # The estimate, not the prediction: a view that allows it keeps it, and the velocity a
    # partial view's small moves give would otherwise walk a still block away.
    believed = np.asarray(belief.position, dtype=float)
    c, s = math.cos(math.radians(yaw)), math.sin(math.radians(yaw))
    rot = np.array([[c, -s], [s, c]])
    centre = np.asarray(d.position[:2], dtype=float)
    local = rot.T @ (believed[:2] - centre)
    if np.any(np.abs(local) > slack + MOVED_M):
        return d
    x, y = centre + rot @ np.clip(local, -slack, slack)
    z, top, bottom = d.position[2], d.top_z, d.bottom_z
    if seen[2] > max(lo, hi, h) + PARTIAL_M:  # taller than it stands, however it lies
        z = top - h / 2
    elif seen[2] < h - PARTIAL_M:  # cut short: anywhere it still covers what was seen
        z = float(np.clip(believed[2], top - h / 2 - PARTIAL_M, bottom + h / 2 + PARTIAL_M))
    return replace(d, position=(float(x), float(y), float(z)),
                   yaw_deg=yaw)
