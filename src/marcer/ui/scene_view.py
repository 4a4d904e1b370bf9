"""The live 3D view: the robot from its URDF, surfaces, objects with labels, zones with gizmos.

Built and synced from the loop's thread (the one that ticks), so reading PyBullet here is
safe; viser's handles only queue messages for the browsers.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pybullet as p
import viser
import yourdfpy
from viser.extras import ViserUrdf

from marcer import robots
from marcer.scene.layout import ZoneBox
from marcer.scene.spec import ROUND_KINDS
from marcer.system import System

ZONE_RGB = (50, 115, 255)
HELD_RGB = (255, 200, 0)
GIZMO_SCALE_M = 0.15
"""Length of a zone gizmo's axis arrows (m)."""
CORNER_GIZMO_SCALE_M = 0.06
"""Length of the arrows of the small gizmo at a zone's +x +y corner that resizes it (m)."""
POSE_EPS = 1e-4
"""Poses that moved less than this (m, or quaternion units) are not re-sent."""
ZoneDragged = Callable[[str, float, float], None]
"""Called (from a viser thread) with a zone's name and its new centre x, y (m)."""
ZoneResized = Callable[[str, float, float], None]
"""Called (from a viser thread) with a zone's name and its new x, y extents (m)."""


def urdf_path(model: robots.RobotModel) -> Path:
    """The robot's URDF as the simulator loads it (meshes at absolute paths, the TCP link)."""
    return robots.resolved_urdf(model)


def base_wxyz(model: robots.RobotModel) -> tuple[float, float, float, float]:
    """The robot base's orientation in the world (w, x, y, z): its yaw about z."""
    half = model.base_yaw_rad / 2
    return (math.cos(half), 0.0, 0.0, math.sin(half))


def add_base(server: viser.ViserServer, node: str, model: robots.RobotModel) -> None:
    """A frame where the robot's base stands, for a URDF drawn under `node`."""
    server.scene.add_frame(node, position=model.base_xyz, wxyz=base_wxyz(model),
                           show_axes=False)


def load_urdf(model: robots.RobotModel) -> yourdfpy.URDF:
    """Load a robot URDF with its meshes (already absolute, so the file names are kept)."""
    return yourdfpy.URDF.load(str(urdf_path(model)), filename_handler=lambda fname: fname)


def _wxyz(xyzw: tuple[float, ...] | list[float]) -> tuple[float, float, float, float]:
    return (xyzw[3], xyzw[0], xyzw[1], xyzw[2])


def _rgb(rgba: tuple[float, ...] | list[float]) -> tuple[int, int, int]:
    return (int(rgba[0] * 255), int(rgba[1] * 255), int(rgba[2] * 255))


