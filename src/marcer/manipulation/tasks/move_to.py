"""move_to(pose): a free move that brings the grasp frame to a position, pointing down."""

from __future__ import annotations

from marcer.actions.move_to import SPEC
from marcer.errors import ErrorCode, Failure
from marcer.manipulation.geometry import top_down
from marcer.manipulation.stages import Connect
from marcer.manipulation.tasks.base import (
    TaskBase,
    TaskContext,
    TaskFactory,
    TaskRequest,
    motion_failure,
)


@TaskFactory.register(SPEC)
class MoveTo(TaskBase):
    """Move the hand to request.position (m) with a top-down hand turned by request.yaw_deg."""

    def build(self, ctx: TaskContext, request: TaskRequest) -> str | Failure:
        """IK for the pose, then a connector."""
        if request.position is None:
            return Failure(ErrorCode.UNKNOWN_PLACE, "", "move_to needs a position")
        what = "({:.2f}, {:.2f}, {:.2f})".format(*request.position)
        pose = top_down(request.position, (request.yaw_deg or 0.0) + 90.0)
        b = ctx.builder
        q = ctx.motion.ik(pose, ctx.motion.seeds_for(pose, b.q))
        if q is None:
            return Failure(ErrorCode.UNREACHABLE, what, "no IK for the pose")
        if not ctx.scene.valid(q):
            return Failure(ErrorCode.UNREACHABLE, what, "the pose is in collision")
        reason = Connect(q, f"move to {what}").run(b)
        return what if reason is None else motion_failure(reason, what)
