"""Point-cloud pieces of the RGB-D pipeline: planes, voxel components, colours, rectangles.

Pure numpy / scipy / OpenCV on arrays; no simulator, so each piece is testable on made-up points.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import connected_components

from marcer.scene.spec import NAMED_COLORS

SATURATED_COLORS: tuple[str, ...] = tuple(
    n for n, rgb in NAMED_COLORS.items() if (max(rgb) - min(rgb)) / max(rgb) >= 0.45)
"""The named colours a saturation gate lets through (not gray, white or black)."""
_CHROMA = np.array([np.asarray(NAMED_COLORS[n]) / max(NAMED_COLORS[n]) for n in SATURATED_COLORS],
                   dtype=np.float32)


@dataclass(frozen=True)
class Plane:
    """A nearly horizontal plane z = a x + b y + c, in the world frame."""

    a: float
    b: float
    c: float

    def height_at(self, x: float | np.ndarray, y: float | np.ndarray) -> float | np.ndarray:
        """The plane's height above (x, y)."""
        return self.a * x + self.b * y + self.c

    def above(self, points: np.ndarray) -> np.ndarray:
        """Signed vertical distance of N x 3 points above the plane (m)."""
        return points[:, 2] - (self.a * points[:, 0] + self.b * points[:, 1] + self.c)


def _svd_plane(points: np.ndarray) -> Plane | None:
    """Total-least-squares plane through points, or None when it is near vertical."""
    centre = points.mean(axis=0)
    # The normal is the scatter matrix's least eigenvector (the SVD's last right singular
    # vector): a 3 x 3 eigenproblem instead of an SVD of every point, 1.5 ms less a fit.
    rel = points - centre
    n = np.linalg.eigh(rel.T @ rel)[1][:, 0]
    if abs(n[2]) < 1e-3:
        return None
    a, b = -n[0] / n[2], -n[1] / n[2]
    return Plane(float(a), float(b), float(centre[2] - a * centre[0] - b * centre[1]))


def fit_plane(points: np.ndarray, threshold_m: float, rng: np.random.Generator, *,
              max_tilt_deg: float = 10.0, confidence: float = 0.999, max_iters: int = 400,
              sample: int = 3000) -> Plane | None:
    """RANSAC for the dominant near-horizontal plane, with adaptive iterations and an SVD refit.

    Hypotheses are scored on a random subsample in batches (vectorised); the iteration
    count shrinks as the best inlier ratio w grows: N = log(1 - confidence) / log(1 - w^3).
    """
    pts = points.astype(np.float64)
    if len(pts) < 3:
        return None
    sub = pts[rng.choice(len(pts), sample, replace=False)] if len(pts) > sample else pts
    min_nz = math.cos(math.radians(max_tilt_deg))
    best: tuple[int, np.ndarray, float] | None = None
    needed, done, batch = max_iters, 0, 32
    while done < min(needed, max_iters):
        tri = sub[rng.integers(0, len(sub), (batch, 3))]
        normals = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
        norms = np.linalg.norm(normals, axis=1)
        ok = norms > 1e-12
        normals[ok] /= norms[ok, None]
        ok &= np.abs(normals[:, 2]) >= min_nz  # support planes are level: skip walls and faces
        if ok.any():
            n, p0 = normals[ok], tri[ok, 0]
            offset = (n * p0).sum(axis=1)
            dist = np.abs(np.outer(n[:, 0], sub[:, 0]) + np.outer(n[:, 1], sub[:, 1])
                          + np.outer(n[:, 2], sub[:, 2]) - offset[:, None])
            counts = (dist < threshold_m).sum(axis=1)
            i = int(np.argmax(counts))
            if best is None or counts[i] > best[0]:
                best = (int(counts[i]), n[i], float(n[i] @ p0[i]))
                w = best[0] / len(sub)
                needed = (int(math.ceil(math.log(1 - confidence) / math.log(1 - w ** 3)))
                          if 0 < w < 1 else 1)
        done += batch
    if best is None:
        return None
    _, n, d = best
    inliers = pts[np.abs(pts[:, 0] * n[0] + pts[:, 1] * n[1] + pts[:, 2] * n[2] - d)
                  < threshold_m]
    if len(inliers) > 20000:  # the refit is as good on a sample and 5x faster
        inliers = inliers[rng.choice(len(inliers), 20000, replace=False)]
    if len(inliers) < 3:
        return None
    return _svd_plane(inliers)


