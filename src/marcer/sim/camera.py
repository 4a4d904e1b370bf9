"""Cameras: where they look from, what one picture holds (RGB, metric depth, segmentation),
and how a PyBullet client renders one cheaply.

TinyRenderer, PyBullet's CPU rasteriser, pays for every triangle and every covered pixel:
measured on the two default cameras with 16 objects (480 x 360 + 320 x 240), 175 ms a
frame pair, of which the floor (70 % of the pixels) took about 75 ms and the Panda's
visual meshes (103,000 triangles) about 50 ms. Sensor frames therefore leave out the
floor, which every pipeline crops away, and the simulated arm wears its collision meshes
as its visual while the gripper keeps its own (103,000 triangles down to 3,200 + 8,300):
each link's convex outline, a little larger than its visual, and its pixels are the
robot's in the segmentation all the same (the self filter).
"""

from __future__ import annotations

import copy
import hashlib
import math
import os
import time
import xml.etree.ElementTree as ET
from collections.abc import Iterable
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np


@dataclass(frozen=True)
class CameraSpec:
    """A pinhole camera by eye, target and field of view (or intrinsics), in the world frame."""

    eye: tuple[float, float, float] = (1.35, 0.0, 0.75)
    target: tuple[float, float, float] = (0.45, 0.0, 0.0)
    up: tuple[float, float, float] = (0.0, 0.0, 1.0)
    fov_deg: float = 55.0
    width: int = 640
    height: int = 480
    near_m: float = 0.05
    far_m: float = 4.0
    name: str = "camera"
    """The scene's name for the camera (a detection says which camera gave it)."""
    intrinsics: tuple[float, float, float, float] | None = None
    """fx, fy, cx, cy in pixels (a calibrated camera's K); None: square pixels from fov_deg,
    principal point at the centre."""
    depth_noise_m: float = 0.0
    """Standard deviation of the sensor's Gaussian depth noise (m)."""
    dropout: float = 0.0
    """Fraction of depth pixels the sensor returns no reading for (0..1)."""

    @classmethod
    def facing(cls, position_xy: tuple[float, float], target_xy: tuple[float, float] = (0.45, 0.0),
               height_m: float = 0.75, **kw: object) -> CameraSpec:
        """A camera at the person's place, at head height, looking at the work surface."""
        px, py = position_xy
        return cls(eye=(px + 0.15 * np.sign(px or 1.0), py, height_m),
                   target=(target_xy[0], target_xy[1], 0.0), **kw)  # type: ignore[arg-type]


def camera_matrices(cam: CameraSpec) -> tuple[np.ndarray, np.ndarray]:
    """The 4 x 4 view (world → camera) and OpenGL projection matrices, row-major."""
    import pybullet as p  # pure math here: no physics client is needed

    view = np.asarray(p.computeViewMatrix(cam.eye, cam.target, cam.up),
                      dtype=np.float64).reshape(4, 4).T
    if cam.intrinsics is None:
        proj = np.asarray(p.computeProjectionMatrixFOV(cam.fov_deg, cam.width / cam.height,
                                                       cam.near_m, cam.far_m),
                          dtype=np.float64).reshape(4, 4).T
        return view, proj
    # The OpenGL matrix of K: image x to the right, image y down (hence the signs on cy).
    fx, fy, cx, cy = cam.intrinsics
    n, f, w, h = cam.near_m, cam.far_m, cam.width, cam.height
    proj = np.array([[2 * fx / w, 0.0, 1.0 - 2 * cx / w, 0.0],
                     [0.0, 2 * fy / h, 2 * cy / h - 1.0, 0.0],
                     [0.0, 0.0, -(f + n) / (f - n), -2 * f * n / (f - n)],
                     [0.0, 0.0, -1.0, 0.0]])
    return view, proj


def fov_of(cam: CameraSpec) -> float:
    """The vertical field of view (deg) the camera really has (from fy where intrinsics are set)."""
    if cam.intrinsics is None:
        return cam.fov_deg
    return math.degrees(2.0 * math.atan(cam.height / (2.0 * cam.intrinsics[1])))


