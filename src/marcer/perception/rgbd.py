"""The RGB-D pipeline (the Baxter stacker's): render, deproject, crop, remove planes, cluster, fit.

render RGB + depth → deproject to world points → crop the work volume (pass-through) →
RANSAC-remove each support plane and the shelves' panels → HSV saturation gate →
per-colour voxel connected components → per object: top face, yaw (minimum-area
rectangle), size (height above its support, which may be another object), colour, kind.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Protocol

import cv2
import numpy as np

from marcer.perception.base import PerceptionMode
from marcer.perception.segment import (
    SATURATED_COLORS,
    Plane,
    Rect,
    canonical_yaw,
    color_classes,
    fit_plane,
    hull_fill,
    oriented_rect,
    outline_rect,
    voxel_components,
)
from marcer.scene.detection import Detection
from marcer.scene.layout import (
    BOARD_THICKNESS_M,
    SHELF_PANEL_M,
    TABLE_THICKNESS_M,
    Layout,
    Region,
)
from marcer.sim.camera import CameraImage, CameraSpec


class CameraSource(Protocol):
    """Where frames come from: the simulated World, or the sim node's camera topics."""

    @property
    def layout(self) -> Layout:
        """The scene's static geometry."""

    @property
    def time_s(self) -> float:
        """The time of the newest frame (s)."""

    def render(self, camera: CameraSpec | None = None, *,
               hide_zones: bool = False) -> CameraImage:
        """A frame from the camera."""

HEAD_ELEVATION_DEG = 60.0
"""How steeply the head camera looks down: tops are seen whole, fronts still show."""


def head_camera(layout: Layout, toward_xy: tuple[float, float] = (1.0, 0.0), *,
                elevation_deg: float = HEAD_ELEVATION_DEG, fov_deg: float = 55.0,
                width: int = 640, height: int = 480) -> CameraSpec:
    """A camera on the person's side that frames every surface of the layout, looking down.

    It looks at the middle of all surfaces from the direction of toward_xy (the person),
    just far enough away for a circle around them all to fit the narrower field of view.
    """
    corners = [(x, y) for r in layout.regions.values()
               for x in r.bounds[:2] for y in r.bounds[2:]]
    corners += [(s.center[0] + dx * s.size[0] / 2, s.center[1] + dy * s.size[1] / 2)
                for s in layout.shelves.values() for dx in (-1, 1) for dy in (-1, 1)]
    xs, ys = [c[0] for c in corners] or [0.5], [c[1] for c in corners] or [0.0]
    cx, cy = (min(xs) + max(xs)) / 2, (min(ys) + max(ys)) / 2
    tops = [r.top for r in layout.regions.values()] or [0.0]
    radius = max(math.hypot(x - cx, y - cy) for x, y in zip(xs, ys, strict=True)) + 0.03
    half_fov = math.radians(fov_deg) / 2
    half_fov = min(half_fov, math.atan(math.tan(half_fov) * width / height))
    dist = radius / math.tan(half_fov)
    ux, uy = toward_xy[0] - cx, toward_xy[1] - cy
    norm = math.hypot(ux, uy) or 1.0
    el = math.radians(elevation_deg)
    eye = (cx + dist * math.cos(el) * ux / norm, cy + dist * math.cos(el) * uy / norm,
           min(tops) + dist * math.sin(el))
    return CameraSpec(eye=eye, target=(cx, cy, min(tops)), fov_deg=fov_deg, width=width,
                      height=height)


@dataclass(frozen=True)
class RgbdConfig:
    """Settings of the pipeline; the defaults suit 640 x 480 frames of tabletop blocks."""

    camera: CameraSpec | None = None
    """Where the sensor is; None: a head camera framing the scene from the person's side."""
    depth_noise_m: float = 0.0
    """Standard deviation of Gaussian noise added to each depth pixel (a real sensor's)."""
    voxel_m: tuple[float, float, float] = (0.004, 0.004, 0.008)
    """Voxel extents x, y, z for connected components: objects 8 mm apart may merge."""
    min_points: int = 40
    """Smallest cluster reported as an object."""
    saturation_min: int = 120
    """HSV saturation gate (0..255): coloured objects pass, wood, metal and the robot do not."""
    value_min: int = 30
    """HSV value gate: pixels darker than this have no reliable hue."""
    plane_threshold_m: float = 0.004
    """RANSAC inlier distance without noise (three noise deviations are added)."""
    plane_search_m: float = 0.03
    """How far from a surface's nominal height its plane is searched for."""
    max_height_m: float = 0.45
    """Top of the work volume above the highest surface."""
    seed: int = 0


