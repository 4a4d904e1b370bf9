"""pour(container): hold the container's neighbour over it, tilt, wait, tilt back."""

from __future__ import annotations

import math

import numpy as np
from scipy.spatial.transform import Rotation

from marcer.actions.pour import SPEC
from marcer.errors import ErrorCode, Failure
from marcer.manipulation.geometry import Transform, yaw_quat
from marcer.manipulation.grasps import hand_twist_deg
from marcer.manipulation.reasons import FailureKind, Reason
from marcer.manipulation.scene import Attached
from marcer.manipulation.solution import arm_segment
from marcer.manipulation.stages import (
    Cartesian,
    Connect,
    Fallbacks,
    PlanBuilder,
    Serial,
    Stage,
    to,
)
from marcer.manipulation.tasks.base import TaskBase, TaskContext, TaskFactory, TaskRequest
from marcer.scene.relations import world_aabb

TILT_DEG = 100.0
TILT_STEP_DEG = 20.0
HOLD_S = 1.0
ABOVE_M = 0.06


def tilted(ee: Transform, axis: np.ndarray, angle_deg: float) -> Transform:
    """The hand pose turned by angle about a horizontal axis through the grasp point."""
    r = Rotation.from_rotvec(axis * math.radians(angle_deg))
    return Transform(ee.position, tuple((r * ee.rotation).as_quat()))


class PourFrom(Stage):
    """Pouring from one side of the container: move there, tilt in steps, wait, tilt back."""

    name = "pour"

    def __init__(self, ctx: TaskContext, container: str, direction_deg: float):
        self.ctx, self.container, self.direction_deg = ctx, container, direction_deg

    def run(self, b: PlanBuilder) -> Reason | None:
        """Try pouring from this side."""
        held = b.attached
        assert held is not None
        found = self._start(b, held)
        if isinstance(found, Reason):
            return found
        q0, ee0, axis = found
        reason = Connect(q0, f"bring {held.name} to {self.container}").run(b)
        if reason is not None:
            return reason
        first = len(b.segments)
        n = math.ceil(TILT_DEG / TILT_STEP_DEG)
        tilts: list[Stage] = [
            Cartesian(to(tilted(ee0, axis, TILT_DEG * i / n)), "motion", f"tilt {held.name}",
                      speed=0.2)
            for i in range(1, n + 1)]
        reason = Serial(*tilts).run(b)
        if reason is not None:
            return reason
        back = [q for seg in b.segments[first:][::-1] for q in seg.positions[::-1]]
        hold = arm_segment("motion", "pour", b.joint_names, [list(b.q), list(b.q)],
                           b.velocity_limits)
        hold.times = [0.0, HOLD_S]
        b.segments.append(hold)
        b.add_arm("motion", f"tilt {held.name} back", back, 0.2)
        return None

    def _start(self, b: PlanBuilder,
               held: Attached) -> tuple[list[float], Transform, np.ndarray] | Reason:
        """The upright pose beside the container, and the tilt axis (toward the container)."""
        cont = self.ctx.objects[self.container]
        held_obj = self.ctx.objects[held.name]
        a = math.radians(self.direction_deg)
        d = np.array([math.cos(a), math.sin(a), 0.0])
        centre = np.array(cont.position) + d * ((cont.dims[0] + held_obj.dims[0]) / 2 + 0.01)
        centre[2] = float(world_aabb(cont)[1][2]) + held_obj.dims[2] / 2 + ABOVE_M
        position = (float(centre[0]), float(centre[1]), float(centre[2]))
        # Turning the axis k = d x z by +angle brings the object's top toward the container.
        axis = np.cross(d, [0.0, 0.0, 1.0])
        current = self.ctx.scene.object_pose(held.name).yaw_deg
        hands = [Transform(position, yaw_quat(current + k)).compose(held.ee_T_obj.inverse())
                 for k in range(-180, 180, 30)]
        # A side-held object tilts by turning the last joint alone when the tilt axis is
        # the hand's approach axis; then the least wrist twist.
        hands.sort(key=lambda ee: (-round(abs(float(ee.axis(2) @ axis)), 1),
                                   hand_twist_deg(ee)))
        for ee0 in hands[:4]:
            q0 = b.motion.ik_valid(ee0, b.q, lambda q: b.scene.valid(q))
            if q0 is not None:
                return q0, ee0, axis
        return Reason(FailureKind.NO_IK, f"hold {held.name} beside {self.container}", held.name,
                      detail=f"from {self.direction_deg:.0f} deg, collision-free")


@TaskFactory.register(SPEC)
class Pour(TaskBase):
    """Pour the held object's contents into a container (a cup, bottle or other object)."""

    def build(self, ctx: TaskContext, request: TaskRequest) -> str | Failure:
        """Try pouring from several sides of the container, nearest the robot first."""
        container = request.object or request.target or ""
        if container not in ctx.objects:
            return Failure(ErrorCode.UNKNOWN_OBJECT, container, "no such container is seen")
        cx, cy, _ = ctx.objects[container].position
        toward = math.degrees(math.atan2(-cy, -cx))
        sides = [toward + k for k in (0.0, 45.0, -45.0, 90.0, -90.0, 135.0, -135.0, 180.0)]
        alts = Fallbacks((PourFrom(ctx, container, s) for s in sides), label="pour sides")
        reason = alts.run(ctx.builder)
        return container if reason is None else self.failed(reason, container)
