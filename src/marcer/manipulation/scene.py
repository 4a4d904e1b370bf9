"""The planning copy of the world: a second PyBullet client synced from a state, never stepped.

Planning moves the copy's robot and objects freely (reset, never simulate), so the
world being stepped is never disturbed. The collision checker lives here because it
reads the copy's bodies directly.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass

import pybullet as p

from marcer.manipulation.geometry import Transform
from marcer.scene.layout import Layout
from marcer.scene.spec import SceneSpec
from marcer.scene.state import ObjectState
from marcer.sim.world import World

MARGIN_M = 0.005
"""Clearance every free motion keeps from obstacles (RECIPES: 5 mm)."""
AWAY_Z_M = -10.0
"""Where unseen objects are parked in the planning copy."""

# Non-adjacent link pairs that can meet: the hand, fingers and wrist against the
# shoulder and upper arm. Adjacent pairs always touch in the model and are never checked.
_SELF_PAIRS: tuple[tuple[int, int], ...] = tuple(
    (a, b) for a in (5, 6, 8, 9, 10) for b in (-1, 0, 1, 2) if a - b > 2)
_ARM_LINKS_FOR_HELD: tuple[int, ...] = (-1, 0, 1, 2, 3, 4, 5)


@dataclass(frozen=True)
class Attached:
    """An object held in the hand: its name and its pose in the grasp frame."""

    name: str
    ee_T_obj: Transform
    width_m: float
    """Opening of the fingers around it."""


class PlanningScene:
    """A never-stepped copy of the scene for IK and collision checks."""

    def __init__(self, spec: SceneSpec, layout: Layout | None = None):
        self.world = World(spec, layout=layout, settle_s=0.0, show_zones=False)
        self.layout = self.world.layout
        self.client = self.world.client
        self.robot = self.world.robot
        self.body = self.robot.body
        self.attached: Attached | None = None
        self.checks = 0
        """Collision checks done so far (callers take differences)."""
        self.upright_cos: float | None = None
        """When set, a held object must keep its z axis this close to vertical (cos of tilt)."""
        self._held_pose: Transform | None = None
        self.static_bodies = [b for bs in self.world.static.values() for b in bs]
        self.floor = next(b for b, n in self.world.labels.items() if n == "floor")
        # Objects never simulated here: gravity off so nothing could drift even if stepped.
        p.setGravity(0, 0, 0, physicsClientId=self.client)

    # -- state ------------------------------------------------------------------------
    def sync(self, objects: Mapping[str, ObjectState], q: list[float], width_m: float,
             held: str | None = None) -> None:
        """Copy object poses (perceived or true), the arm and the grip into the copy."""
        for name, body in self.world.objects.items():
            obj = objects.get(name)
            if obj is None:
                pose = ((0.0, 0.0, AWAY_Z_M - body), (0.0, 0.0, 0.0, 1.0))
            else:
                pose = (obj.position, obj.orientation)
            p.resetBasePositionAndOrientation(body, *pose, physicsClientId=self.client)
        self.attached = None
        self.set_q(q, width_m)
        if held is not None and held in objects:
            obj = objects[held]
            ee_T_obj = self.ee_pose().inverse().compose(Transform(obj.position, obj.orientation))
            self.attached = Attached(held, ee_T_obj, width_m)

    def set_q(self, q: list[float] | tuple[float, ...], width_m: float | None = None) -> None:
        """Put the copy's arm at q (and the fingers at width); carry the held object along."""
        for j, v in zip(self.robot.arm, q, strict=True):
            p.resetJointState(self.body, j, v, physicsClientId=self.client)
        if width_m is not None:
            for f in self.robot.fingers:
                p.resetJointState(self.body, f, width_m / 2, physicsClientId=self.client)
        if self.attached is not None:
            pose = self.ee_pose().compose(self.attached.ee_T_obj)
            self._held_pose = pose
            p.resetBasePositionAndOrientation(self.object_body(self.attached.name),
                                              pose.position, pose.orientation,
                                              physicsClientId=self.client)

    def held_tilt_cos(self) -> float:
        """The cosine of the held object's tilt from upright at the current configuration."""
        if self.attached is None or self._held_pose is None:
            return 1.0
        return float(self._held_pose.axis(2)[2])

    def attach(self, name: str, width_m: float) -> None:
        """Hold an object at its current pose relative to the hand."""
        body = self.object_body(name)
        pos, orn = p.getBasePositionAndOrientation(body, physicsClientId=self.client)
        ee_T_obj = self.ee_pose().inverse().compose(Transform(tuple(pos), tuple(orn)))
        self.attached = Attached(name, ee_T_obj, width_m)
        self.set_q(self.q(), width_m)

    def detach(self) -> None:
        """Let go of the held object; it stays where it is in the copy."""
        self.attached = None

    def q(self) -> list[float]:
        """The copy's arm configuration."""
        return [s[0] for s in p.getJointStates(self.body, self.robot.arm,
                                               physicsClientId=self.client)]

    def ee_pose(self) -> Transform:
        """The copy's grasp frame in the world."""
        s = p.getLinkState(self.body, self.robot.ee, computeForwardKinematics=True,
                           physicsClientId=self.client)
        return Transform(tuple(s[4]), tuple(s[5]))

    def object_body(self, name: str) -> int:
        """The copy's body id for an object."""
        return self.world.objects[name]

    def object_pose(self, name: str) -> Transform:
        """An object's pose in the copy."""
        pos, orn = p.getBasePositionAndOrientation(self.object_body(name),
                                                   physicsClientId=self.client)
        return Transform(tuple(pos), tuple(orn))

    def bodies_of(self, names: Iterable[str]) -> set[int]:
        """Body ids of objects, surfaces or shelves named."""
        out: set[int] = set()
        for n in names:
            if n in self.world.objects:
                out.add(self.world.objects[n])
            out.update(self.world.static.get(n, []))
        return out

    # -- collision --------------------------------------------------------------------
    def obstacles(self, ignore: set[int] = frozenset()) -> list[int]:  # type: ignore[assignment]
        """Bodies the robot must not touch (the held object excluded)."""
        held = self.object_body(self.attached.name) if self.attached else None
        return [b for b in (*self.static_bodies, *self.world.objects.values(), self.floor)
                if b != held and b not in ignore]

    def valid(self, q: list[float] | tuple[float, ...], *, margin_m: float = MARGIN_M,
              ignore_robot: set[int] = frozenset(),  # type: ignore[assignment]
              ignore_held: set[int] = frozenset()) -> bool:  # type: ignore[assignment]
        """Whether q is free of contact: world, self (non-adjacent links) and held object."""
        self.checks += 1
        self.set_q(q)
        if self.upright_cos is not None and self.held_tilt_cos() < self.upright_cos:
            return False
        return self.clearance_ok(margin_m, ignore_robot, ignore_held)

    def clearance_ok(self, margin_m: float, ignore_robot: set[int],
                     ignore_held: set[int]) -> bool:
        """Whether the copy's current configuration keeps margin_m from every obstacle."""
        cid = self.client
        for body in self.obstacles(ignore_robot):
            if p.getClosestPoints(self.body, body, margin_m, physicsClientId=cid):
                return False
        for a, b in _SELF_PAIRS:
            if p.getClosestPoints(self.body, self.body, 0.0, linkIndexA=a, linkIndexB=b,
                                  physicsClientId=cid):
                return False
        if self.attached is None:
            return True
        held = self.object_body(self.attached.name)
        for body in self.obstacles(ignore_held):
            if p.getClosestPoints(held, body, margin_m, physicsClientId=cid):
                return False
        return not any(p.getClosestPoints(held, self.body, 0.0, linkIndexB=link,
                                          physicsClientId=cid)
                       for link in _ARM_LINKS_FOR_HELD)

    def colliding(self, q: list[float] | tuple[float, ...], *, margin_m: float = MARGIN_M,
                  ignore_robot: set[int] = frozenset(),  # type: ignore[assignment]
                  ignore_held: set[int] = frozenset()) -> list[str]:  # type: ignore[assignment]
        """Names of what the robot or held object comes within margin_m of at q (for reasons)."""
        self.set_q(q)
        labels, cid = self.world.labels, self.client
        out = {labels.get(b, "?") for b in self.obstacles(ignore_robot)
               if p.getClosestPoints(self.body, b, margin_m, physicsClientId=cid)}
        if any(p.getClosestPoints(self.body, self.body, 0.0, linkIndexA=a, linkIndexB=b,
                                  physicsClientId=cid) for a, b in _SELF_PAIRS):
            out.add("itself")
        if self.attached is not None:
            held = self.object_body(self.attached.name)
            out |= {f"{self.attached.name} with {labels.get(b, '?')}"
                    for b in self.obstacles(ignore_held)
                    if p.getClosestPoints(held, b, margin_m, physicsClientId=cid)}
        return sorted(out)

    def penetration_m(self, q: list[float] | tuple[float, ...],
                      ignore: set[int] = frozenset()) -> float:  # type: ignore[assignment]
        """The deepest overlap (m, >= 0) of the robot or held object with any obstacle at q."""
        self.set_q(q)
        deepest = 0.0
        movers = [self.body] + ([self.object_body(self.attached.name)] if self.attached else [])
        for mover in movers:
            for body in self.obstacles(ignore):
                for c in p.getClosestPoints(mover, body, 0.0, physicsClientId=self.client):
                    deepest = max(deepest, -c[8])
        return deepest

    def close(self) -> None:
        """Disconnect the copy."""
        self.world.close()