@dataclass
class _Blob:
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


class RgbdPipeline:
    """The point-cloud pipeline on one frame; knows the static layout, not the objects."""

    def __init__(self, layout: Layout, config: RgbdConfig | None = None):
        self.layout = layout
        self.config = config or RgbdConfig()
        self.rng = np.random.default_rng(self.config.seed)
        self.camera = self.config.camera or head_camera(layout, layout.spec.user.position)
        self.planes: dict[str, Plane] = {}
        self._ray_cache: tuple[object, np.ndarray, np.ndarray] | None = None
        self.regions = layout.support_regions()
        tops = [r.top for r in self.regions] or [0.0]
        self.z_range = (min(tops) - 0.05, max(tops) + self.config.max_height_m)

    # -- stages ---------------------------------------------------------------------------
    def _rays(self, image: CameraImage) -> tuple[np.ndarray, np.ndarray]:
        """The camera centre and, per pixel, the world ray reaching unit optical depth (cached)."""
        key = (image.spec, image.view.tobytes(), image.projection.tobytes())
        if self._ray_cache is None or self._ray_cache[0] != key:
            h, w = image.depth_m.shape
            proj, view = image.projection, image.view
            # Pixel sampling as in CameraImage.points_world (TinyRenderer's corners), for a
            # symmetric pinhole as computeProjectionMatrixFOV makes.
            xs = (np.arange(w) / w * 2.0 - 1.0) / proj[0, 0]
            ys = (1.0 - (np.arange(h) + 1.0) / h * 2.0) / proj[1, 1]
            rot = view[:3, :3]
            cam = np.stack([np.broadcast_to(xs[None, :], (h, w)),
                            np.broadcast_to(ys[:, None], (h, w)), -np.ones((h, w))], axis=-1)
            rays = np.einsum("hwk,kj->jhw", cam, rot).astype(np.float32)
            centre = (-rot.T @ view[:3, 3]).astype(np.float32)
            self._ray_cache = (key, centre, rays)
        return self._ray_cache[1], self._ray_cache[2]

    def _cloud(self, image: CameraImage) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Points (N x 3), their pixels' HSV (N x 3) and RGB (N x 3), cropped to the work volume."""
        cfg = self.config
        depth = image.depth_m
        if cfg.depth_noise_m > 0:
            depth = depth + self.rng.normal(0.0, cfg.depth_noise_m, depth.shape).astype(np.float32)
        centre, rays = self._rays(image)
        # Whole-image arithmetic first, one gather at the end: cheaper than masking early.
        x = centre[0] + depth * rays[0]
        y = centre[1] + depth * rays[1]
        z = centre[2] + depth * rays[2]
        keep = (depth < image.spec.far_m * 0.999) & (z >= self.z_range[0]) & (z <= self.z_range[1])
        inside = np.zeros_like(keep)
        m = cfg.plane_search_m
        for r in self.regions:
            x0, x1, y0, y1 = r.bounds
            inside |= (x >= x0 - m) & (x <= x1 + m) & (y >= y0 - m) & (y <= y1 + m)
        keep &= inside
        rows, cols = np.nonzero(keep)
        pts = np.stack([x[rows, cols], y[rows, cols], z[rows, cols]], axis=1)
        hsv = cv2.cvtColor(image.rgb, cv2.COLOR_RGB2HSV)[rows, cols]
        return pts, hsv, image.rgb[rows, cols]

    def _remove_planes(self, pts: np.ndarray) -> np.ndarray:
        """Fit each support surface's plane by RANSAC; a mask of the points not on any surface."""
        cfg = self.config
        thr = cfg.plane_threshold_m + 3.0 * cfg.depth_noise_m
        keep = np.ones(len(pts), dtype=bool)
        for r in self.regions:
            foot = _in_footprint(pts, r, 0.008)
            near = foot & (np.abs(pts[:, 2] - r.top) < cfg.plane_search_m)
            plane = fit_plane(pts[near], thr, self.rng) if near.sum() >= 50 else None
            plane = plane or Plane(0.0, 0.0, r.top)
            self.planes[r.name] = plane
            # Only a band: the surface's top and its front edge, not what stands under a board.
            thickness = TABLE_THICKNESS_M if r.kind == "table" else BOARD_THICKNESS_M
            h = plane.above(pts)
            keep &= ~(foot & (h < thr) & (h > -thickness - 0.01))
        for shelf in self.layout.shelves.values():
            keep &= ~self._shelf_panels(pts, shelf.name)
        return keep

    def _shelf_panels(self, pts: np.ndarray, shelf: str) -> np.ndarray:
        """Points on a shelf's side and back panels: inside its footprint, outside every board."""
        frame = self.layout.shelves[shelf]
        hx, hy = frame.size[0] / 2 + 0.008, frame.size[1] / 2 + 0.008
        foot = ((np.abs(pts[:, 0] - frame.center[0]) <= hx)
                & (np.abs(pts[:, 1] - frame.center[1]) <= hy)
                & (pts[:, 2] <= frame.height + 0.01))
        on_board = np.zeros(len(pts), dtype=bool)
        for name in frame.boards:
            on_board |= _in_footprint(pts, self.layout.regions[name], -0.003 - SHELF_PANEL_M / 4)
        return foot & ~on_board

    def _blob(self, pts: np.ndarray, eye: np.ndarray, pixel_rad: float, color: str) -> _Blob:
        """Measure one cluster: its top face (if seen), footprint rectangle, heights, shape."""
        sigma = self.config.depth_noise_m
        z = pts[:, 2]
        z_hi = float(np.quantile(z, 0.98))
        top = z >= z_hi - max(0.004, 4.0 * sigma)
        top_z = float(np.median(z[top]))
        # A narrow band: side-face points just under the top edge would widen the face.
        top = np.abs(z - top_z) <= max(0.003, 1.5 * sigma)
        top_z = float(np.mean(z[top])) if top.any() else top_z
        # Noise moves a point along its ray: slide the top face's points back along their
        # rays onto the plane z = top_z, which undoes the noise for points truly on it.
        rays = pts[top] - eye
        scale = (top_z - eye[2]) / np.where(np.abs(rays[:, 2]) < 1e-6, -1e-6, rays[:, 2])
        top_xy = eye[:2] + rays[:, :2] * scale[:, None]
        ranges = np.linalg.norm(rays, axis=1)
        pixel_area = (ranges * pixel_rad) ** 2 / np.maximum(np.abs(rays[:, 2]) / ranges, 0.2)
        trim = 0.02 if sigma > 0 else 0.0
        rect = oriented_rect(top_xy, trim) if len(top_xy) >= 3 else oriented_rect(pts[:, :2])
        area = rect.extents[0] * rect.extents[1]
        # A face, not the top edge of a side face: it fills its rectangle and has some depth.
        top_visible = (len(top_xy) >= 20 and min(rect.extents) >= 0.01
                       and pixel_area.sum() / area >= 0.5)
        is_round = top_visible and hull_fill(top_xy, rect) < 0.86
        if not top_visible:
            rect = self._side_footprint(pts[:, :2], eye)
            # A side face reaches up to the (hidden) top edge: take its highest points.
            top_z = float(np.quantile(z, 0.99))
        xy = pts[:, :2].copy()
        xy[top] = top_xy
        return _Blob(color, rect, top_z, float(np.quantile(z, 0.01)), top_visible, is_round,
                     len(pts), xy)

    def _side_footprint(self, xy: np.ndarray, eye: np.ndarray) -> Rect:
        """Footprint from side faces only (a stacked object's top is hidden under the next one).

        Two visible faces outline the rectangle; a single face gives its width, and the
        depth behind it is taken equal (blocks are square).
        """
        rect = outline_rect(xy)
        sx, sy = rect.extents
        if min(sx, sy) >= 0.5 * max(sx, sy):
            return rect
        yaw = math.radians(rect.yaw_deg)
        thin = np.array([-math.sin(yaw), math.cos(yaw)]) if sx > sy else np.array(
            [math.cos(yaw), math.sin(yaw)])
        centre = np.asarray(rect.center)
        away = 1.0 if float(thin @ (centre - eye[:2])) > 0 else -1.0
        face = xy @ thin
        wide = max(sx, sy)
        shift = (float(np.median(face)) - float(centre @ thin)) + away * wide / 2
        centre = centre + thin * shift
        return Rect((float(centre[0]), float(centre[1])), rect.yaw_deg, (wide, wide))

    def _support(self, blob: _Blob, blobs: list[_Blob]) -> tuple[float, _Blob | None]:
        """Height of what the blob rests on (and the blob under it): an object, else a surface."""
        cx, cy = blob.rect.center
        under: _Blob | None = None
        for other in blobs:
            if other is blob or other.top_z >= blob.top_z - 0.01:
                continue
            if abs(other.top_z - blob.min_z) > 0.02:
                continue
            # Either footprint may be the poor one (a sliver of a mostly hidden object).
            ox, oy = other.rect.center
            if not (_rect_contains(other.rect, cx, cy) or _rect_contains(blob.rect, ox, oy)):
                continue
            if under is None or other.top_z > under.top_z:
                under = other
        if under is not None:
            return under.top_z, under
        best: float | None = None
        for r in self.regions:
            if not r.contains_xy(cx, cy, margin=-0.01):
                continue
            h = float(self.planes.get(r.name, Plane(0.0, 0.0, r.top)).height_at(cx, cy))
            if h <= blob.min_z + 0.01 and (best is None or h > best):
                best = h
        return (blob.min_z if best is None else best), None

    # -- the whole frame ------------------------------------------------------------------
    def run(self, image: CameraImage, timestamp_s: float = 0.0) -> list[Detection]:
        """Detect the coloured objects in one frame."""
        cfg = self.config
        pts, hsv, rgb = self._cloud(image)
        keep = self._remove_planes(pts)
        keep &= (hsv[:, 1] >= cfg.saturation_min) & (hsv[:, 2] >= cfg.value_min)
        pts, rgb = pts[keep], rgb[keep]
        classes = color_classes(rgb) if len(rgb) else np.zeros(0, dtype=np.int64)
        eye = np.asarray(image.spec.eye, dtype=np.float64)
        pixel_rad = 2.0 * math.tan(math.radians(image.spec.fov_deg) / 2) / image.spec.height
        blobs: list[_Blob] = []
        for k in np.unique(classes):
            sel = np.flatnonzero(classes == k)
            for comp in voxel_components(pts[sel], cfg.voxel_m, cfg.min_points):
                blobs.append(self._blob(pts[sel[comp]].astype(np.float64), eye, pixel_rad,
                                        SATURATED_COLORS[int(k)]))
        below: dict[int, _Blob] = {}
        for blob in sorted(blobs, key=lambda b: b.min_z):
            blob.support_z, under = self._support(blob, blobs)
            if under is not None:
                below[id(under)] = under
        for blob in below.values():
            blob.rect = _covered_footprint(blob, eye)
        return [_detection(b, timestamp_s) for b in blobs]


