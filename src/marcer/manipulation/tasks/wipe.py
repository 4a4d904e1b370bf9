"""wipe(surface): lower the held sponge onto a clear patch and sweep it back and forth."""

from __future__ import annotations

from marcer.actions.wipe import SPEC
from marcer.errors import ErrorCode, Failure
from marcer.manipulation.geometry import Transform, yaw_quat
from marcer.manipulation.grasps import body_label, occupied
from marcer.manipulation.reasons import FailureKind, Reason
from marcer.manipulation.stages import (
    Cartesian,
    Connect,
    Fallbacks,
    PlanBuilder,
    Serial,
    Stage,
    to,
    up,
)
from marcer.manipulation.tasks.base import TaskBase, TaskContext, TaskFactory, TaskRequest
from marcer.scene.placement import free_spot

PATCH_M = (0.14, 0.10)
"""The area swept, x by y."""
HOVER_M = 0.002
"""Sponge bottom above the surface while sweeping: touching, not pressing."""
ABOVE_M = 0.06
STROKES = ((-0.04, -0.025), (0.04, -0.025), (0.04, 0.0), (-0.04, 0.0), (-0.04, 0.025),
           (0.04, 0.025), (0.0, 0.0))


class WipeAt(Stage):
    """Sweep a patch centred at (x, y), the sponge turned by yaw."""

    name = "wipe"

    def __init__(self, ctx: TaskContext, xy: tuple[float, float], top: float, yaw: float,
                 support: str, label: str):
        self.ctx, self.xy, self.top, self.yaw = ctx, xy, top, yaw
        self.support, self.label = support, label

    def run(self, b: PlanBuilder) -> Reason | None:
        """Connect above the patch, lower, sweep, lift."""
        held = b.attached
        assert held is not None
        h = self.ctx.objects[held.name].dims[2]
        z = self.top + h / 2 + HOVER_M

        def ee_at(dx: float, dy: float, lift: float = 0.0) -> Transform:
            obj = Transform((self.xy[0] + dx, self.xy[1] + dy, z + lift), yaw_quat(self.yaw))
            return obj.compose(held.ee_T_obj.inverse())

        above = ee_at(0.0, 0.0, ABOVE_M)
        q = b.motion.ik(above, b.motion.seeds_for(above, b.q))
        where = f"hold {held.name} over {self.label}"
        if q is None:
            return Reason(FailureKind.NO_IK, where, held.name)
        if not b.scene.valid(q):
            return Reason(FailureKind.POSE_IN_COLLISION, where, held.name,
                          tuple(b.scene.colliding(q)))
        touch = [held.name, self.support]
        stages: list[Stage] = [
            Connect(q, f"bring {held.name} over {self.label}"),
            Cartesian(to(ee_at(0.0, 0.0)), "approach", f"lower {held.name}", allowed=touch,
                      ignore_held=[self.support]),
        ]
        stages += [Cartesian(to(ee_at(dx, dy)), "motion", "wipe", allowed=touch,
                             ignore_held=[self.support], speed=0.25) for dx, dy in STROKES]
        stages.append(Cartesian(up(ABOVE_M), "retreat", f"lift {held.name}", allowed=touch,
                                ignore_held=[self.support]))
        return Serial(*stages).run(b)


@TaskFactory.register(SPEC)
class Wipe(TaskBase):
    """Wipe a surface with the held object (the sponge)."""

    def build(self, ctx: TaskContext, request: TaskRequest) -> str | Failure:
        """Find clear patches on the surface and sweep the first reachable one."""
        target = request.target or ""
        region = ctx.layout.regions.get(target)
        if region is None:
            return Failure(ErrorCode.UNKNOWN_PLACE, target, "no such surface to wipe")
        held = ctx.builder.attached
        assert held is not None  # the precondition: a sponge in the hand
        others = occupied(region, ctx.objects, {held.name})
        dims = (PATCH_M[0] + 0.06, PATCH_M[1] + 0.05, 0.03)
        yaw = ctx.scene.object_pose(held.name).yaw_deg
        spots = [free_spot(region, dims, 0.0, others, near=near, clearance_m=0.01)
                 for near in (None, (region.bounds[0], region.center[1]))]
        support = body_label(ctx.layout, target)
        alts = Fallbacks((WipeAt(ctx, xy, region.top, y, support, target)
                          for xy in spots if xy is not None for y in (yaw, yaw + 90.0)),
                         label=f"patches of {target}")
        reason = alts.run(ctx.builder)
        return target if reason is None else self.failed(reason, target)