_HALF_NEIGHBOURS = np.array([(dx, dy, dz) for dx in (-1, 0, 1) for dy in (-1, 0, 1)
                             for dz in (-1, 0, 1) if (dx, dy, dz) > (0, 0, 0)], dtype=np.int64)
"""The 13 of a voxel's 26 neighbours that come after it: each adjacent pair is found once."""


def voxel_components(points: np.ndarray, voxel_m: float | tuple[float, float, float],
                     min_points: int) -> list[np.ndarray]:
    """Euclidean clusters: label occupied voxels (26-connected); each cluster's point indices.

    voxel_m may differ per axis: taller voxels keep a steeply seen side face in one piece
    while narrow ones keep neighbours a centimetre apart from merging. Only occupied voxels
    are visited (a sorted key per voxel, neighbours found by binary search): a dense grid
    over a wide table is mostly empty, and labelling it cost 1-2 ms a call. Clusters come
    in the order scipy's `ndimage.label` numbers them (by their first voxel, x major).
    """
    if len(points) == 0:
        return []
    lo = points.min(axis=0)
    # +1: a neighbour's coordinate stays within 0..extent + 1, so keys never alias.
    idx = np.floor((points - lo) / np.asarray(voxel_m)).astype(np.int64) + 1
    ny, nz = int(idx[:, 1].max()) + 2, int(idx[:, 2].max()) + 2
    keys, point_voxel = np.unique((idx[:, 0] * ny + idx[:, 1]) * nz + idx[:, 2],
                                  return_inverse=True)
    steps = (_HALF_NEIGHBOURS[:, 0] * ny + _HALF_NEIGHBOURS[:, 1]) * nz + _HALF_NEIGHBOURS[:, 2]
    wanted = keys[None, :] + steps[:, None]
    found = np.minimum(np.searchsorted(keys, wanted), len(keys) - 1)
    hit = (keys[found] == wanted).T  # voxel-major: each voxel's edges in one run
    # The CSR arrays directly, float64 as csgraph wants them: scipy's own conversions
    # from coordinate lists cost more than the labelling.
    indptr = np.zeros(len(keys) + 1, dtype=np.int32)
    np.cumsum(hit.sum(axis=1), out=indptr[1:])
    cols = found.T[hit].astype(np.int32)
    graph = csr_matrix((np.ones(len(cols)), cols, indptr), shape=(len(keys), len(keys)))
    n, voxel_labels = connected_components(graph, directed=False)
    point_labels = voxel_labels[point_voxel.ravel()]
    order = np.argsort(point_labels, kind="stable")
    bounds = np.searchsorted(point_labels[order], np.arange(n + 1))
    out = [order[bounds[k]:bounds[k + 1]] for k in range(n)]
    return [c for c in out if len(c) >= min_points]


def sorted_quantile(values: np.ndarray, q: float) -> float:
    """The q-quantile of already sorted values, as np.quantile's default (linear) gives it:
    ten times cheaper when several quantiles are read off one sort."""
    pos = q * (len(values) - 1)
    i = int(pos)
    if i + 1 >= len(values):
        return float(values[-1])
    return float(values[i] + (values[i + 1] - values[i]) * (pos - i))


def color_classes(rgb: np.ndarray) -> np.ndarray:
    """Index into SATURATED_COLORS of the nearest chroma (rgb / max) for each N x 3 pixel.

    Flat shading scales all three channels of a face alike, so dividing by the largest
    keeps a face's colour whether it is lit or in shade (orange stays orange, not brown).
    """
    px = rgb.astype(np.float32)
    chroma = px / np.maximum(px.max(axis=1, keepdims=True), 1.0)
    d = ((chroma[:, None, :] - _CHROMA[None, :, :]) ** 2).sum(axis=2)
    return np.argmin(d, axis=1)


