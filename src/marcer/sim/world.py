"""The PyBullet world built from a scene spec: static surfaces, dynamic objects, the robot.

Headless (DIRECT). The world is the physical truth; the rest of the system reads it
only through perception, except tests and scenario expectations.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
import pybullet as p
import pybullet_data

from marcer import robots
from marcer.scene.bodies import static_boxes
from marcer.scene.layout import Layout, ZoneBox
from marcer.scene.spec import ROUND_KINDS, ObjectSpec, SceneSpec
from marcer.scene.state import GripperState, ObjectState, WorldState
from marcer.sim.camera import CameraImage, CameraSpec, coarse_visual_urdf, render_frame

TIME_STEP_S = 1.0 / 240.0
FLOOR_Z_M = -0.72
ZONE_RGBA = (0.2, 0.45, 1.0, 1.0)
ZONE_EDGE_M = 0.004
STILL_TOL = 1e-4
"""How far (m, rad, quaternion units) anything may have moved for a kept frame to be reused:
1/30 of a pixel at the cameras' distance; resting bodies creep by about 1e-5 a second."""

DEFAULT_MASS_KG = {"block": 0.1, "box": 0.2, "cylinder": 0.15, "cup": 0.12, "bottle": 0.2,
                   "sponge": 0.02}
DEFAULT_FRICTION = 0.8
OBJECT_SPINNING_FRICTION = 0.002
FINGER_SPINNING_FRICTION = 1.0
"""Bullet multiplies two bodies' coefficients: a finger pad on an object then resists
turning about the pad's normal with 0.002 m of torsional friction, a centimetre-wide pad's.
At 0.02 it was 4e-5 m, none: a bottle pivoted 22 degrees in the fingers in a pour, the
pringles can turned on its carry until a finger hooked it, the mustard slipped round."""
MIMIC_FORCE = 100.0
"""Motor force (N or N m) that holds a mimic joint to the joint it follows."""


@dataclass(frozen=True)
class Pose:
    """A rigid pose in the world frame: position (m) and quaternion x, y, z, w."""

    position: tuple[float, float, float]
    orientation: tuple[float, float, float, float]

    @property
    def yaw_deg(self) -> float:
        """Rotation about z, in degrees."""
        return math.degrees(p.getEulerFromQuaternion(self.orientation)[2])


