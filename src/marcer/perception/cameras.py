"""Where the RGB-D cameras are: the scene's fixed ones (by place, or eye and target) and the
wrist camera at the TCP, as `sim.camera.CameraSpec`s; and where their frames come from."""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Protocol

import numpy as np

from marcer.scene.detection import Vec3
from marcer.scene.layout import Layout
from marcer.scene.spec import CameraSpecEntry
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