class SceneView:
    """The 3D scene in the browser, mirrored from the simulation."""

    def __init__(self, server: viser.ViserServer, system: System,
                 on_zone_drag: ZoneDragged | None = None,
                 on_zone_resize: ZoneResized | None = None):
        self.server, self.system = server, system
        self.on_zone_drag, self.on_zone_resize = on_zone_drag, on_zone_resize
        world = system.world
        server.scene.set_up_direction("+z")
        server.scene.add_grid("/floor", width=3.0, height=3.0, cell_size=0.1,
                              position=(0.4, 0.0, -0.72))
        for name, bodies in world.static.items():
            for i, body in enumerate(bodies):
                self._add_static(f"/surfaces/{_node(name)}_{i}", body)
        bx, by, _ = world.robot.model.base_xyz
        server.scene.add_cylinder("/robot_stand", radius=0.09, height=0.72,
                                  color=(90, 90, 100), position=(bx, by, -0.36))
        add_base(server, "/robot", world.robot.model)
        self.robot_urdf = load_urdf(world.robot.model)
        self.robot = ViserUrdf(server, self.robot_urdf, root_node_name="/robot")
        by_name = {p.getJointInfo(world.robot.body, j, physicsClientId=world.client)[1].decode(): j
                   for j in range(p.getNumJoints(world.robot.body, physicsClientId=world.client))}
        self._joints = [by_name[n] for n in self.robot.get_actuated_joint_names()]
        self._objects: dict[str, viser.SceneNodeHandle] = {}
        self._labels: dict[str, viser.LabelHandle] = {}
        self._sent: dict[str, tuple[float, ...]] = {}
        for obj in system.spec.objects:
            self._add_object(obj.name, obj.kind, _rgb(obj.rgb))
        self._zones: dict[str, tuple[viser.BoxHandle, viser.LabelHandle,
                                     viser.TransformControlsHandle,
                                     viser.TransformControlsHandle]] = {}
        self._zone_state: dict[str, ZoneBox] = {}
        self._held: str | None = None
        self.sync()

    def _add_static(self, node: str, body: int) -> None:
        client = self.system.world.client
        shapes = p.getVisualShapeData(body, physicsClientId=client)
        pos, orn = p.getBasePositionAndOrientation(body, physicsClientId=client)
        for shape in shapes:
            if shape[2] != p.GEOM_BOX:
                continue
            self.server.scene.add_box(node, color=_rgb(shape[7]), dimensions=tuple(shape[3]),
                                      position=tuple(pos), wxyz=_wxyz(orn))

    def _add_object(self, name: str, kind: str, rgb: tuple[int, int, int]) -> None:
        dims = self.system.layout.placements[name].dims
        node = f"/objects/{_node(name)}"
        if kind in ROUND_KINDS:
            handle: viser.SceneNodeHandle = self.server.scene.add_cylinder(
                node, radius=dims[0] / 2, height=dims[2], color=rgb)
        else:
            handle = self.server.scene.add_box(node, color=rgb, dimensions=dims)
        self._objects[name] = handle
        self._labels[name] = self.server.scene.add_label(
            f"{node}/label", name, position=(0.0, 0.0, dims[2] / 2 + 0.03))

    # -- zones ----------------------------------------------------------------------------
    def _draw_zone(self, zone: ZoneBox) -> None:
        self._remove_zone_nodes(zone.name)
        node = f"/zones/{_node(zone.name)}"
        z_mid = zone.bottom + zone.size[2] / 2
        box = self.server.scene.add_box(f"{node}/box", color=ZONE_RGB, dimensions=zone.size,
                                        opacity=0.25, position=(*zone.center, z_mid),
                                        cast_shadow=False, receive_shadow=False)
        label = self.server.scene.add_label(f"{node}/label", zone.name,
                                            position=(*zone.center, zone.bottom + zone.size[2]))
        gizmo = self.server.scene.add_transform_controls(
            f"{node}/gizmo", scale=GIZMO_SCALE_M, disable_rotations=True,
            active_axes=(True, True, False), position=(*zone.center, zone.bottom + 0.005))
        name = zone.name

        @gizmo.on_update
        def _(event: viser.TransformControlsEvent) -> None:
            if self.on_zone_drag is not None:
                x, y = float(event.target.position[0]), float(event.target.position[1])
                self.on_zone_drag(name, x, y)

        (cx, cy), (sx, sy) = zone.center, zone.size[:2]
        corner = self.server.scene.add_transform_controls(
            f"{node}/corner", scale=CORNER_GIZMO_SCALE_M, disable_rotations=True,
            active_axes=(True, True, False),
            position=(cx + sx / 2, cy + sy / 2, zone.bottom + 0.005))

        @corner.on_update
        def _(event: viser.TransformControlsEvent) -> None:
            # Only on release: a resize redraws the zone, which would drop a gizmo mid-drag.
            if event.phase == "end" and self.on_zone_resize is not None:
                x, y = float(event.target.position[0]), float(event.target.position[1])
                self.on_zone_resize(name, 2 * abs(x - cx), 2 * abs(y - cy))

        self._zones[zone.name] = (box, label, gizmo, corner)
        self._zone_state[zone.name] = zone

    def _remove_zone_nodes(self, name: str) -> None:
        for handle in self._zones.pop(name, ()):
            handle.remove()
        self._zone_state.pop(name, None)

    def _sync_zones(self) -> None:
        zones = self.system.graph.zones
        for name in list(self._zone_state):
            if name not in zones:
                self._remove_zone_nodes(name)
        for name, zone in zones.items():
            if self._zone_state.get(name) != zone:
                self._draw_zone(zone)

    # -- every sync -------------------------------------------------------------------------
    def sync(self) -> None:
        """Push the robot's joints, the objects' poses, zones and the held object."""
        world = self.system.world
        states = p.getJointStates(world.robot.body, self._joints, physicsClientId=world.client)
        q = tuple(s[0] for s in states)
        if self._changed("/robot", q):
            self.robot.update_cfg(np.array(q))
        for name, handle in self._objects.items():
            pose = world.object_pose(name)
            if self._changed(name, (*pose.position, *pose.orientation)):
                handle.position = pose.position
                handle.wxyz = _wxyz(pose.orientation)
        self._sync_zones()
        held = self.system.graph.held()
        if held != self._held:
            if self._held in self._labels:
                self._labels[self._held].text = self._held or ""
            if held in self._labels:
                self._labels[held].text = f"{held} (held)"
            self._held = held

    def _changed(self, key: str, value: tuple[float, ...]) -> bool:
        old = self._sent.get(key)
        if old is not None and max(abs(a - b) for a, b in zip(old, value, strict=True)) < POSE_EPS:
            return False
        self._sent[key] = value
        return True

    def set_robot_visible(self, visible: bool) -> None:
        """Show or hide the robot (the browser test compares both)."""
        self.robot.show_visual = visible


def camera_presets(system: System) -> dict[str, tuple[tuple[float, float, float],
                                                       tuple[float, float, float]]]:
    """Named camera poses (position, look-at), world frame, m."""
    user = system.spec.user.position
    table = (0.45, 0.0, 0.0)
    ux, uy = float(user[0]), float(user[1])
    yaw = math.atan2(uy - table[1], ux - table[0])
    person = (table[0] + 1.1 * math.cos(yaw), table[1] + 1.1 * math.sin(yaw), 0.75)
    return {"person view": (person, table), "robot view": ((-0.45, 0.0, 0.85), (0.55, 0.0, 0.0)),
            "top view": ((0.45, 0.001, 1.8), table)}


def _node(name: str) -> str:
    return "_".join(name.split())