class Robot:
    """The arm in the world: joint indices, state, and low-level commands."""

    def __init__(self, client: int, model: robots.RobotModel):
        self.client, self.model = client, model
        base_orn = p.getQuaternionFromEuler([0, 0, model.base_yaw_rad])
        # The arm's collision meshes as its visual, the gripper's own: a ninth of the
        # triangles, which TinyRenderer's frames pay for (see sim.camera).
        urdf = coarse_visual_urdf(robots.resolved_urdf(model), keep=model.finger_links)
        self.body = p.loadURDF(str(urdf), list(model.base_xyz), base_orn,
                               useFixedBase=True, flags=p.URDF_USE_INERTIA_FROM_FILE,
                               physicsClientId=client)
        by_name = {}
        self.link_index: dict[str, int] = {}
        for j in range(p.getNumJoints(self.body, physicsClientId=client)):
            info = p.getJointInfo(self.body, j, physicsClientId=client)
            by_name[info[1].decode()] = j
            self.link_index[info[12].decode()] = j
        self.link_index[p.getBodyInfo(self.body, physicsClientId=client)[0].decode()] = -1
        self.arm = [by_name[n] for n in model.arm_joints]
        self.fingers = [by_name[n] for n in model.gripper_joints]
        """Gripper joints, mimic joints included."""
        self.finger_links = [self.link_index[n] for n in model.finger_links]
        """The two links whose contacts tell what the hand holds."""
        self.ee = self.link_index[model.ee_link]
        for f in self.finger_links:
            p.changeDynamics(self.body, f, lateralFriction=1.0,
                             spinningFriction=FINGER_SPINNING_FRICTION, frictionAnchor=True,
                             physicsClientId=client)
        first, span0 = self.fingers[0], model.gripper_open[0] - model.gripper_closed[0]
        self._follow = [(f, c, (o - c) / span0) for f, o, c in
                        zip(self.fingers[1:], model.gripper_open[1:], model.gripper_closed[1:],
                            strict=True)]
        """Per other gripper joint: its index, closed position and ratio to the first's travel."""
        if model.gripper_mimic:
            # PyBullet ignores <mimic>, and a gear constraint gives way under a grasp's
            # contact forces: each step the followers are driven, stiffly, to where the
            # first joint is (see follow()); only the first joint's motor limits the grip.
            self.driven = [first]
        else:
            self.driven = list(self.fingers)
            for f, _, ratio in self._follow:
                # Keep a parallel gripper's fingers symmetric, as its mechanism does.
                gear = p.createConstraint(self.body, first, self.body, f, p.JOINT_GEAR,
                                          [1, 0, 0], [0, 0, 0], [0, 0, 0],
                                          physicsClientId=client)
                p.changeConstraint(gear, gearRatio=-ratio, erp=0.1, maxForce=50,
                                   physicsClientId=client)
        # The opening is measured between the finger links, not read off a joint: a linkage
        # gripper's drive joint keeps turning after its pads stop on an object.
        self._finger_gap_closed = self._gap_at(model.gripper_closed)
        self._finger_gap_open = self._gap_at(model.gripper_open)
        self.reset(model.home, model.gripper_opening_m)

    def follow(self) -> None:
        """Drive mimic joints to where the first gripper joint is (call before each step)."""
        if not self.model.gripper_mimic:
            return
        first = self.fingers[0]
        q0 = p.getJointState(self.body, first, physicsClientId=self.client)[0]
        c0 = self.model.gripper_closed[0]
        p.setJointMotorControlArray(
            self.body, [f for f, _, _ in self._follow], p.POSITION_CONTROL,
            targetPositions=[c + (q0 - c0) * r for _, c, r in self._follow],
            forces=[MIMIC_FORCE] * len(self._follow),
            positionGains=[1.0] * len(self._follow), physicsClientId=self.client)

    def _finger_gap(self) -> float:
        """Distance between the two finger links along the hand's closing axis (m)."""
        a, b = (p.getLinkState(self.body, f, computeForwardKinematics=True,
                               physicsClientId=self.client) for f in self.finger_links)
        ee = p.getLinkState(self.body, self.ee, computeForwardKinematics=True,
                            physicsClientId=self.client)
        closing = np.asarray(p.getMatrixFromQuaternion(ee[5])).reshape(3, 3)[:, 1]
        return abs(float(np.dot(np.subtract(a[4], b[4]), closing)))

    def _gap_at(self, positions: tuple[float, ...]) -> float:
        for f, v in zip(self.fingers, positions, strict=True):
            p.resetJointState(self.body, f, v, physicsClientId=self.client)
        return self._finger_gap()

    def reset(self, q: tuple[float, ...] | list[float], width_m: float | None = None) -> None:
        """Teleport the arm (and fingers) to a configuration and hold it there."""
        for j, v in zip(self.arm, q, strict=True):
            p.resetJointState(self.body, j, v, physicsClientId=self.client)
        self.command_arm(list(q))
        if width_m is not None:
            for f, v in zip(self.fingers, self.model.gripper_positions(width_m), strict=True):
                p.resetJointState(self.body, f, v, physicsClientId=self.client)
            self.command_gripper(width_m)

    def joint_positions(self) -> list[float]:
        """Current arm joint angles (rad)."""
        return [s[0] for s in p.getJointStates(self.body, self.arm, physicsClientId=self.client)]

    def joint_velocities(self) -> list[float]:
        """Current arm joint velocities (rad/s)."""
        return [s[1] for s in p.getJointStates(self.body, self.arm, physicsClientId=self.client)]

    def command_arm(self, q: list[float], velocities: list[float] | None = None) -> None:
        """Position-control the arm toward q (held until the next command)."""
        kw = {"targetVelocities": velocities} if velocities is not None else {}
        p.setJointMotorControlArray(self.body, self.arm, p.POSITION_CONTROL, targetPositions=q,
                                    forces=list(self.model.effort_limits),
                                    physicsClientId=self.client, **kw)

    def command_gripper(self, width_m: float, force_n: float | None = None) -> None:
        """Drive the fingers toward an opening with bounded force (grasps hold by friction)."""
        force = self.model.finger_force_n if force_n is None else force_n
        targets = self.model.gripper_positions(width_m)[:len(self.driven)]
        p.setJointMotorControlArray(self.body, self.driven, p.POSITION_CONTROL,
                                    targetPositions=targets, forces=[force] * len(self.driven),
                                    physicsClientId=self.client)

    def gripper_width(self) -> float:
        """Current distance between the fingers (m)."""
        gap = self._finger_gap()
        span = self._finger_gap_open - self._finger_gap_closed
        return (gap - self._finger_gap_closed) / span * self.model.gripper_opening_m

    def ee_pose(self) -> Pose:
        """The grasp point's pose in the world frame."""
        s = p.getLinkState(self.body, self.ee, computeForwardKinematics=True,
                           physicsClientId=self.client)
        return Pose(tuple(s[4]), tuple(s[5]))