def _covered_footprint(blob: _Blob, eye: np.ndarray) -> Rect:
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


def _in_footprint(pts: np.ndarray, region: Region, margin: float) -> np.ndarray:
    """Points over a region's footprint grown by margin (shrunk when negative)."""
    x0, x1, y0, y1 = region.bounds
    return ((pts[:, 0] >= x0 - margin) & (pts[:, 0] <= x1 + margin)
            & (pts[:, 1] >= y0 - margin) & (pts[:, 1] <= y1 + margin))


def _rect_contains(rect: Rect, x: float, y: float, margin: float = 0.01) -> bool:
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


def _detection(blob: _Blob, timestamp_s: float) -> Detection:
    height = max(blob.top_z - blob.support_z, 0.005)
    yaw, (sx, sy) = canonical_yaw(blob.rect.yaw_deg, blob.rect.extents)
    if blob.round:
        yaw, sx = 0.0, (sx + sy) / 2
        sy = sx
    size = (sx, sy, height)
    pos = (blob.rect.center[0], blob.rect.center[1], blob.support_z + height / 2)
    return Detection("", classify_kind(size, blob.round), blob.color, pos, yaw, size,
                     min(1.0, blob.n_points / 150.0), timestamp_s)


class RgbdPerception(PerceptionMode):
    """Renders the world's camera and runs the pipeline; detections come without ids."""

    default_rate_hz = 5.0
    """A render and the pipeline take about 0.1 s of CPU a frame."""

    def __init__(self, world: CameraSource, *, config: RgbdConfig | None = None,
                 rate_hz: float | None = None):
        super().__init__(rate_hz)
        self.world = world
        self.pipeline = RgbdPipeline(world.layout, config)
        self.last_image: CameraImage | None = None
        self.last_render_ms = 0.0
        self.last_pipeline_ms = 0.0

    def detect(self) -> list[Detection]:
        """Render a frame (zones hidden: a real camera does not see them) and detect objects."""
        image = self.world.render(self.pipeline.camera, hide_zones=True)
        t0 = time.perf_counter()
        out = self.pipeline.run(image, self.world.time_s)
        self.last_pipeline_ms = (time.perf_counter() - t0) * 1000
        self.last_image, self.last_render_ms = image, image.render_ms
        return out
