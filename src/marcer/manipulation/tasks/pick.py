"""pick(object): open, free move to a pre-grasp, straight approach, close, lift, retreat."""

from __future__ import annotations

import math

import numpy as np

from marcer.actions.pick import SPEC
from marcer.errors import ErrorCode, Failure
from marcer.manipulation.grasps import (
    Grasp,
    body_label,
    grasp_candidates,
    support_name,
    support_top,
)
from marcer.manipulation.reasons import FailureKind, Reason
from marcer.manipulation.scene import MARGIN_M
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

APPROACH_M = 0.08
LIFT_M = 0.08
SIDE_RETREAT_M = 0.10
MAX_CANDIDATES = 24


def open_width(width_m: float, opening_m: float) -> float:
    """How far to open around an object of the given width."""
    return min(opening_m, width_m + 0.03)


class GraspAlternative(Stage):
    """One grasp candidate: IK and checks for grasp and approach, then the serial plan."""

    name = "grasp"

    def __init__(self, ctx: TaskContext, obj: str, grasp: Grasp, support: str | None,
                 lift_m: float, budget: ConnectBudget):
        self.ctx, self.obj, self.grasp, self.support = ctx, obj, grasp, support
        self.lift_m, self.budget = lift_m, budget

    def run(self, b: PlanBuilder) -> Reason | None:
        """Try this grasp."""
        ctx, g = self.ctx, self.grasp
        label = f"grasp {g.label}"
        refused = self.budget.refuse(label, self.obj)
        if refused is not None:
            return refused
        scene, motion = ctx.scene, ctx.motion
        width = open_width(g.width_m, scene.robot.model.gripper_opening_m)
        target = scene.bodies_of([self.obj])
        scene.set_q(b.q, width)
        q_grasp = motion.ik(g.pose, motion.seeds_for(g.pose, b.q))
        if q_grasp is None:
            return Reason(FailureKind.NO_IK, label, self.obj)
        if not scene.valid(q_grasp, ignore_robot=target):
            q_guess = q_grasp
            q_grasp = motion.ik_valid(g.pose, b.q,
                                      lambda q: scene.valid(q, ignore_robot=target))
            if q_grasp is None:
                return Reason(FailureKind.POSE_IN_COLLISION, label, self.obj,
                              tuple(scene.colliding(q_guess, ignore_robot=target)))
        pre = g.pose.translated(-np.asarray(g.approach) * APPROACH_M)
        back = checked(motion.cartesian(q_grasp, pre, ignore_robot=target),
                       f"approach {self.obj} ({g.label})", self.obj)
        if isinstance(back, Reason):
            return back
        approach = back[::-1]
        below = [body_label(ctx.layout, self.support)] if self.support else []
        steps: list[Stage] = [
            Gripper(width, scene.robot.model.finger_force_n, "open hand"),
            Connect(approach[0], f"move to {self.obj}"),
            FollowPath(approach, "approach", f"approach {self.obj}", allowed=[self.obj]),
            Gripper(0.0, scene.robot.model.finger_force_n, f"grasp {self.obj}", grasp=self.obj,
                    min_width_m=max(0.004, g.width_m - 0.012), allowed=[self.obj]),
            Cartesian(up(self.lift_m), "retreat", f"lift {self.obj}", allowed=[self.obj, *below],
                      ignore_held=below, margin_m=MARGIN_M),
        ]
        if g.kind == "side":
            steps.append(Cartesian(along_approach(-SIDE_RETREAT_M), "retreat",
                                   f"pull {self.obj} out", allowed=[self.obj]))
        return self.budget.record(Serial(*steps).run(b))


@TaskFactory.register(SPEC)
class Pick(TaskBase):
    """Grasp an object and lift it clear of its support; the hand then holds it."""

    failure_code = ErrorCode.GRASP_FAILED

    def build(self, ctx: TaskContext, request: TaskRequest) -> str | Failure:
        """Generate grasps, filter them by IK and collision, and plan the first that works."""
        name = request.object
        if not name or name not in ctx.objects:
            return Failure(ErrorCode.UNKNOWN_OBJECT, name or "", "no such object is seen")
        obj = ctx.objects[name]
        support = support_name(ctx.layout, ctx.state, name)
        base = support_top(ctx.layout, ctx.objects, support)
        clearance, extra = self._room(ctx, support, obj.position[0], obj.position[1])
        grasps = grasp_candidates(obj, base, clearance, request.grasp, extra,
                                  ctx.scene.robot.model.fingertips_m)
        if not grasps:
            return Failure(ErrorCode.NOT_GRASPABLE, name, "too wide for the gripper")
        top = obj.position[2] + obj.dims[2] / 2
        lift = LIFT_M if math.isinf(clearance) else max(0.01, min(
            LIFT_M, base + clearance - top - 0.02))
        budget = ConnectBudget()
        alts = Fallbacks((GraspAlternative(ctx, name, g, support, lift, budget)
                          for g in grasps[:MAX_CANDIDATES]), label=f"grasps of {name}")
        reason = alts.run(ctx.builder)
        return name if reason is None else self.failed(reason, name)

    @staticmethod
    def _room(ctx: TaskContext, support: str | None, x: float,
              y: float) -> tuple[float, list[float]]:
        """Free height over the support, and the into-the-shelf direction for boards."""
        region = ctx.layout.regions.get(support or "")
        if region is None:
            return math.inf, []
        clearance = ctx.layout.clearance_above(region, x, y)
        frame = ctx.layout.shelves.get(region.parent or "")
        extra = []
        if frame is not None:
            into = [0.0, 0.0]
            into[frame.front_axis] = -frame.front_sign
            extra.append(math.degrees(math.atan2(into[1], into[0])))
        return clearance, extra

