"""close_hand: close the gripper (with the usual bounded force)."""

from __future__ import annotations

from marcer.actions.close_hand import SPEC
from marcer.errors import Failure
from marcer.manipulation.stages import Gripper
from marcer.manipulation.tasks.base import TaskBase, TaskContext, TaskFactory, TaskRequest


@TaskFactory.register(SPEC)
class CloseHand(TaskBase):
    """Close the hand; nothing is attached (use pick to grasp an object)."""

    def build(self, ctx: TaskContext, request: TaskRequest) -> str | Failure:
        """One gripper stage."""
        model = ctx.scene.robot.model
        allowed = [ctx.builder.attached.name] if ctx.builder.attached else []
        Gripper(0.0, model.finger_force_n, "close hand", allowed=allowed).run(ctx.builder)
        return "the hand"
