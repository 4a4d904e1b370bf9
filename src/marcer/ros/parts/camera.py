"""The RGB-D camera over ROS: the sim's frames as sensor_msgs, and back into CameraImages.

Topics follow the RealSense / REP 118 layout: rgb8 colour, 32FC1 depth in metres, one
CameraInfo; both images of a frame carry the same stamp, which is how they are paired.
"""

from __future__ import annotations

import math
import threading
from typing import Any

import numpy as np

from marcer.perception.rgbd import scene_cameras
from marcer.ros.env import sensor_msgs, std_msgs
from marcer.scene.layout import Layout
from marcer.sim.camera import CameraImage, CameraSpec, camera_matrices

COLOR = "/camera/color/image_raw"
DEPTH = "/camera/depth/image_raw"
INFO = "/camera/color/camera_info"
FRAME = "marcer_camera"
CAMERA_HZ = 5.0
"""Frames per second while anyone subscribes (a render takes ~0.1 s on this CPU)."""


def scene_camera(layout: Layout) -> CameraSpec:
    """The camera the sim renders and the rgbd pipeline expects: the scene's first fixed one
    (the person's, in the default set-up); one camera is streamed."""
    return scene_cameras(layout)[0]


def camera_info(cam: CameraSpec, header: Any) -> Any:
    """Pinhole intrinsics of a camera (its K, else from the vertical field of view)."""
    f = (cam.height / 2) / math.tan(math.radians(cam.fov_deg) / 2)
    fx, fy, cx, cy = cam.intrinsics or (f, f, cam.width / 2, cam.height / 2)
    return sensor_msgs.CameraInfo(
        header=header, width=cam.width, height=cam.height, distortion_model="plumb_bob",
        D=[0.0] * 5, K=[fx, 0, cx, 0, fy, cy, 0, 0, 1], R=[1, 0, 0, 0, 1, 0, 0, 0, 1],
        P=[fx, 0, cx, 0, 0, fy, cy, 0, 0, 0, 1, 0])


def image_messages(image: CameraImage, stamp: Any) -> tuple[Any, Any, Any]:
    """Colour, depth and camera info of one frame, with one header."""
    header = std_msgs.Header(stamp=stamp, frame_id=FRAME)
    h, w = image.depth_m.shape
    rgb = sensor_msgs.Image(header=header, height=h, width=w, encoding="rgb8", is_bigendian=0,
                            step=w * 3, data=np.ascontiguousarray(image.rgb).tobytes())
    depth = sensor_msgs.Image(header=header, height=h, width=w, encoding="32FC1",
                              is_bigendian=0, step=w * 4,
                              data=image.depth_m.astype("<f4").tobytes())
    return rgb, depth, camera_info(image.spec, header)


def _array(msg: Any, encoding: str, dtype: str, channels: int) -> np.ndarray:
    if msg.encoding != encoding:
        raise ValueError(f"expected {encoding} on the camera topic, got {msg.encoding!r}")
    shape = (msg.height, msg.width, channels) if channels > 1 else (msg.height, msg.width)
    return np.frombuffer(msg.data, dtype=dtype).reshape(shape)


class CameraFeed:
    """The newest colour + depth pair as a CameraSource for the rgbd perception mode."""

    def __init__(self, layout: Layout):
        self._layout = layout
        self.camera = scene_camera(layout)
        self.view, self.projection = camera_matrices(self.camera)
        self.time_s = 0.0
        """Set by the owner to the sim time of the newest frame."""
        self._lock = threading.Lock()
        self._rgb: dict[Any, Any] = {}
        self._depth: dict[Any, Any] = {}
        self.frame: CameraImage | None = None
        self.frames = 0

    @property
    def layout(self) -> Layout:
        """The scene's static geometry."""
        return self._layout

    def take(self, msg: Any, depth: bool) -> None:
        """Keep one image; when its partner of the same stamp is there, make the frame."""
        with self._lock:
            mine, other = (self._depth, self._rgb) if depth else (self._rgb, self._depth)
            stamp = msg.header.stamp
            mine.clear()
            mine[stamp] = msg
            if stamp in other:
                rgb, dep = (other[stamp], msg) if depth else (msg, other[stamp])
                if (rgb.width, rgb.height) != (self.camera.width, self.camera.height):
                    raise ValueError(f"camera frames are {rgb.width}x{rgb.height}, expected "
                                     f"{self.camera.width}x{self.camera.height}")
                self.frame = CameraImage(self.camera, _array(rgb, "rgb8", "uint8", 3).copy(),
                                         _array(dep, "32FC1", "<f4", 1).copy(),
                                         np.full((rgb.height, rgb.width), -1, np.int32),
                                         self.view, self.projection)
                self.frames += 1

    def render(self, camera: CameraSpec | None = None, *,
               hide_zones: bool = False) -> CameraImage:
        """The newest frame (the sim renders without zones, as a real camera sees)."""
        if camera is not None and camera != self.camera:
            raise ValueError(f"the sim streams the scene's camera {self.camera.name!r}; no other")
        if self.frame is None:
            raise RuntimeError(f"no camera frame received yet on {COLOR} and {DEPTH}")
        return self.frame
