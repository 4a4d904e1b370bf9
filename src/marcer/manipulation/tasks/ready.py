"""ready: a free move to the robot's home pose."""

from __future__ import annotations

from marcer.actions.ready import SPEC
from marcer.errors import Failure
from marcer.manipulation.stages import Connect
from marcer.manipulation.tasks.base import TaskBase, TaskContext, TaskFactory, TaskRequest


@TaskFactory.register(SPEC)
class Ready(TaskBase):
    """Go to the home pose, holding whatever the hand holds."""

    def build(self, ctx: TaskContext, request: TaskRequest) -> str | Failure:
        """One connector to home."""
        reason = Connect(list(ctx.scene.robot.model.home), "move to the ready pose").run(
            ctx.builder)
        return "the ready pose" if reason is None else self.failed(reason, "the ready pose")