class World:
    """A PyBullet world for one scene: build, step, read true poses, teleport, render."""

    def __init__(self, spec: SceneSpec, *, layout: Layout | None = None,
                 settle_s: float = 1.5, show_zones: bool = True,
                 reuse_still_frames: bool = False):
        self.spec = spec
        self.reuse_still_frames = reuse_still_frames
        """Render a camera again only once something in the world moved (TinyRenderer would
        draw the same frame): for systems that watch a still table for minutes. Off for
        benchmarks, which time the render itself."""
        self._frames: dict[tuple[CameraSpec, bool], tuple[np.ndarray, CameraImage]] = {}
        self._drawn = 0
        """Bumped when zones' bars are removed (and so before any are drawn): part of a
        frame's key."""
        self.layout = layout or Layout(spec)
        self.client = p.connect(p.DIRECT)
        p.setAdditionalSearchPath(pybullet_data.getDataPath(), physicsClientId=self.client)
        p.setGravity(0, 0, -9.81, physicsClientId=self.client)
        p.setPhysicsEngineParameter(fixedTimeStep=TIME_STEP_S, numSolverIterations=50,
                                    physicsClientId=self.client)
        self.steps = 0
        self.labels: dict[int, str] = {}
        self.objects: dict[str, int] = {}
        self.static: dict[str, list[int]] = {}
        self.zone_bodies: dict[str, list[int]] = {}
        self.zones: dict[str, ZoneBox] = dict(self.layout.zones)
        self.show_zones = show_zones
        self._build_static()
        self.robot = Robot(self.client, robots.get(spec.robot))
        self.labels[self.robot.body] = "robot"
        for obj in spec.objects:
            self._add_object(obj)
        for zone in self.zones.values():
            self._draw_zone(zone)
        if settle_s > 0:
            self.settle(settle_s)

    # -- building -------------------------------------------------------------------------
    def _box(self, name: str, center: tuple[float, float, float],
             size: tuple[float, float, float], rgba: tuple[float, ...], collide: bool = True,
             mass: float = 0.0, yaw_deg: float = 0.0) -> int:
        half = [s / 2 for s in size]
        col = (p.createCollisionShape(p.GEOM_BOX, halfExtents=half, physicsClientId=self.client)
               if collide else -1)
        vis = p.createVisualShape(p.GEOM_BOX, halfExtents=half, rgbaColor=list(rgba),
                                  physicsClientId=self.client)
        orn = p.getQuaternionFromEuler([0, 0, math.radians(yaw_deg)])
        body = p.createMultiBody(mass, col, vis, list(center), orn, physicsClientId=self.client)
        self.labels[body] = name
        return body

    def _static(self, name: str, center: tuple[float, float, float],
                size: tuple[float, float, float], rgba: tuple[float, ...],
                collide: bool = True) -> None:
        body = self._box(name, center, size, rgba, collide)
        if collide:
            p.changeDynamics(body, -1, lateralFriction=DEFAULT_FRICTION,
                             physicsClientId=self.client)
        self.static.setdefault(name, []).append(body)

    def _build_static(self) -> None:
        self.floor = p.loadURDF("plane.urdf", [0, 0, FLOOR_Z_M], physicsClientId=self.client)
        self.labels[self.floor] = "floor"
        for box in static_boxes(self.layout):
            self._static(box.name, box.center, box.size, box.rgba, collide=box.collide)

    def _add_object(self, obj: ObjectSpec) -> None:
        placement = self.layout.placements[obj.name]
        rgba = [*obj.rgb, 1.0]
        dx, dy, dz = placement.dims
        if obj.kind in ROUND_KINDS:
            col = p.createCollisionShape(p.GEOM_CYLINDER, radius=dx / 2, height=dz,
                                         physicsClientId=self.client)
            vis = p.createVisualShape(p.GEOM_CYLINDER, radius=dx / 2, length=dz, rgbaColor=rgba,
                                      physicsClientId=self.client)
        else:
            half = [dx / 2, dy / 2, dz / 2]
            col = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, physicsClientId=self.client)
            vis = p.createVisualShape(p.GEOM_BOX, halfExtents=half, rgbaColor=rgba,
                                      physicsClientId=self.client)
        mass = obj.mass or DEFAULT_MASS_KG[obj.kind]
        orn = p.getQuaternionFromEuler([0, 0, math.radians(placement.yaw_deg)])
        # A hair above its support so that nothing starts in contact.
        pos = list(placement.position)
        pos[2] += 0.0005
        body = p.createMultiBody(mass, col, vis, pos, orn, physicsClientId=self.client)
        # Bodies at rest may sleep (skipped by the solver) until something touches them.
        p.changeDynamics(body, -1, lateralFriction=obj.friction or DEFAULT_FRICTION,
                         spinningFriction=OBJECT_SPINNING_FRICTION, rollingFriction=0.0002,
                         restitution=0.0,
                         activationState=p.ACTIVATION_STATE_ENABLE_SLEEPING,
                         physicsClientId=self.client)
        self.objects[obj.name] = body
        self.labels[body] = obj.name

    def _draw_zone(self, zone: ZoneBox) -> None:
        """A zone as a wireframe of thin visual-only bars: seen, never touched."""
        if not self.show_zones:
            return
        cx, cy = zone.center
        sx, sy, sz = zone.size
        z0, e = zone.bottom, ZONE_EDGE_M
        bars = []
        for dy in (-sy / 2, sy / 2):
            for dz in (0.0, sz):
                bars.append(((cx, cy + dy, z0 + dz), (sx, e, e)))
        for dx in (-sx / 2, sx / 2):
            for dz in (0.0, sz):
                bars.append(((cx + dx, cy, z0 + dz), (e, sy, e)))
            for dy in (-sy / 2, sy / 2):
                bars.append(((cx + dx, cy + dy, z0 + sz / 2), (e, e, sz)))
        self.zone_bodies[zone.name] = [
            self._box(zone.name, c, s, ZONE_RGBA, collide=False) for c, s in bars]

    # -- zones at run time ---------------------------------------------------------------
    def set_zone(self, zone: ZoneBox) -> None:
        """Add or replace a zone's box (the person created, dragged or resized it)."""
        self.remove_zone(zone.name)
        self.zones[zone.name] = zone
        self._draw_zone(zone)

    def remove_zone(self, name: str) -> None:
        """Remove a zone's box, if it exists."""
        self.zones.pop(name, None)
        self._drawn += 1
        for body in self.zone_bodies.pop(name, []):
            p.removeBody(body, physicsClientId=self.client)
            self.labels.pop(body, None)

    # -- stepping ------------------------------------------------------------------------
    @property
    def time_s(self) -> float:
        """Simulated seconds since the world was built."""
        return self.steps * TIME_STEP_S

    def step(self, n: int = 1) -> None:
        """Advance physics by n fixed steps of 1/240 s."""
        for _ in range(n):
            self.robot.follow()
            p.stepSimulation(physicsClientId=self.client)
        self.steps += n

    def max_object_speed(self) -> float:
        """The fastest object's linear speed (m/s)."""
        speeds = [np.linalg.norm(p.getBaseVelocity(b, physicsClientId=self.client)[0])
                  for b in self.objects.values()]
        return float(max(speeds, default=0.0))

    def settle(self, max_s: float = 2.0, speed_m_s: float = 0.002, min_s: float = 0.1) -> float:
        """Step until every object is at rest (or max_s passes); return the seconds stepped."""
        start = self.steps
        while self.time_s - start * TIME_STEP_S < max_s:
            self.step(12)
            if (self.steps - start) * TIME_STEP_S >= min_s and self.max_object_speed() < speed_m_s:
                break
        return (self.steps - start) * TIME_STEP_S

    # -- truth ----------------------------------------------------------------------------
    def object_pose(self, name: str) -> Pose:
        """An object's true pose."""
        pos, orn = p.getBasePositionAndOrientation(self._body(name), physicsClientId=self.client)
        return Pose(tuple(pos), tuple(orn))

    def _body(self, name: str) -> int:
        try:
            return self.objects[name]
        except KeyError:
            raise KeyError(f"no object named {name!r} in the world") from None

    def object_state(self, name: str) -> ObjectState:
        """One object's true pose, extents and speeds."""
        body = self._body(name)
        pos, orn = p.getBasePositionAndOrientation(body, physicsClientId=self.client)
        lin, ang = p.getBaseVelocity(body, physicsClientId=self.client)
        placement = self.layout.placements[name]
        return ObjectState(name, self.layout.objects[name].kind, tuple(pos),
                           tuple(orn), placement.dims,
                           float(np.linalg.norm(lin)), float(np.linalg.norm(ang)))

    def touching(self, link: int) -> frozenset[str]:
        """Names of the objects in contact with one robot link."""
        out = set()
        for c in p.getContactPoints(bodyA=self.robot.body, linkIndexA=link,
                                    physicsClientId=self.client):
            name = self.labels.get(c[2])
            if name in self.objects:
                out.add(name)
        return frozenset(out)

    def state(self) -> WorldState:
        """A snapshot of every object and the gripper, for relations and expectations."""
        left, right = self.robot.finger_links
        gripper = GripperState(self.touching(left), self.touching(right),
                               self.robot.gripper_width())
        return WorldState(self.time_s, {n: self.object_state(n) for n in self.objects}, gripper)

    def teleport(self, name: str, position: tuple[float, float, float],
                 yaw_deg: float | None = None) -> None:
        """Put an object somewhere at once, at rest (what a person does when they move it)."""
        body = self._body(name)
        if yaw_deg is None:
            yaw_deg = self.object_pose(name).yaw_deg
        orn = p.getQuaternionFromEuler([0, 0, math.radians(yaw_deg)])
        p.resetBasePositionAndOrientation(body, list(position), orn, physicsClientId=self.client)
        p.resetBaseVelocity(body, [0, 0, 0], [0, 0, 0], physicsClientId=self.client)
        self.wake()

    def wake(self) -> None:
        """Wake every sleeping object: after a teleport, what rested on the moved one must fall."""
        for b in self.objects.values():
            p.changeDynamics(b, -1, activationState=p.ACTIVATION_STATE_WAKE_UP,
                             physicsClientId=self.client)

    # -- pictures -------------------------------------------------------------------------
    def _park_zones(self, away: bool) -> None:
        """Move the zones' visual-only bars out of sight (or back), e.g. for a sensor frame."""
        for bodies in self.zone_bodies.values():
            for body in bodies:
                pos, orn = p.getBasePositionAndOrientation(body, physicsClientId=self.client)
                z = pos[2] + (-100.0 if away else 100.0)
                p.resetBasePositionAndOrientation(body, [pos[0], pos[1], z], orn,
                                                  physicsClientId=self.client)

    def render(self, camera: CameraSpec | None = None, *, hide_zones: bool = False) -> CameraImage:
        """Render RGB, metric depth and segmentation from a camera (the person's by default).

        hide_zones makes a sensor frame: it leaves out the zones' wireframes (drawn for
        people; a real camera would not see them) and the floor, which lies below every
        surface and outside every pipeline's work volume (it is most of a frame's pixels
        and of TinyRenderer's time, see `sim.camera`).
        """
        cam = camera or CameraSpec.facing(self.spec.user.position)
        key = (cam, hide_zones)
        if self.reuse_still_frames:
            still = self._still_key()
            cached = self._frames.get(key)
            if (cached is not None and cached[0].shape == still.shape
                    and np.abs(cached[0] - still).max() <= STILL_TOL):
                return replace(cached[1].copy(), render_ms=0.0)
        if hide_zones:
            self._park_zones(True)
        try:
            frame = render_frame(self.client, cam, self.labels,
                                 [self.floor] if hide_zones else [])
        finally:
            if hide_zones:
                self._park_zones(False)
        if self.reuse_still_frames:
            self._frames[key] = (still, frame.copy())
        return frame

    def _still_key(self) -> np.ndarray:
        """What a frame shows: the bodies there are, their poses and the robot's joints.
        A frame is reused while none of them is more than STILL_TOL from when it was drawn."""
        cid = self.client
        key: list[float] = [self._drawn]
        for i in range(p.getNumBodies(physicsClientId=cid)):
            body = p.getBodyUniqueId(i, physicsClientId=cid)
            pos, orn = p.getBasePositionAndOrientation(body, physicsClientId=cid)
            key += [body, *pos, *orn]
        n = p.getNumJoints(self.robot.body, physicsClientId=cid)
        key += [s[0] for s in p.getJointStates(self.robot.body, range(n), physicsClientId=cid)]
        return np.asarray(key)

    def close(self) -> None:
        """Disconnect from the physics server."""
        if p.isConnected(self.client):
            p.disconnect(self.client)

    def __enter__(self) -> World:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
