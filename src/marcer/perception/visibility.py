"""Should an object be seen? A ray test of a believed box against a camera's depth image.

A believed object that the camera did not report is either hidden (something in front of
it: the arm, another object, its own stack; or outside the image) or gone (the camera sees
through the place where it should be, to what lies behind). Only the second is evidence that
the belief is wrong; the tracker counts it (`Tracker.update(views=...)`).
"""

from __future__ import annotations

import enum
from collections.abc import Sequence
from typing import Protocol

import numpy as np

from marcer.scene.detection import Detection

TOLERANCE_M = 0.012
"""How much farther than the believed surface the depth must read to count as seen through."""
INSET = 0.3
"""Sample points on the top face, as a fraction of its half extents from the centre."""
ROBOT_LABEL = "robot"
"""The robot's name in a camera image's labels: its own pixels, which a self filter knows."""
COVER_INSET = 0.8
"""Where the robot is looked for in front of an object: near its faces' corners too (a view
cut at a corner is cut all the same)."""
COVER_M = 0.005
"""How much nearer than the believed surface the robot must be to count as in front of it."""


class Visibility(enum.Enum):
    """What one camera image says about a believed object it did not report."""

    OUT_OF_VIEW = "out of view"
    """Not in the image (or behind the camera)."""
    HIDDEN = "hidden"
    """Something nearer than the object covers where it should be."""
    PRESENT = "present"
    """A surface is where its top should be (seen, if not reported)."""
    ABSENT = "absent"
    """The depth reads beyond where the object should be: it is not there."""


class DepthView(Protocol):
    """A camera frame as the tests need it (`sim.camera.CameraImage` is one)."""

    depth_m: np.ndarray
    view: np.ndarray
    projection: np.ndarray
    segmentation: np.ndarray
    """Body id under each pixel: only the robot's own, and what it holds, are used."""
    labels: dict[int, str]

    @property
    def camera(self) -> str:
        """The scene's name for the camera (what a detection's `camera` says)."""


def _samples(obj: Detection, inset: float = INSET, sides: bool = False,
             below_top_m: float = 0.002) -> np.ndarray:
    """World points on the believed box's top face, below_top_m under it (and with sides, on
    its four sides): each face's centre and four corners inset by inset, N x 3."""
    c, s = np.cos(np.radians(obj.yaw_deg)), np.sin(np.radians(obj.yaw_deg))
    hx, hy, hz = (v / 2 for v in obj.size_m)
    grid = [(0.0, 0.0), (inset, inset), (-inset, inset), (inset, -inset), (-inset, -inset)]
    local = [(a * hx, b * hy, hz - below_top_m) for a, b in grid]
    if sides:
        for sign in (-1.0, 1.0):
            local += [(sign * hx, a * hy, b * hz) for a, b in grid]
            local += [(a * hx, sign * hy, b * hz) for a, b in grid]
    x, y, z = obj.position
    return np.array([(x + c * u - s * v, y + s * u + c * v, z + w) for u, v, w in local])


def _pixels(pts: np.ndarray, image: DepthView) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The pixel (row, col) of each world point that falls in the image, and its depth."""
    h, w = image.depth_m.shape
    cam = (image.view @ np.c_[pts, np.ones(len(pts))].T).T
    expected = -cam[:, 2]
    clip = (image.projection @ cam.T).T
    ok = (expected > 1e-3) & (np.abs(clip[:, 3]) > 1e-9)
    ndc = clip[:, :2] / np.where(ok, clip[:, 3], 1.0)[:, None]
    # The inverse of the pixel sampling in CameraImage.points_world (TinyRenderer's corners).
    cols = np.floor((ndc[:, 0] + 1.0) / 2.0 * w).astype(int)
    rows = np.floor((1.0 - ndc[:, 1]) / 2.0 * h - 1.0).astype(int)
    ok &= (cols >= 0) & (cols < w) & (rows >= 0) & (rows < h)
    return rows[ok], cols[ok], expected[ok]


def visibility(obj: Detection, image: DepthView, tolerance_m: float = TOLERANCE_M) -> Visibility:
    """Whether image shows obj's place empty (ABSENT), covered (HIDDEN) or not at all."""
    rows, cols, expected = _pixels(_samples(obj), image)
    if not len(rows):
        return Visibility.OUT_OF_VIEW
    seen = image.depth_m[rows, cols]
    through = int((seen > expected + tolerance_m).sum())
    there = int((np.abs(seen - expected) <= tolerance_m).sum())
    # Most of the face must read as seen through: a sliver past an edge is not evidence.
    if through * 2 > len(rows):
        return Visibility.ABSENT
    return Visibility.PRESENT if there * 2 > len(rows) else Visibility.HIDDEN


def seen_through(obj: Detection, images: Sequence[DepthView]) -> bool:
    """Whether some image shows obj's place empty and none shows a surface there (one
    camera may see past what covers it in another)."""
    votes = [visibility(obj, im) for im in images]
    return Visibility.ABSENT in votes and Visibility.PRESENT not in votes


def covered_by(obj: Detection, image: DepthView, names: set[str],
               tolerance_m: float = COVER_M) -> bool:
    """Whether something named in names (the robot, what it holds: the pixels a self
    filter knows) stands in front of part of the believed obj in image."""
    ids = [b for b, n in image.labels.items() if n in names]
    if not ids:
        return False
    rows, cols, expected = _pixels(_samples(obj, COVER_INSET, sides=True, below_top_m=0.0),
                                     image)
    front = image.depth_m[rows, cols] < expected - tolerance_m
    return bool(np.any(front & np.isin(image.segmentation[rows, cols], ids)))
