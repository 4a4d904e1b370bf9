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
    """A camera frame as the test needs it (`sim.camera.CameraImage` is one)."""

    depth_m: np.ndarray
    view: np.ndarray
    projection: np.ndarray


def _samples(obj: Detection) -> np.ndarray:
    """World points on the believed top face (centre and four inset corners), N x 3."""
    c, s = np.cos(np.radians(obj.yaw_deg)), np.sin(np.radians(obj.yaw_deg))
    hx, hy = obj.size_m[0] / 2 * INSET, obj.size_m[1] / 2 * INSET
    local = [(0.0, 0.0), (hx, hy), (-hx, hy), (hx, -hy), (-hx, -hy)]
    z = obj.top_z - 0.002
    return np.array([(obj.position[0] + c * u - s * v, obj.position[1] + s * u + c * v, z)
                     for u, v in local])


def visibility(obj: Detection, image: DepthView, tolerance_m: float = TOLERANCE_M) -> Visibility:
    """Whether image shows obj's place empty (ABSENT), covered (HIDDEN) or not at all."""
    pts = _samples(obj)
    h, w = image.depth_m.shape
    cam = (image.view @ np.c_[pts, np.ones(len(pts))].T).T
    expected = -cam[:, 2]
    clip = (image.projection @ cam.T).T
    ok = (expected > 1e-3) & (np.abs(clip[:, 3]) > 1e-9)
    if not ok.any():
        return Visibility.OUT_OF_VIEW
    ndc = clip[:, :2] / np.where(ok, clip[:, 3], 1.0)[:, None]
    # The inverse of the pixel sampling in CameraImage.points_world (TinyRenderer's corners).
    cols = np.floor((ndc[:, 0] + 1.0) / 2.0 * w).astype(int)
    rows = np.floor((1.0 - ndc[:, 1]) / 2.0 * h - 1.0).astype(int)
    ok &= (cols >= 0) & (cols < w) & (rows >= 0) & (rows < h)
    if not ok.any():
        return Visibility.OUT_OF_VIEW
    seen = image.depth_m[rows[ok], cols[ok]]
    through = int((seen > expected[ok] + tolerance_m).sum())
    there = int((np.abs(seen - expected[ok]) <= tolerance_m).sum())
    # Most of the face must read as seen through: a sliver past an edge is not evidence.
    if through * 2 > int(ok.sum()):
        return Visibility.ABSENT
    return Visibility.PRESENT if there * 2 > int(ok.sum()) else Visibility.HIDDEN


def seen_through(obj: Detection, images: Sequence[DepthView]) -> bool:
    """Whether some image shows obj's place empty and none shows a surface there (one
    camera may see past what covers it in another)."""
    votes = [visibility(obj, im) for im in images]
    return Visibility.ABSENT in votes and Visibility.PRESENT not in votes
