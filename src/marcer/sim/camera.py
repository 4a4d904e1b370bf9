"""Cameras: where they look from, and what one picture holds (RGB, metric depth, segmentation)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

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