@dataclass
class CameraImage:
    """One rendered frame: colour, depth in metres, and the body id under each pixel."""

    spec: CameraSpec
    rgb: np.ndarray
    """H x W x 3, uint8."""
    depth_m: np.ndarray
    """H x W, float32 distance along the optical axis; far_m where nothing was hit."""
    segmentation: np.ndarray
    """H x W, int32 body id (-1 for background)."""
    view: np.ndarray
    """4 x 4 view matrix (world → camera), row-major."""
    projection: np.ndarray
    """4 x 4 OpenGL projection matrix, row-major."""
    labels: dict[int, str] = field(default_factory=dict)
    """Body id → scene name."""
    render_ms: float = 0.0

    @property
    def camera(self) -> str:
        """The scene's name for the camera that took it."""
        return self.spec.name

    def copy(self) -> CameraImage:
        """A copy whose images the caller may change (a frame kept for reuse)."""
        return replace(self, rgb=self.rgb.copy(), depth_m=self.depth_m.copy(),
                       segmentation=self.segmentation.copy(), labels=dict(self.labels))

    def points_world(self, mask: np.ndarray | None = None) -> np.ndarray:
        """Deproject pixels to world coordinates: H x W x 3, or N x 3 for the pixels in mask."""
        h, w = self.depth_m.shape
        # PyBullet's TinyRenderer samples pixel (col, row) at the corner col / w across and
        # (row + 1) / h down, not at the pixel centre: measured on rendered faces, a +0.5
        # offset biases points by about 1 mm (0.8 mm up on a table, 1.2 mm sideways).
        xs = (np.arange(w, dtype=np.float64) / w * 2.0 - 1.0)
        ys = 1.0 - (np.arange(h, dtype=np.float64) + 1.0) / h * 2.0
        if mask is None:
            rows, cols = np.indices((h, w)).reshape(2, -1)
        else:
            rows, cols = np.nonzero(mask)
        depth = self.depth_m[rows, cols]
        proj, view = self.projection, self.view
        if proj[0, 2] == 0.0 and proj[1, 2] == 0.0 and proj[3, 2] == -1.0:
            # A symmetric pinhole (what computeProjectionMatrixFOV makes): scale the ray
            # by the metric depth in the camera frame, then undo the rigid view transform.
            cam = np.empty((depth.size, 3), dtype=np.float32)
            cam[:, 0] = (xs[cols] / proj[0, 0]).astype(np.float32) * depth
            cam[:, 1] = (ys[rows] / proj[1, 1]).astype(np.float32) * depth
            cam[:, 2] = -depth
            rot, trans = view[:3, :3].astype(np.float32), view[:3, 3].astype(np.float32)
            # (cam - t) @ R spelt out: a 3-wide matmul through BLAS threads is slower.
            out = (cam[:, 0:1] * rot[0] + cam[:, 1:2] * rot[1] + cam[:, 2:3] * rot[2]
                   - trans @ rot)
        else:
            n, f = self.spec.near_m, self.spec.far_m
            z_ndc = (f + n - 2.0 * n * f / np.maximum(depth.astype(np.float64), 1e-6)) / (f - n)
            inv = np.linalg.inv(proj @ view)
            world = (np.outer(xs[cols], inv[:, 0]) + np.outer(ys[rows], inv[:, 1])
                     + np.outer(z_ndc, inv[:, 2]) + inv[:, 3])
            out = (world[:, :3] / world[:, 3:4]).astype(np.float32)
        return out if mask is not None else out.reshape(h, w, 3)


def coarse_visual_urdf(urdf: Path, keep: Iterable[str] = ()) -> Path:
    """The URDF with each link's collision geometry as its visual (written once per content,
    beside it): what the simulator renders, at a ninth of the triangles for the Panda.

    The links in keep and their parents (the fingers and the hand that carries them: what
    the cameras see beside a grasped object, and around the wrist camera) keep their
    visuals, and so does a link without collision geometry; each new visual keeps the
    first old one's material, so the robot's colours (grey and white: no hue) stay.
    """
    root = ET.parse(urdf).getroot()
    wanted: set[str | None] = set(keep)
    kept = set(wanted)
    for joint in root.iter("joint"):
        child, parent = joint.find("child"), joint.find("parent")
        if child is not None and parent is not None and child.get("link") in wanted:
            kept.add(parent.get("link", ""))
    for link in root.iter("link"):
        if link.get("name") in kept:
            continue
        collisions = link.findall("collision")
        visuals = link.findall("visual")
        if not collisions or not visuals:
            continue
        material = visuals[0].find("material")
        for v in visuals:
            link.remove(v)
        for c in collisions:
            visual = copy.deepcopy(c)
            visual.tag = "visual"
            visual.attrib.pop("name", None)
            for m in visual.findall("material"):  # some URDFs name one in collisions too
                visual.remove(m)
            if material is not None:
                visual.append(copy.deepcopy(material))
            link.append(visual)
    text = ET.tostring(root, encoding="unicode")
    digest = hashlib.sha1(text.encode()).hexdigest()[:12]
    out = urdf.with_name(f"{urdf.stem}-coarse-{digest}.urdf")
    if not out.is_file():
        tmp = out.with_suffix(f".{os.getpid()}.tmp")
        tmp.write_text(text)
        tmp.replace(out)  # atomic: parallel runs may write the same file
    return out


def render_frame(client: int, cam: CameraSpec, labels: dict[int, str],
                 hidden: Iterable[int] = ()) -> CameraImage:
    """Render one frame with TinyRenderer, the bodies in hidden left out (made fully
    transparent, which TinyRenderer skips without scanning their pixels, then restored)."""
    import pybullet as p

    view_m, proj_m = camera_matrices(cam)
    restore = [(b, v[1], v[7]) for b in hidden
               for v in p.getVisualShapeData(b, physicsClientId=client)]
    for body, link, rgba in restore:
        p.changeVisualShape(body, link, rgbaColor=[*rgba[:3], 0.0], physicsClientId=client)
    t0 = time.perf_counter()
    try:
        _, _, rgba_px, depth, seg = p.getCameraImage(cam.width, cam.height,
                                                     view_m.T.ravel().tolist(),
                                                     proj_m.T.ravel().tolist(),
                                                     renderer=p.ER_TINY_RENDERER,
                                                     physicsClientId=client)
    finally:
        for body, link, rgba in restore:
            p.changeVisualShape(body, link, rgbaColor=list(rgba), physicsClientId=client)
    ms = (time.perf_counter() - t0) * 1000
    rgb = np.asarray(rgba_px, dtype=np.uint8).reshape(cam.height, cam.width, 4)[..., :3]
    buf = np.asarray(depth, dtype=np.float32).reshape(cam.height, cam.width)
    n, f = cam.near_m, cam.far_m
    depth_m = (f * n / (f - (f - n) * buf)).astype(np.float32)
    segm = np.asarray(seg, dtype=np.int32).reshape(cam.height, cam.width)
    return CameraImage(cam, rgb.copy(), depth_m, segm, view_m, proj_m, dict(labels), ms)
