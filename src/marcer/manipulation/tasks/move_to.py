"""move_to(pose): a free move that brings the grasp frame to a position, pointing down."""

from __future__ import annotations

from marcer.actions.move_to import SPEC
from marcer.errors import ErrorCode, Failure
from marcer.manipulation.geometry import top_down
from marcer.manipulation.reasons import FailureKind, Reason
from marcer.manipulation.stages import Connect
from marcer.manipulation.tasks.base import TaskBase, TaskContext, TaskFactory, TaskRequest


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
        label = f"move to {what}"
        q = ctx.motion.ik(pose, ctx.motion.seeds_for(pose, b.q))
        if q is None:
            return self.failed(Reason(FailureKind.NO_IK, label, b.handled), what)
        if not ctx.scene.valid(q):
            return self.failed(Reason(FailureKind.POSE_IN_COLLISION, label, b.handled,
                                      tuple(ctx.scene.colliding(q))), what)
        reason = Connect(q, label).run(b)
        return what if reason is None else self.failed(reason, what)
