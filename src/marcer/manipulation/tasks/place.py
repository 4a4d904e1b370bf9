"""place(target): carry the held object to a free spot (or onto an object), set it down, let go."""

from __future__ import annotations

import math

import numpy as np

from marcer.actions.place import SPEC
from marcer.errors import ErrorCode, Failure
from marcer.manipulation.geometry import Transform
from marcer.manipulation.grasps import (
    PLACE_GAP_M,
    PlaceSpot,
    body_label,
    hand_twist_deg,
    region_spots,
    yaw_options,
)
from marcer.manipulation.reasons import FailureKind, Reason
from marcer.manipulation.scene import Attached
from marcer.manipulation.stages import (
    Cartesian,
    Connect,
    ConnectBudget,
    Fallbacks,
    FollowPath,
    Gripper,
    PlanBuilder,
    Serial,
    Stage,
    along_approach,
    checked,
    up,
)
from marcer.manipulation.tasks.base import TaskBase, TaskContext, TaskFactory, TaskRequest
from marcer.scene.layout import Region
from marcer.scene.relations import world_aabb
from marcer.scene.spec import BOX_KINDS, NOT_SUPPORTING_KINDS
from marcer.scene.state import ObjectState

PRE_PLACE_M = 0.06
BACK_OFF_M = 0.10
RETREAT_M = 0.08
MAX_CANDIDATES = 40


class PlaceAlternative(Stage):
    """One place spot: IK and checks for the set-down pose and the way in, then the plan."""

    name = "place"

    def __init__(self, ctx: TaskContext, spot: PlaceSpot, support: list[str], up_m: float,
                 label: str, budget: ConnectBudget):
        self.ctx, self.spot, self.support, self.up_m = ctx, spot, support, up_m
        self.label, self.budget = label, budget

    def run(self, b: PlanBuilder) -> Reason | None:
        """Try this spot."""
        scene, motion = self.ctx.scene, self.ctx.motion
        held = b.attached
        assert held is not None
        where = f"set {held.name} down at {self._where()}"
        refused = self.budget.refuse(where, held.name)
        if refused is not None:
            return refused
        ee = self.spot.pose().compose(held.ee_T_obj.inverse())
        ignore_held = scene.bodies_of(self.support)
        q_place = motion.ik(ee, motion.seeds_for(ee, b.q))
        if q_place is None:
            return Reason(FailureKind.NO_IK, where, held.name)
        q_guess = q_place
        if not scene.valid(q_place, ignore_held=ignore_held):
            q_place = motion.ik_valid(ee, b.q, lambda q: scene.valid(q, ignore_held=ignore_held))
        if q_place is None:
            return Reason(FailureKind.POSE_IN_COLLISION, where, held.name,
                          tuple(scene.colliding(q_guess, ignore_held=ignore_held)))
        pre = ee.translated((0.0, 0.0, self.up_m))
        down = checked(motion.cartesian(q_place, pre, ignore_held=ignore_held),
                       f"lower {held.name} onto {self.label}", held.name)
        if isinstance(down, Reason):
            return down
        path = down[::-1]
        horizontal = ee.axis(2) * np.array([1.0, 1.0, 0.0])
        if float(np.linalg.norm(horizontal)) > 0.5:
            # A side grasp: come in level from the front, then lower.
            start = pre.translated(-horizontal / np.linalg.norm(horizontal) * BACK_OFF_M)
            back = checked(motion.cartesian(path[0], start),
                           f"reach into {self.label} with {held.name}", held.name)
            if isinstance(back, Reason):
                return back
            path = back[::-1] + path[1:]
        allowed = [held.name, *self.support]
        reason = Serial(
            Connect(path[0], f"carry {held.name} to {self.label}"),
            FollowPath(path, "approach", f"set {held.name} down", allowed=allowed),
            Gripper(_release_width(held, scene.robot.model.gripper_opening_m),
                    scene.robot.model.finger_force_n, f"release {held.name}", release=True,
                    allowed=allowed),
            Fallbacks([
                Cartesian(along_approach(-RETREAT_M), "retreat", f"retreat from {held.name}",
                          allowed=allowed, ignore_robot=[held.name]),
                # Open fingers slide up and off a tall object when backing out is blocked.
                Cartesian(up(RETREAT_M), "retreat", f"lift off {held.name}",
                          allowed=allowed, ignore_robot=[held.name]),
            ], label="retreat"),
        ).run(b)
        return self.budget.record(reason)

    def _where(self) -> str:
        x, y, _ = self.spot.position
        return f"({x:.2f}, {y:.2f}) on {self.label}"


