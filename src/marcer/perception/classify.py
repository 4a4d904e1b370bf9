"""What one cluster of points is: its measures (`Blob`), colour without a hue, kind, the
footprint of a covered object, and the `Detection` it becomes."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from marcer.perception.segment import Rect, canonical_yaw, oriented_rect, sorted_quantile
from marcer.scene.detection import Detection
from marcer.scene.spec import NAMED_COLORS

ROUND_FILL = 0.9
"""A top face filling less of its rectangle than this is round: a disc's outline fills about
0.79 of it (0.81-0.86 sampled at 320 x 240), a rectangle's 0.95 and more."""


@dataclass
class Blob:
    """One cluster of object points and what was measured on it."""

    color: str
    rect: Rect
    top_z: float
    min_z: float
    top_visible: bool
    round: bool
    n_points: int
    xy: np.ndarray
    """x, y of every point (the top face's slid onto its plane): the outline when covered."""
    support_z: float = 0.0


PALE_COLORS = ("white", "gray", "black")
"""The named colours without a hue: what a cluster found by depth alone is called."""
_PALE_VALUE = np.array([max(NAMED_COLORS[n]) for n in PALE_COLORS])


def pale_color(rgb: np.ndarray) -> str:
    """Name an unsaturated cluster white, gray or black by the brightness of its lit faces.

    Shading darkens a face by its angle to the light, so the brightest tenth of the
    pixels (the faces lit head on) carries the surface's own lightness.
    """
    value = sorted_quantile(np.sort(rgb.max(axis=1)), 0.9) / 255.0 if len(rgb) else 0.0
    return PALE_COLORS[int(np.argmin(np.abs(_PALE_VALUE - value)))]


def view_weight(blob: Blob) -> float:
    """How much one camera's view of an object counts when cameras are fused: its points,
    doubled when its top face was seen (the footprint and height are measured on it)."""
    return blob.n_points * (2.0 if blob.top_visible else 1.0)


def covered_footprint(blob: Blob, eye: np.ndarray) -> Rect:
    """The footprint of an object with another on top, which hides the far part of its top.

    All it shows (the rim of its top and its sides) outlines the near part. When that
    looks like a cube cut short along the line of sight, the cut-off depth is restored:
    a prior for blocks, the objects most often stacked.
    """
    rect = oriented_rect(blob.xy) if blob.top_visible else blob.rect
    sx, sy = rect.extents
    long, short = max(sx, sy), min(sx, sy)
    height = blob.top_z - blob.support_z
    if short >= 0.9 * long or abs(height - long) > 0.2 * long:
        return rect
    yaw = math.radians(rect.yaw_deg)
    thin = (np.array([-math.sin(yaw), math.cos(yaw)]) if sx > sy
            else np.array([math.cos(yaw), math.sin(yaw)]))
    centre = np.asarray(rect.center)
    sight = centre - eye[:2]
    sight /= max(float(np.linalg.norm(sight)), 1e-9)
    along = float(thin @ sight)
    if abs(along) < math.cos(math.radians(50.0)):
        return rect
    centre = centre + thin * math.copysign((long - short) / 2, along)
    return Rect((float(centre[0]), float(centre[1])), rect.yaw_deg, (long, long))


def rect_contains(rect: Rect, x: float, y: float, margin: float = 0.01) -> bool:
    yaw = math.radians(rect.yaw_deg)
    dx, dy = x - rect.center[0], y - rect.center[1]
    u = math.cos(yaw) * dx + math.sin(yaw) * dy
    v = -math.sin(yaw) * dx + math.cos(yaw) * dy
    return abs(u) <= rect.extents[0] / 2 + margin and abs(v) <= rect.extents[1] / 2 + margin


def classify_kind(size_m: tuple[float, float, float], is_round: bool) -> str:
    """The object class from its extents and whether its top is round."""
    sx, sy, h = size_m
    if is_round:
        d = (sx + sy) / 2
        if h < 1.8 * d:
            return "cup"
        return "cylinder" if d >= 0.06 else "bottle"
    small, large = min(sx, sy, h), max(sx, sy, h)
    if large <= 0.08 and small >= 0.7 * large:
        return "block"
    if h <= 0.65 * min(sx, sy) and max(sx, sy) <= 0.12:
        return "sponge"
    return "box"


def blob_detection(blob: Blob, timestamp_s: float, camera: str = "") -> Detection:
    height = max(blob.top_z - blob.support_z, 0.005)
    yaw, (sx, sy) = canonical_yaw(blob.rect.yaw_deg, blob.rect.extents)
    if blob.round:
        yaw, sx = 0.0, (sx + sy) / 2
        sy = sx
    size = (sx, sy, height)
    pos = (blob.rect.center[0], blob.rect.center[1], blob.support_z + height / 2)
    return Detection("", classify_kind(size, blob.round), blob.color, pos, yaw, size,
                     min(1.0, blob.n_points / 150.0), timestamp_s, camera)
