"""The planning copy of the world: a second PyBullet client synced from a state, never stepped.

Planning moves the copy's robot and objects freely (reset, never simulate), so the
world being stepped is never disturbed. The collision checker lives here because it
reads the copy's bodies directly.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass

import numpy as np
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

def collision_links(body: int, client: int) -> list[int]:
    """The robot's links that have collision geometry, base (-1) first."""
    n = p.getNumJoints(body, physicsClientId=client)
    return [link for link in range(-1, n)
            if p.getCollisionShapeData(body, link, physicsClientId=client)]


def self_collision_pairs(body: int, client: int,
                         ignore: set[frozenset[int]]) -> list[tuple[int, int]]:
    """Link pairs checked for self-collision: every pair of links with geometry except
    neighbours (a link and its nearest ancestor with geometry always touch in the model)
    and the pairs a profile ignores."""
    links = collision_links(body, client)
    solid = set(links)
    near: set[frozenset[int]] = set()
    for link in links:
        parent = link
        while parent != -1:
            parent = p.getJointInfo(body, parent, physicsClientId=client)[16]
            if parent in solid:
                near.add(frozenset((link, parent)))
                break
    return [(a, b) for i, a in enumerate(links) for b in links[i + 1:]
            if frozenset((a, b)) not in near and frozenset((a, b)) not in ignore]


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
        # Links with geometry, base (-1) first; rows of the link-box arrays follow this list.
        self._links = collision_links(self.body, self.client)
        row = {link: i for i, link in enumerate(self._links)}
        ignore = {frozenset((self.robot.link_index[a], self.robot.link_index[b]))
                  for a, b in self.robot.model.ignore_pairs}
        self.self_pairs = self_collision_pairs(self.body, self.client, ignore)
        """Non-adjacent link pairs that must not touch."""
        # The held object may not touch the arm below the wrist (the hand holds it).
        self.held_links = [link for link in self._links if link < self.robot.arm[-1]]
        self._self_a = np.array([row[a] for a, _ in self.self_pairs], dtype=int)
        self._self_b = np.array([row[b] for _, b in self.self_pairs], dtype=int)
        self._held_rows = np.array([row[link] for link in self.held_links], dtype=int)
        self._box_cache: dict[int, np.ndarray] = {}
        self._obstacle_cache: dict[tuple[int | None, frozenset[int]],
                                   tuple[list[int], np.ndarray, np.ndarray]] = {}
        self._refresh_boxes()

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
        self._refresh_boxes()
        self.attached = None
        self.set_q(q, width_m)
        if held is not None and held in objects:
            obj = objects[held]
            ee_T_obj = self.ee_pose().inverse().compose(Transform(obj.position, obj.orientation))
            self.attached = Attached(held, ee_T_obj, width_m)

    def set_q(self, q: list[float] | tuple[float, ...], width_m: float | None = None) -> None:
        """Put the copy's arm at q (and the fingers at width); carry the held object along."""
        p.resetJointStatesMultiDof(self.body, self.robot.arm, targetValues=[[v] for v in q],
                                   physicsClientId=self.client)
        if width_m is not None:
            for f, v in zip(self.robot.fingers, self.robot.model.gripper_positions(width_m),
                            strict=True):
                p.resetJointState(self.body, f, v, physicsClientId=self.client)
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
        if self.attached is not None:
            body = self.object_body(self.attached.name)
            self._box_cache[body] = np.asarray(p.getAABB(body, physicsClientId=self.client))
            self._obstacle_cache.clear()
        self.attached = None

    def object_poses(self) -> dict[int, tuple[tuple[float, ...], tuple[float, ...]]]:
        """Every object's pose in the copy, by body (to roll planning back to)."""
        return {b: p.getBasePositionAndOrientation(b, physicsClientId=self.client)
                for b in self.world.objects.values()}

    def restore_poses(self, poses: dict[int, tuple[tuple[float, ...], tuple[float, ...]]],
                      ) -> None:
        """Put objects back where object_poses() found them."""
        for body, (pos, orn) in poses.items():
            p.resetBasePositionAndOrientation(body, pos, orn, physicsClientId=self.client)
        self._refresh_boxes()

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
        """Whether the copy's current configuration keeps margin_m from every obstacle.

        Bounding boxes cull first; the exact distance query runs only for link /
        obstacle pairs whose boxes, grown by the margin, overlap.
        """
        cid = self.client
        lo, hi = self._link_boxes()
        bodies, olo, ohi = self._obstacle_boxes(ignore_robot)
        near = np.all((lo[:, None, :] - margin_m <= ohi[None]) &
                      (olo[None] - margin_m <= hi[:, None, :]), axis=2)
        for li, oi in zip(*np.nonzero(near), strict=True):
            if p.getClosestPoints(self.body, bodies[oi], margin_m,
                                  linkIndexA=self._links[li], physicsClientId=cid):
                return False
        sa, sb = self._self_a, self._self_b
        meet = np.all((lo[sa] <= hi[sb]) & (lo[sb] <= hi[sa]), axis=1)
        for k in np.nonzero(meet)[0]:
            a, b = self.self_pairs[k]
            if p.getClosestPoints(self.body, self.body, 0.0, linkIndexA=a, linkIndexB=b,
                                  physicsClientId=cid):
                return False
        if self.attached is None:
            return True
        held = self.object_body(self.attached.name)
        hlo, hhi = (np.asarray(v) for v in p.getAABB(held, physicsClientId=cid))
        bodies, olo, ohi = self._obstacle_boxes(ignore_held)
        near_held = np.all((hlo - margin_m <= ohi) & (olo - margin_m <= hhi), axis=1)
        for oi in np.nonzero(near_held)[0]:
            if p.getClosestPoints(held, bodies[oi], margin_m, physicsClientId=cid):
                return False
        rows = self._held_rows
        meet = np.all((hlo <= hi[rows]) & (lo[rows] <= hhi), axis=1)
        return not any(p.getClosestPoints(held, self.body, 0.0,
                                          linkIndexB=self.held_links[k], physicsClientId=cid)
                       for k in np.nonzero(meet)[0])

    def _link_boxes(self) -> tuple[np.ndarray, np.ndarray]:
        """Lows and highs of the robot links' boxes (base first), each (links, 3)."""
        boxes = np.array([p.getAABB(self.body, link, physicsClientId=self.client)
                          for link in self._links])
        return boxes[:, 0, :], boxes[:, 1, :]

    def _obstacle_boxes(self, ignore: set[int]) -> tuple[list[int], np.ndarray, np.ndarray]:
        """Obstacle bodies and their boxes' lows and highs (cached between syncs)."""
        held = self.object_body(self.attached.name) if self.attached else None
        key = (held, frozenset(ignore))
        cached = self._obstacle_cache.get(key)
        if cached is None:
            bodies = self.obstacles(ignore)
            boxes = np.array([self._box_cache[b] for b in bodies]).reshape(len(bodies), 2, 3)
            cached = (bodies, boxes[:, 0, :].copy(), boxes[:, 1, :].copy())
            self._obstacle_cache[key] = cached
        return cached

    def _refresh_boxes(self) -> None:
        """Boxes anew after objects moved; the obstacle arrays built from the old ones go too
        (kept, they would cull a moved object's real contacts)."""
        cid = self.client
        self._box_cache = {b: np.asarray(p.getAABB(b, physicsClientId=cid))
                           for b in (*self.static_bodies, *self.world.objects.values(),
                                     self.floor)}
        self._obstacle_cache.clear()

    def clearance_ok_exact(self, margin_m: float, ignore_robot: set[int],
                           ignore_held: set[int]) -> bool:
        """The same test without culling (slow; the reference the culled test must match)."""
        cid = self.client
        for body in self.obstacles(ignore_robot):
            if p.getClosestPoints(self.body, body, margin_m, physicsClientId=cid):
                return False
        for a, b in self.self_pairs:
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
                       for link in self.held_links)

    def colliding(self, q: list[float] | tuple[float, ...], *, margin_m: float = MARGIN_M,
                  ignore_robot: set[int] = frozenset(),  # type: ignore[assignment]
                  ignore_held: set[int] = frozenset()) -> list[str]:  # type: ignore[assignment]
        """Names of what the robot or held object comes within margin_m of at q (for reasons)."""
        robot, held = self.touching(q, margin_m, ignore_robot, ignore_held)
        labels = self.world.labels
        out = {labels.get(b, "?") for b in robot}
        if any(p.getClosestPoints(self.body, self.body, 0.0, linkIndexA=a, linkIndexB=b,
                                  physicsClientId=self.client) for a, b in self.self_pairs):
            out.add("itself")
        if self.attached is not None:
            out |= {f"{self.attached.name} with {labels.get(b, '?')}" for b in held}
        return sorted(out)

    def touching(self, q: list[float] | tuple[float, ...], margin_m: float,
                 ignore_robot: set[int] = frozenset(),  # type: ignore[assignment]
                 ignore_held: set[int] = frozenset()  # type: ignore[assignment]
                 ) -> tuple[set[int], set[int]]:
        """The obstacles within margin_m of the robot, and of the held object, at q."""
        self.set_q(q)
        cid = self.client
        robot = {b for b in self.obstacles(ignore_robot)
                 if p.getClosestPoints(self.body, b, margin_m, physicsClientId=cid)}
        held: set[int] = set()
        if self.attached is not None:
            body = self.object_body(self.attached.name)
            held = {b for b in self.obstacles(ignore_held)
                    if p.getClosestPoints(body, b, margin_m, physicsClientId=cid)}
        return robot, held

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