def _release_width(held: Attached, opening_m: float) -> float:
    return min(opening_m, held.width_m + 0.025)


@TaskFactory.register(SPEC)
class Place(TaskBase):
    """Set the held object down on a surface, board, shelf, area, zone or another object."""

    failure_code = ErrorCode.PLACE_FAILED

    def build(self, ctx: TaskContext, request: TaskRequest) -> str | Failure:
        """Find free spots on the target, then plan the first reachable one."""
        held = ctx.builder.attached
        assert held is not None  # the precondition: the planning copy carries the held object
        target = request.target or ""
        obj = ctx.objects[held.name]
        spots = self._spots(ctx, request, obj)
        if isinstance(spots, Failure):
            return spots
        if not spots:
            return Failure(ErrorCode.PLACE_FAILED, target, f"no free spot for {held.name}")
        # Natural wrist poses first; the generator's order (requested spot, centre, ...)
        # breaks ties, so a stable sort keeps it.
        spots.sort(key=lambda c: _twist_deg(c[0], held) > 40.0)
        budget = ConnectBudget()
        alts = Fallbacks((PlaceAlternative(ctx, spot, support, up_m, target, budget)
                          for spot, support, up_m in spots[:MAX_CANDIDATES]),
                         label=f"spots on {target}")
        reason = alts.run(ctx.builder)
        return target if reason is None else self.failed(reason, target)

    def _spots(self, ctx: TaskContext, request: TaskRequest,
               obj: ObjectState) -> list[tuple[PlaceSpot, list[str], float]] | Failure:
        """Candidate spots with the names the held object may touch and the approach height."""
        target = request.target or ""
        current = Transform(obj.position, obj.orientation).yaw_deg
        square = obj.kind in BOX_KINDS
        if target in ctx.objects:
            return self._on_object(ctx, obj, target, current, square)
        regions, within = self._regions(ctx, target)
        if not regions:
            return Failure(ErrorCode.UNKNOWN_PLACE, target, "no such surface, board or zone")
        out = []
        for region in regions:
            yaws = [request.yaw_deg] if request.yaw_deg is not None else yaw_options(
                current, square, None)
            support = [body_label(ctx.layout, region.name)]
            for spot in region_spots(region, obj, yaws, ctx.objects, request.xy, within):
                # Lower in from as high as the board above (if any) leaves room for.
                room = ctx.layout.clearance_above(region, spot.position[0], spot.position[1])
                up_m = PRE_PLACE_M if math.isinf(room) else max(
                    0.01, min(PRE_PLACE_M, room - obj.dims[2] - 0.05))
                out.append((spot, support, up_m))
        return out

    @staticmethod
    def _on_object(ctx: TaskContext, obj: ObjectState, target: str, current: float,
                   square: bool) -> list[tuple[PlaceSpot, list[str], float]] | Failure:
        """Spots on top of another object: centred on it, turned square with it."""
        if target == obj.name:
            return Failure(ErrorCode.SAME_OBJECT, target, "cannot place an object on itself")
        base = ctx.objects[target]
        if base.kind in NOT_SUPPORTING_KINDS:
            return Failure(ErrorCode.PLACE_FAILED, target, f"nothing stands on a {base.kind}")
        top = float(world_aabb(base)[1][2])
        align = Transform(base.position, base.orientation).yaw_deg
        z = top + obj.dims[2] / 2 + PLACE_GAP_M
        # Keep stacks centred: the held object goes straight over the base's centre.
        return [(PlaceSpot((base.position[0], base.position[1], z), yaw), [target], PRE_PLACE_M)
                for yaw in yaw_options(current, square, align)]

    @staticmethod
    def _regions(ctx: TaskContext, target: str,
                 ) -> tuple[list[Region], tuple[float, float, float, float] | None]:
        layout = ctx.layout
        if target in layout.regions:
            return [layout.regions[target]], None
        if target in layout.shelves:
            return [layout.regions[b] for b in layout.shelves[target].boards], None
        zone = ctx.scene.world.zones.get(target) or layout.zones.get(target)
        if zone is None:
            return [], None
        region = layout.regions.get(zone.on or "") or layout.region_at(*zone.center)
        if region is None:
            return [], None
        cx, cy = zone.center
        sx, sy, _ = zone.size
        return [region], (cx - sx / 2, cx + sx / 2, cy - sy / 2, cy + sy / 2)


def _twist_deg(spot: PlaceSpot, held: Attached) -> float:
    """How far the hand would be turned from pointing along the arm's reach to the spot."""
    return hand_twist_deg(spot.pose().compose(held.ee_T_obj.inverse()))