@dataclass(frozen=True)
class Rect:
    """An oriented rectangle on the ground plane: centre, yaw and extents along its own axes."""

    center: tuple[float, float]
    yaw_deg: float
    extents: tuple[float, float]


def oriented_rect(xy: np.ndarray, trim: float = 0.0) -> Rect:
    """The minimum-area rectangle around points (cv2.minAreaRect), extents cut at `trim` quantiles.

    The yaw comes from the rectangle's first side; trimming the extents to quantiles
    keeps a few noisy points from inflating the size.
    """
    (_, _), (_, _), angle = cv2.minAreaRect(xy.astype(np.float32))
    yaw = math.radians(angle)
    u = np.array([math.cos(yaw), math.sin(yaw)])
    v = np.array([-u[1], u[0]])
    pu, pv = xy @ u, xy @ v
    if trim > 0:
        (u0, u1), (v0, v1) = np.quantile(pu, [trim, 1 - trim]), np.quantile(pv, [trim, 1 - trim])
    else:
        u0, u1, v0, v1 = pu.min(), pu.max(), pv.min(), pv.max()
    mid = u * (u0 + u1) / 2 + v * (v0 + v1) / 2
    return Rect((float(mid[0]), float(mid[1])), float(angle), (float(u1 - u0), float(v1 - v0)))


def canonical_yaw(yaw_deg: float, extents: tuple[float, float],
                  square_tol: float = 0.15) -> tuple[float, tuple[float, float]]:
    """One name for a symmetric footprint's yaw: a near-square in (-45, 45], else long side
    first with yaw in (-90, 90]; the extents are swapped to match."""
    sx, sy = extents
    if abs(sx - sy) <= square_tol * max(sx, sy):
        yaw = yaw_deg
        while yaw > 45.0:
            yaw, sx, sy = yaw - 90.0, sy, sx
        while yaw <= -45.0:
            yaw, sx, sy = yaw + 90.0, sy, sx
        return yaw, (sx, sy)
    if sx < sy:
        yaw_deg, sx, sy = yaw_deg + 90.0, sy, sx
    yaw = (yaw_deg + 90.0) % 180.0 - 90.0
    return (90.0 if yaw == -90.0 else yaw), (sx, sy)


def outline_rect(xy: np.ndarray, step_deg: float = 1.0) -> Rect:
    """The rectangle whose edges the points lie on: for the visible side faces of a box.

    Points on two perpendicular faces (an L) leave cv2.minAreaRect a tie between the
    true rectangle and one turned 45 degrees; scoring each candidate yaw by the mean
    distance of the points to the nearest edge of their bounding box does not.
    """
    angles = np.radians(np.arange(0.0, 90.0, step_deg))
    u = np.stack([np.cos(angles), np.sin(angles)], axis=1)
    pu = xy @ u.T
    pv = xy @ np.stack([-u[:, 1], u[:, 0]], axis=1).T
    lo_u, hi_u = pu.min(axis=0), pu.max(axis=0)
    lo_v, hi_v = pv.min(axis=0), pv.max(axis=0)
    dist = np.minimum(np.minimum(pu - lo_u, hi_u - pu), np.minimum(pv - lo_v, hi_v - pv))
    k = int(np.argmin(dist.mean(axis=0)))
    c = u[k] * (lo_u[k] + hi_u[k]) / 2 + np.array([-u[k, 1], u[k, 0]]) * (lo_v[k] + hi_v[k]) / 2
    return Rect((float(c[0]), float(c[1])), float(np.degrees(angles[k])),
                (float(hi_u[k] - lo_u[k]), float(hi_v[k] - lo_v[k])))


def hull_fill(xy: np.ndarray, rect: Rect) -> float:
    """Area of the points' convex hull over the rectangle's area: 1 for boxes, ~0.79 for discs."""
    area = rect.extents[0] * rect.extents[1]
    if area <= 0 or len(xy) < 3:
        return 1.0
    hull = cv2.convexHull(xy.astype(np.float32))
    return float(cv2.contourArea(hull)) / area
