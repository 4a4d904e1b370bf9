"""open_hand: open the gripper fully (letting go of anything held)."""

from __future__ import annotations

from marcer.actions.open_hand import SPEC
from marcer.errors import Failure
from marcer.manipulation.stages import Gripper
from marcer.manipulation.tasks.base import TaskBase, TaskContext, TaskFactory, TaskRequest


@TaskFactory.register(SPEC)
class OpenHand(TaskBase):
    """Open the hand; a held object is released where it is."""

    def build(self, ctx: TaskContext, request: TaskRequest) -> str | Failure:
        """One gripper stage."""
        model = ctx.scene.robot.model
        allowed = [ctx.builder.attached.name] if ctx.builder.attached else []
        Gripper(model.gripper_opening_m, model.finger_force_n, "open hand", release=True,
                allowed=allowed).run(ctx.builder)
        return "the hand"
