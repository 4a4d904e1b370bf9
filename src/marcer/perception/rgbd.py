"""The RGB-D pipeline (the Baxter stacker's): render, deproject, crop, remove planes, cluster, fit.

Per fixed camera of the scene: render RGB + depth → deproject to world points → crop the
work volume (pass-through) → RANSAC-remove each support plane and the shelves' panels →
split what stands above them: saturated points by colour (per-colour voxel connected
components), the rest (white, grey, black, glass-like; the robot's own pixels filtered
out) by depth alone → per object: top face, yaw (minimum-area rectangle), size (height
above its support, which may be another object), colour, kind. The cameras' detections
are then fused into one list: the same object seen twice is one detection, from the
better view (`perception.fusion`). The wrist camera is rendered only on request
(`look_closely`). Where the cameras are: `perception.cameras`; what a cluster is (its
measures, colour, kind): `perception.classify`; the point-cloud pieces: `perception.segment`.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, replace
from typing import Protocol, runtime_checkable

import cv2
import numpy as np

from marcer.perception.base import PerceptionMode
from marcer.perception.cameras import (
    CameraSource,
    head_camera,
    scene_cameras,
    wrist_camera,
    wrist_entry,
)
from marcer.perception.classify import (
    ROUND_FILL,
    Blob,
    blob_detection,
    covered_footprint,
    pale_color,
    rect_contains,
    view_weight,
)
from marcer.perception.fusion import CLOSE_LOOK_GAIN, CLOSE_LOOK_S, fuse
from marcer.perception.segment import (
    SATURATED_COLORS,
    Plane,
    Rect,
    color_classes,
    fit_plane,
    hull_fill,
    oriented_rect,
    outline_rect,
    sorted_quantile,
    voxel_components,
)
from marcer.perception.visibility import ROBOT_LABEL
from marcer.scene.detection import Detection, Vec3
from marcer.scene.layout import (
    BOARD_THICKNESS_M,
    SHELF_PANEL_M,
    TABLE_THICKNESS_M,
    Layout,
    Region,
)
from marcer.sim.camera import CameraImage, CameraSpec, fov_of

__all__ = ["CameraSource", "RgbdConfig", "RgbdPerception", "RgbdPipeline", "head_camera",
           "scene_cameras"]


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
        robot = [b for b, n in image.labels.items() if n == ROBOT_LABEL]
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
              sigma: float) -> Blob:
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
        return Blob(color, rect, top_z, sorted_quantile(z_sorted, 0.01), top_visible, is_round,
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

    def _support(self, blob: Blob, blobs: list[Blob]) -> tuple[float, Blob | None]:
        """Height of what the blob rests on (and the blob under it): an object, else a surface."""
        cx, cy = blob.rect.center
        under: Blob | None = None
        for other in blobs:
            if other is blob or other.top_z >= blob.top_z - 0.01:
                continue
            if abs(other.top_z - blob.min_z) > 0.02:
                continue
            # Either footprint may be the poor one (a sliver of a mostly hidden object).
            ox, oy = other.rect.center
            if not (rect_contains(other.rect, cx, cy) or rect_contains(blob.rect, ox, oy)):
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
        return [blob_detection(b, timestamp_s, image.spec.name) for b in self._blobs(image)]

    def _blobs(self, image: CameraImage) -> list[Blob]:
        cfg = self.config
        sigma = self._sigma(image)
        pts, hsv, rgb, own = self._cloud(image)
        above = self._remove_planes(pts, sigma)
        saturated = hsv[:, 1] >= cfg.saturation_min
        colored = above & saturated & (hsv[:, 2] >= cfg.value_min)
        # What stands above a surface and has no colour to go by (white, grey, black,
        # glass-like): depth finds it. Only where the robot's own pixels are known (a URDF
        # self filter; the sim's frames), else the grey arm would be taken for objects.
        self_filter = ROBOT_LABEL in image.labels.values()
        pale = above & ~saturated & ~own if self_filter else np.zeros_like(above)
        eye = np.asarray(image.spec.eye, dtype=np.float64)
        pixel_rad = 2.0 * math.tan(math.radians(fov_of(image.spec)) / 2) / image.spec.height
        voxel = self._voxel(image, pixel_rad)
        blobs: list[Blob] = []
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
        below: dict[int, Blob] = {}
        for blob in sorted(blobs, key=lambda b: b.min_z):
            blob.support_z, under = self._support(blob, blobs)
            if under is not None:
                below[id(under)] = under
        for blob in below.values():
            blob.rect = covered_footprint(blob, eye)
        return blobs

    def run_many(self, images: list[CameraImage], timestamp_s: float = 0.0,
                 extra: list[tuple[Detection, float]] | None = None) -> list[Detection]:
        """Detect in each camera's frame and fuse: one detection per object, the best view's
        (extra: other views with their weights, e.g. the wrist's close look)."""
        seen = [(blob_detection(b, timestamp_s, img.spec.name), view_weight(b))
                for img in images for b in self._blobs(img)]
        # A close look adds to what the frames show; alone it is no new object.
        out = fuse([*seen, *(extra or [])], self.config.merge_m,
                   {img.spec.name for img in images}, frozenset(d.camera for d, _ in extra or []))
        return [replace(d, timestamp_s=timestamp_s) for d in out]


def _in_footprint(pts: np.ndarray, region: Region, margin: float) -> np.ndarray:
    """Points over a region's footprint grown by margin (shrunk when negative)."""
    x0, x1, y0, y1 = region.bounds
    return ((pts[:, 0] >= x0 - margin) & (pts[:, 0] <= x1 + margin)
            & (pts[:, 1] >= y0 - margin) & (pts[:, 1] <= y1 + margin))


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
    65 ms of CPU a tick with 16 objects (`marcer bench perception`: tick_cpu_ms_median)."""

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
        seen = [(blob_detection(b, self.world.time_s, cam.name), view_weight(b))
                for b in self.pipeline._blobs(image)]
        near_xy = near[:2]
        best = min(seen, key=lambda s: math.dist(s[0].position[:2], near_xy), default=None)
        if best is None or math.dist(best[0].position[:2], near_xy) > radius_m:
            return None
        # Closer than the fixed cameras by several times: its view outweighs theirs.
        self.close_look = (best[0], best[1] * CLOSE_LOOK_GAIN)
        self.looks.append(best[0])
        return best[0]
