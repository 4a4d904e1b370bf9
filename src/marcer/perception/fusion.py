"""One detection per object from several cameras' views (and the wrist's close look)."""

from __future__ import annotations

import math
from dataclasses import replace

from marcer.scene.detection import Detection

CLOSE_LOOK_S = 1.0
"""How long (simulated s) a wrist look stays fresh enough to be fused into a frame."""
CLOSE_LOOK_GAIN = 4.0
"""How much more a wrist view's points count than a fixed camera's (it is 3-5x closer)."""


def fuse(seen: list[tuple[Detection, float]], merge_m: float,
         seen_by: set[str] | None = None, pose_only: frozenset[str] = frozenset()
         ) -> list[Detection]:
    """One detection per object from several cameras' (detection, weight) pairs.

    Detections of one colour whose centres lie within merge_m (or inside each other's
    footprint) are one object; the heaviest view gives kind, size and yaw, and the
    position is the weighted mean over the views that agree with it on size (a view
    that saw only part of the object would pull the centre its way). With seen_by, an
    object none of those cameras saw is left out; views of pose_only cameras add to the
    position only (a close look past the fingers sees a part of the top: the class and
    the size are the whole view's).
    """
    order = sorted(range(len(seen)), key=lambda i: (seen[i][0].camera in pose_only, -seen[i][1]))
    used = [False] * len(seen)
    out: list[Detection] = []
    for i in order:
        if used[i]:
            continue
        best, w_best = seen[i]
        used[i] = True
        members = [(best, w_best)]
        cameras = {best.camera}
        for j in order:
            d, w = seen[j]
            if used[j] or d.color != best.color or d.camera == best.camera:
                continue
            gap = math.dist(d.position[:2], best.position[:2])
            reach = max(merge_m, min(max(best.size_m[:2]), max(d.size_m[:2])) / 2)
            rise = abs(d.position[2] - best.position[2])
            if gap > reach or rise > max(merge_m, best.size_m[2] / 2):
                continue
            used[j] = True
            cameras.add(d.camera)
            if all(abs(a - b) <= 0.2 * max(b, 0.01)
                   for a, b in zip(d.size_m, best.size_m, strict=True)):
                members.append((d, w))
        if seen_by is not None and not cameras & seen_by:
            continue
        total = sum(w for _, w in members)
        pos = tuple(sum(d.position[k] * w for d, w in members) / total for k in range(3))
        conf = max(d.confidence for d, _ in members)
        out.append(replace(best, position=pos, confidence=conf))  # type: ignore[arg-type]
    return out
