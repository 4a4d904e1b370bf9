"""The RGB-D pipeline (the Baxter stacker's): render, deproject, crop, remove planes, cluster, fit.

Per fixed camera of the scene: render RGB + depth → deproject to world points → crop the
work volume (pass-through) → RANSAC-remove each support plane and the shelves' panels →
split what stands above them: saturated points by colour (per-colour voxel connected
components), the rest (white, grey, black, glass-like; the robot's own pixels filtered
out) by depth alone → per object: top face, yaw (minimum-area rectangle), size (height
above its support, which may be another object), colour, kind. The cameras' detections
are then fused into one list: the same object seen twice is one detection, from the
better view. The wrist camera is rendered only on request (`look_closely`).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, replace
from typing import Protocol, runtime_checkable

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
    sorted_quantile,
    voxel_components,
)
from marcer.scene.detection import Detection, Vec3
from marcer.scene.layout import (
    BOARD_THICKNESS_M,
    SHELF_PANEL_M,
    TABLE_THICKNESS_M,
    Layout,
    Region,
)
from marcer.scene.spec import NAMED_COLORS, CameraSpecEntry
from marcer.sim.camera import CameraImage, CameraSpec, fov_of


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


OVERHEAD_ELEVATION_DEG = 80.0
"""The overhead camera: nearly straight down (exactly down leaves the view's up undefined),
leaning toward the person so that the arm, on the other side, hides less."""


def fixed_camera(layout: Layout, entry: CameraSpecEntry) -> CameraSpec:
    """The CameraSpec of a scene's fixed camera (placed by name, or by eye and target)."""
    if entry.kind != "fixed":
        raise ValueError(f"camera {entry.name!r} is a wrist camera: it has no fixed pose")
    width, height = entry.resolution
    sensor = {"name": entry.name, "intrinsics": entry.intrinsics,
              "depth_noise_m": entry.noise.depth_sd, "dropout": entry.noise.dropout}
    if entry.place is not None:
        elevation = HEAD_ELEVATION_DEG if entry.place == "person" else OVERHEAD_ELEVATION_DEG
        cam = head_camera(layout, layout.spec.user.position, elevation_deg=elevation,
                          fov_deg=entry.fov, width=width, height=height)
        return replace(cam, **sensor)  # type: ignore[arg-type]
    assert entry.eye is not None and entry.target is not None  # the scene model checks it
    return CameraSpec(eye=entry.eye, target=entry.target, fov_deg=entry.fov, width=width,
                      height=height, **sensor)  # type: ignore[arg-type]


def scene_cameras(layout: Layout) -> list[CameraSpec]:
    """The scene's fixed cameras (its declared ones, or the default set-up), in file order."""
    return [fixed_camera(layout, c) for c in layout.spec.camera_set if c.kind == "fixed"]


def wrist_entry(layout: Layout) -> CameraSpecEntry | None:
    """The scene's wrist camera, if it has one."""
    return next((c for c in layout.spec.camera_set if c.kind == "wrist"), None)


def wrist_camera(entry: CameraSpecEntry, tcp_position: Vec3,
                 tcp_orientation: tuple[float, float, float, float]) -> CameraSpec:
    """Where the wrist camera is with the TCP at this pose: offset in the TCP frame, looking
    along its approach (+z) axis, image up along the TCP's x axis."""
    import pybullet as p  # pure math, as in camera_matrices

    rot = np.asarray(p.getMatrixFromQuaternion(tcp_orientation), dtype=np.float64).reshape(3, 3)
    eye = np.asarray(tcp_position) + rot @ np.asarray(entry.offset)
    width, height = entry.resolution
    return CameraSpec(eye=tuple(eye.tolist()), target=tuple((eye + rot[:, 2]).tolist()),
                      up=tuple(rot[:, 0].tolist()), fov_deg=entry.fov, width=width,
                      height=height, near_m=0.02, name=entry.name, intrinsics=entry.intrinsics,
                      depth_noise_m=entry.noise.depth_sd, dropout=entry.noise.dropout)


@dataclass(frozen=True)
class RgbdConfig:
    """Settings of the pipeline; the defaults suit tabletop objects at 320 x 240 to 640 x 480."""

    camera: CameraSpec | None = None
    """The camera `RgbdPipeline.camera` names; None: the scene's first fixed camera."""
    depth_noise_m: float = 0.0
    """Standard deviation of Gaussian noise added to each depth pixel; 0: the camera's own."""
    voxel_m: tuple[float, float, float] = (0.004, 0.004, 0.008)
    """Smallest voxel extents x, y, z for connected components: objects 8 mm apart may merge."""
    voxel_pixels: tuple[float, float] = (1.4, 2.5)
    """Voxels at least this many pixel footprints wide (x, y) and tall (z) at the camera's
    working distance: a coarse frame's points are farther apart, and would fall into
    voxels that do not touch (one object split in two)."""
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
    pale_min_points: int = 60
    """Smallest cluster of unsaturated points reported: depth alone has no colour to agree."""
    merge_m: float = 0.03
    """Detections of two cameras closer than this (and of one colour) are one object."""
    seed: int = 0


RAY_CACHE_SIZE = 8
"""Camera poses whose pixel rays are kept."""
ROUND_FILL = 0.9
"""A top face filling less of its rectangle than this is round: a disc's outline fills about
0.79 of it (0.81-0.86 sampled at 320 x 240), a rectangle's 0.95 and more."""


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
        self.camera = self.config.camera or scene_cameras(layout)[0]
        self.planes: dict[str, Plane] = {}
        self._ray_cache: dict[object, tuple[np.ndarray, np.ndarray]] = {}
        self.regions = layout.support_regions()
        tops = [r.top for r in self.regions] or [0.0]
        self.z_range = (min(tops) - 0.05, max(tops) + self.config.max_height_m)

    # -- stages ---------------------------------------------------------------------------
    def _rays(self, image: CameraImage) -> tuple[np.ndarray, np.ndarray]:
        """The camera centre and, per pixel, the world ray reaching unit optical depth (cached
        per camera pose: the fixed cameras' rays are computed once)."""
        key = (image.spec, image.view.tobytes(), image.projection.tobytes())
        if key not in self._ray_cache:
            h, w = image.depth_m.shape
            proj, view = image.projection, image.view
            # Pixel sampling as in CameraImage.points_world (TinyRenderer's corners); the
            # principal point's offset (proj[0, 2], proj[1, 2]) is 0 for a symmetric pinhole.
            xs = (np.arange(w) / w * 2.0 - 1.0 + proj[0, 2]) / proj[0, 0]
            ys = (1.0 - (np.arange(h) + 1.0) / h * 2.0 + proj[1, 2]) / proj[1, 1]
            rot = view[:3, :3]
            cam = np.stack([np.broadcast_to(xs[None, :], (h, w)),
                            np.broadcast_to(ys[:, None], (h, w)), -np.ones((h, w))], axis=-1)
            rays = np.einsum("hwk,kj->jhw", cam, rot).astype(np.float32)
            centre = (-rot.T @ view[:3, 3]).astype(np.float32)
            if len(self._ray_cache) >= RAY_CACHE_SIZE:  # wrist views: a new pose each look
                self._ray_cache.pop(next(iter(self._ray_cache)))
            self._ray_cache[key] = (centre, rays)
        return self._ray_cache[key]

    def _sigma(self, image: CameraImage) -> float:
        """The depth noise the frame carries: the setting's, else the camera's own."""
        return self.config.depth_noise_m or image.spec.depth_noise_m

    def _cloud(self, image: CameraImage
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Points (N x 3), their pixels' HSV (N x 3) and RGB (N x 3), cropped to the work volume,
        and whether each is the robot's own (self filter)."""
        cfg = self.config
        depth = image.depth_m
        sigma = self._sigma(image)
        if sigma > 0:
            depth = depth + self.rng.normal(0.0, sigma, depth.shape).astype(np.float32)
        if image.spec.dropout > 0:  # pixels the sensor returned nothing for
            depth = np.where(self.rng.random(depth.shape) < image.spec.dropout,
                             np.float32(image.spec.far_m), depth)
        centre, rays = self._rays(image)
        # The pixels with a reading first (a sensor frame has no floor: most read nothing),
        # then the arithmetic on those alone, in flat index space.
        flat = np.flatnonzero(depth < image.spec.far_m * 0.999)
        d = depth.ravel()[flat]
        flat_rays = rays.reshape(3, -1)
        x = centre[0] + d * flat_rays[0, flat]
        y = centre[1] + d * flat_rays[1, flat]
        z = centre[2] + d * flat_rays[2, flat]
        keep = (z >= self.z_range[0]) & (z <= self.z_range[1])
        inside = np.zeros_like(keep)
        m = cfg.plane_search_m
        for r in self.regions:
            x0, x1, y0, y1 = r.bounds
            inside |= (x >= x0 - m) & (x <= x1 + m) & (y >= y0 - m) & (y <= y1 + m)
        keep &= inside
        pts = np.stack([x[keep], y[keep], z[keep]], axis=1)
        rows, cols = np.divmod(flat[keep], depth.shape[1])
        rgb = image.rgb[rows, cols]
        hsv = cv2.cvtColor(rgb[:, None, :], cv2.COLOR_RGB2HSV)[:, 0, :]
        robot = [b for b, n in image.labels.items() if n == "robot"]
        own = (np.isin(image.segmentation[rows, cols], robot) if robot
               else np.zeros(len(rows), dtype=bool))
        return pts, hsv, rgb, own

    def _remove_planes(self, pts: np.ndarray, sigma: float) -> np.ndarray:
        """Fit each support surface's plane by RANSAC; a mask of the points not on any surface."""
        cfg = self.config
        thr = cfg.plane_threshold_m + 3.0 * sigma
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

    def _blob(self, pts: np.ndarray, eye: np.ndarray, pixel_rad: float, color: str,
              sigma: float) -> _Blob:
        """Measure one cluster: its top face (if seen), footprint rectangle, heights, shape."""
        z = pts[:, 2]
        z_sorted = np.sort(z)  # every height quantile below is read off this one sort
        z_hi = sorted_quantile(z_sorted, 0.98)
        high = z_sorted[np.searchsorted(z_sorted, z_hi - max(0.004, 4.0 * sigma)):]
        top_z = sorted_quantile(high, 0.5)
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
        is_round = top_visible and hull_fill(top_xy, rect) < ROUND_FILL
        if not top_visible:
            rect = self._side_footprint(pts[:, :2], eye)
            # A side face reaches up to the (hidden) top edge: take its highest points.
            top_z = sorted_quantile(z_sorted, 0.99)
        xy = pts[:, :2].copy()
        xy[top] = top_xy
        return _Blob(color, rect, top_z, sorted_quantile(z_sorted, 0.01), top_visible, is_round,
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
    def _voxel(self, image: CameraImage, pixel_rad: float) -> tuple[float, float, float]:
        """Voxel extents for this frame: the setting's, grown with the pixel footprint."""
        cfg = self.config
        spec = image.spec
        footprint = math.dist(spec.eye, spec.target) * pixel_rad
        vx, vy, vz = cfg.voxel_m
        wide, tall = cfg.voxel_pixels[0] * footprint, cfg.voxel_pixels[1] * footprint
        return (max(vx, wide), max(vy, wide), max(vz, tall))

    def run(self, image: CameraImage, timestamp_s: float = 0.0) -> list[Detection]:
        """Detect the objects in one frame: coloured ones by colour, pale ones by depth."""
        return [_detection(b, timestamp_s, image.spec.name) for b in self._blobs(image)]

    def _blobs(self, image: CameraImage) -> list[_Blob]:
        cfg = self.config
        sigma = self._sigma(image)
        pts, hsv, rgb, own = self._cloud(image)
        above = self._remove_planes(pts, sigma)
        saturated = hsv[:, 1] >= cfg.saturation_min
        colored = above & saturated & (hsv[:, 2] >= cfg.value_min)
        # What stands above a surface and has no colour to go by (white, grey, black,
        # glass-like): depth finds it. Only where the robot's own pixels are known (a URDF
        # self filter; the sim's frames), else the grey arm would be taken for objects.
        self_filter = "robot" in image.labels.values()
        pale = above & ~saturated & ~own if self_filter else np.zeros_like(above)
        eye = np.asarray(image.spec.eye, dtype=np.float64)
        pixel_rad = 2.0 * math.tan(math.radians(fov_of(image.spec)) / 2) / image.spec.height
        voxel = self._voxel(image, pixel_rad)
        blobs: list[_Blob] = []
        cpts, crgb = pts[colored], rgb[colored]
        classes = color_classes(crgb) if len(crgb) else np.zeros(0, dtype=np.int64)
        for k in np.unique(classes):
            sel = np.flatnonzero(classes == k)
            for comp in voxel_components(cpts[sel], voxel, cfg.min_points):
                blobs.append(self._blob(cpts[sel[comp]].astype(np.float64), eye, pixel_rad,
                                        SATURATED_COLORS[int(k)], sigma))
        ppts, prgb = pts[pale], rgb[pale]
        for comp in voxel_components(ppts, voxel, cfg.pale_min_points):
            blob = self._blob(ppts[comp].astype(np.float64), eye, pixel_rad,
                              pale_color(prgb[comp]), sigma)
            blobs.append(blob)
        below: dict[int, _Blob] = {}
        for blob in sorted(blobs, key=lambda b: b.min_z):
            blob.support_z, under = self._support(blob, blobs)
            if under is not None:
                below[id(under)] = under
        for blob in below.values():
            blob.rect = _covered_footprint(blob, eye)
        return blobs

    def run_many(self, images: list[CameraImage], timestamp_s: float = 0.0,
                 extra: list[tuple[Detection, float]] | None = None) -> list[Detection]:
        """Detect in each camera's frame and fuse: one detection per object, the best view's
        (extra: other views with their weights, e.g. the wrist's close look)."""
        seen = [(_detection(b, timestamp_s, img.spec.name), _view_weight(b))
                for img in images for b in self._blobs(img)]
        # A close look adds to what the frames show; alone it is no new object.
        out = fuse([*seen, *(extra or [])], self.config.merge_m,
                   {img.spec.name for img in images}, frozenset(d.camera for d, _ in extra or []))
        return [replace(d, timestamp_s=timestamp_s) for d in out]


CLOSE_LOOK_S = 1.0
"""How long (simulated s) a wrist look stays fresh enough to be fused into a frame."""
CLOSE_LOOK_GAIN = 4.0
"""How much more a wrist view's points count than a fixed camera's (it is 3-5x closer)."""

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


def _view_weight(blob: _Blob) -> float:
    """How much one camera's view of an object counts when cameras are fused: its points,
    doubled when its top face was seen (the footprint and height are measured on it)."""
    return blob.n_points * (2.0 if blob.top_visible else 1.0)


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


def _detection(blob: _Blob, timestamp_s: float, camera: str = "") -> Detection:
    height = max(blob.top_z - blob.support_z, 0.005)
    yaw, (sx, sy) = canonical_yaw(blob.rect.yaw_deg, blob.rect.extents)
    if blob.round:
        yaw, sx = 0.0, (sx + sy) / 2
        sy = sx
    size = (sx, sy, height)
    pos = (blob.rect.center[0], blob.rect.center[1], blob.support_z + height / 2)
    return Detection("", classify_kind(size, blob.round), blob.color, pos, yaw, size,
                     min(1.0, blob.n_points / 150.0), timestamp_s, camera)


@runtime_checkable
class _Hand(Protocol):
    def ee_pose(self) -> object: ...


class RgbdPerception(PerceptionMode):
    """Renders the scene's fixed cameras and fuses their detections; detections come without ids.

    cameras: the fixed cameras to render (default: the scene's, see `scene_cameras`); a
    source that streams one camera (the ROS feed) passes that one.
    """

    default_rate_hz = 5.0
    """The default cameras' renders (480 x 360 and 320 x 240) and the pipeline take about
    0.2 s of CPU a frame."""

    def __init__(self, world: CameraSource, *, config: RgbdConfig | None = None,
                 rate_hz: float | None = None, cameras: list[CameraSpec] | None = None):
        super().__init__(rate_hz)
        self.world = world
        self.pipeline = RgbdPipeline(world.layout, config)
        self.cameras = cameras or ([config.camera] if config and config.camera
                                   else scene_cameras(world.layout))
        self.wrist = wrist_entry(world.layout)
        self.close_look: tuple[Detection, float] | None = None
        """The wrist's last close view and its weight, fused into the next frame's."""
        self.looks: list[Detection] = []
        """Every close look's detection, in order (what the wrist camera refined)."""
        self.last_images: list[CameraImage] = []
        self.last_image: CameraImage | None = None
        self.last_render_ms = 0.0
        self.last_pipeline_ms = 0.0

    def detect(self) -> list[Detection]:
        """Render each fixed camera (zones hidden: a real camera does not see them), detect
        in each frame and fuse the views into one detection per object."""
        images = [self.world.render(cam, hide_zones=True) for cam in self.cameras]
        t0 = time.perf_counter()
        extra, self.close_look = ([self.close_look] if self.close_look is not None
                                  and self.world.time_s - self.close_look[0].timestamp_s
                                  <= CLOSE_LOOK_S else []), None
        out = self.pipeline.run_many(images, self.world.time_s, extra)
        self.last_pipeline_ms = (time.perf_counter() - t0) * 1000
        self.last_images, self.last_image = images, images[0]
        self.last_render_ms = sum(i.render_ms for i in images)
        return out

    def views(self) -> list[CameraImage]:
        """The fixed cameras' frames the last detect() rendered (the tracker's ray test reads
        their depth)."""
        return list(self.last_images)

    def look_closely(self, near: Vec3, radius_m: float = 0.06) -> Detection | None:
        """Render the wrist camera where the hand is now and return the object it sees nearest
        to near (within radius_m): a close view refines the pose of what is about to be
        grasped or was just placed. None without a wrist camera, or when nothing is there."""
        robot = getattr(self.world, "robot", None)
        if self.wrist is None or not isinstance(robot, _Hand):
            return None
        pose = robot.ee_pose()
        cam = wrist_camera(self.wrist, pose.position, pose.orientation)  # type: ignore[attr-defined]
        image = self.world.render(cam, hide_zones=True)
        seen = [(_detection(b, self.world.time_s, cam.name), _view_weight(b))
                for b in self.pipeline._blobs(image)]
        near_xy = near[:2]
        best = min(seen, key=lambda s: math.dist(s[0].position[:2], near_xy), default=None)
        if best is None or math.dist(best[0].position[:2], near_xy) > radius_m:
            return None
        # Closer than the fixed cameras by several times: its view outweighs theirs.
        self.close_look = (best[0], best[1] * CLOSE_LOOK_GAIN)
        self.looks.append(best[0])
        return best[0]
