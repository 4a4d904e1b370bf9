"""Plan preview, as MARCER's AR display drew it: a ghost arm stepping through the planned
trajectory and the end effector's path, shown while a Solution is planned or executing."""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
import viser
import yourdfpy
from viser.extras import ViserUrdf

from marcer import robots
from marcer.manipulation.solution import Solution
from marcer.system import System
from marcer.ui.scene_view import add_base, load_urdf, urdf_path

GHOST_RGBA = (0.35, 0.75, 1.0, 0.35)
PATH_RGB = (255, 120, 0)
PATH_POINTS = 80
"""End-effector path samples drawn per Solution."""
GHOST_SPEED = 2.0
"""The ghost replays the plan this many times faster than the robot will move."""


@dataclass(frozen=True)
class Timeline:
    """A Solution flattened to one timed list of arm configurations (s, rad)."""

    times: np.ndarray
    configs: np.ndarray
    widths: np.ndarray
    """Gripper opening at each sample (m)."""

    @classmethod
    def of(cls, solution: Solution, open_m: float) -> Timeline:
        """Concatenate the segments' waypoints onto one time axis."""
        times: list[float] = []
        configs: list[list[float]] = []
        widths: list[float] = []
        t0, width = 0.0, open_m
        for seg in solution.segments:
            if seg.gripper_width_m is not None:
                width = seg.gripper_width_m
            for t, q in zip(seg.times, seg.positions, strict=False):
                times.append(t0 + t)
                configs.append(list(q))
                widths.append(width)
            t0 += seg.duration_s
        if not configs:
            return cls(np.zeros(1), np.zeros((1, 7)), np.full(1, open_m))
        return cls(np.array(times), np.array(configs), np.array(widths))

    @property
    def duration_s(self) -> float:
        """Length of the whole plan (s)."""
        return float(self.times[-1])

    def at(self, t: float) -> tuple[np.ndarray, float]:
        """The configuration and gripper opening at time t (linear between waypoints)."""
        q = np.array([np.interp(t, self.times, self.configs[:, j])
                      for j in range(self.configs.shape[1])])
        return q, float(np.interp(t, self.times, self.widths))


class PlanPreview:
    """Draws the dispatcher's current Solution: a ghost arm and the end-effector path."""

    def __init__(self, server: viser.ViserServer, system: System):
        self.server, self.system = server, system
        self.model: robots.RobotModel = system.world.robot.model
        self.enabled = True
        add_base(server, "/preview/ghost", self.model)
        self.ghost = ViserUrdf(server, load_urdf(self.model), root_node_name="/preview/ghost",
                               mesh_color_override=GHOST_RGBA)
        self.ghost.show_visual = False
        self._kin = yourdfpy.URDF.load(str(urdf_path(self.model)), load_meshes=False,
                                       build_scene_graph=True)
        self._names = list(self.ghost.get_actuated_joint_names())
        self._solution: Solution | None = None
        self._timeline: Timeline | None = None
        self._path: viser.LineSegmentsHandle | None = None
        self._shown_at = 0.0

    def _cfg(self, q: np.ndarray, width_m: float) -> np.ndarray:
        arm = dict(zip(self.model.arm_joints, q, strict=False))
        fingers = dict(zip(self.model.gripper_joints, self.model.gripper_positions(width_m),
                           strict=True))
        return np.array([arm.get(n, fingers.get(n, 0.0)) for n in self._names])

    def _ee_path(self, tl: Timeline) -> np.ndarray:
        pts = []
        for t in np.linspace(0.0, tl.duration_s, PATH_POINTS):
            q, w = tl.at(float(t))
            self._kin.update_cfg(self._cfg(q, w))
            pts.append(self._kin.get_transform(self.model.ee_link)[:3, 3])
        # yourdfpy answers in the robot's base frame; the scene is drawn in the world's.
        yaw = self.model.base_yaw_rad
        turn = np.array([[np.cos(yaw), -np.sin(yaw), 0.0], [np.sin(yaw), np.cos(yaw), 0.0],
                         [0.0, 0.0, 1.0]])
        return np.array(pts) @ turn.T + np.asarray(self.model.base_xyz)

    def _show(self, solution: Solution) -> None:
        self._solution = solution
        tl = Timeline.of(solution, self.model.gripper_opening_m)
        self._timeline = tl
        pts = self._ee_path(tl)
        segs = np.stack([pts[:-1], pts[1:]], axis=1)
        if self._path is not None:
            self._path.remove()
        self._path = self.server.scene.add_line_segments(
            "/preview/path", points=segs, colors=PATH_RGB, thickness=3.0,
            thickness_units="screen")
        self._shown_at = time.monotonic()
        self.ghost.show_visual = True

    def _hide(self) -> None:
        if self._path is not None:
            self._path.remove()
            self._path = None
        self.ghost.show_visual = False
        self._solution = self._timeline = None

    def sync(self) -> None:
        """Follow the dispatcher: show a new plan, step the ghost, hide when idle."""
        solution = self.system.motion.last_solution
        active = self.enabled and self.system.dispatcher.busy and solution is not None
        if not active:
            if self._solution is not None:
                self._hide()
            return
        assert solution is not None
        if solution is not self._solution:
            self._show(solution)
        tl = self._timeline
        assert tl is not None
        span = max(tl.duration_s, 1e-3)
        t = ((time.monotonic() - self._shown_at) * GHOST_SPEED) % span
        q, w = tl.at(t)
        self.ghost.update_cfg(self._cfg(q, w))
