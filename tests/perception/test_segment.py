"""Point-cloud pieces on made-up points: plane, voxel clusters, colours, rectangles."""

from __future__ import annotations

import math

import numpy as np

from marcer.perception.segment import (
    SATURATED_COLORS,
    canonical_yaw,
    color_classes,
    fit_plane,
    hull_fill,
    oriented_rect,
    outline_rect,
    voxel_components,
)


def _square(center: tuple[float, float], edge: float, yaw_deg: float, n: int = 30) -> np.ndarray:
    g = np.linspace(-edge / 2, edge / 2, n)
    u, v = np.meshgrid(g, g)
    c, s = math.cos(math.radians(yaw_deg)), math.sin(math.radians(yaw_deg))
    pts = np.stack([u.ravel(), v.ravel()], axis=1) @ np.array([[c, s], [-s, c]])
    return pts + np.asarray(center)


def test_ransac_finds_a_tilted_plane_among_clutter() -> None:
    rng = np.random.default_rng(0)
    xy = rng.uniform(-0.3, 0.3, (5000, 2))
    z = 0.02 * xy[:, 0] - 0.01 * xy[:, 1] + 0.1 + rng.normal(0, 0.001, 5000)
    clutter = rng.uniform([-0.3, -0.3, 0.1], [0.3, 0.3, 0.3], (2000, 3))
    plane = fit_plane(np.vstack([np.column_stack([xy, z]), clutter]), 0.004, rng)
    assert plane is not None
    assert abs(plane.a - 0.02) < 2e-3 and abs(plane.b + 0.01) < 2e-3 and abs(plane.c - 0.1) < 5e-4
    assert abs(float(plane.height_at(0.1, 0.1)) - 0.101) < 5e-4


def test_ransac_ignores_walls() -> None:
    rng = np.random.default_rng(1)
    wall = np.column_stack([np.zeros(3000), rng.uniform(-1, 1, 3000), rng.uniform(0, 1, 3000)])
    floor = np.column_stack([rng.uniform(-1, 1, (1500, 2)), np.zeros(1500)])
    plane = fit_plane(np.vstack([wall, floor]), 0.004, rng)
    assert plane is not None and abs(plane.c) < 1e-3 and abs(plane.a) < 1e-3


def test_voxel_components_split_what_is_apart() -> None:
    a = np.column_stack([_square((0.0, 0.0), 0.05, 0.0), np.full(900, 0.05)])
    b = np.column_stack([_square((0.08, 0.0), 0.05, 0.0), np.full(900, 0.05)])  # 3 cm gap
    comps = voxel_components(np.vstack([a, b]), (0.004, 0.004, 0.008), 40)
    assert sorted(len(c) for c in comps) == [900, 900]
    speck = np.array([[0.5, 0.5, 0.5]])
    assert len(voxel_components(np.vstack([a, speck]), 0.006, 40)) == 1


def test_colour_classes_ignore_shading() -> None:
    rgb = np.array([[217, 25, 25], [108, 12, 12], [255, 127, 13], [128, 64, 7], [25, 64, 230]],
                   dtype=np.uint8)
    names = [SATURATED_COLORS[i] for i in color_classes(rgb)]
    assert names == ["red", "red", "orange", "orange", "blue"]


def test_rectangles_and_yaw() -> None:
    pts = _square((0.3, -0.2), 0.05, 30.0)
    r = oriented_rect(pts)
    yaw, ext = canonical_yaw(r.yaw_deg, r.extents)
    assert abs(yaw - 30.0) < 0.5 and all(abs(e - 0.05) < 1e-3 for e in ext)
    assert abs(r.center[0] - 0.3) < 1e-4 and abs(r.center[1] + 0.2) < 1e-4
    assert hull_fill(pts, r) > 0.95
    theta = np.linspace(0, 2 * np.pi, 200)
    disc = np.column_stack([np.cos(theta), np.sin(theta)]) * 0.03
    assert hull_fill(disc, oriented_rect(disc)) < 0.86


def test_outline_of_two_faces_is_not_turned_45_degrees() -> None:
    t = np.linspace(0.0, 0.05, 40)
    ell = np.vstack([np.column_stack([np.full(40, 0.05), t]), np.column_stack([t, np.zeros(40)])])
    r = outline_rect(ell)
    yaw, ext = canonical_yaw(r.yaw_deg, r.extents)
    assert abs(yaw) < 1.0 and all(abs(e - 0.05) < 1e-3 for e in ext)


def test_canonical_yaw() -> None:
    assert canonical_yaw(80.0, (0.05, 0.05)) == (-10.0, (0.05, 0.05))
    yaw, ext = canonical_yaw(10.0, (0.03, 0.08))
    assert yaw == 100.0 - 180.0 and ext == (0.08, 0.03)
