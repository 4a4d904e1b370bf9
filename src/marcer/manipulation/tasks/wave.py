"""wave: raise the arm, wave the wrist a few times, return to the ready pose."""

from __future__ import annotations

from marcer.actions.wave import SPEC
from marcer.errors import Failure
from marcer.manipulation.motion import densify
from marcer.manipulation.reasons import FailureKind, Reason
from marcer.manipulation.stages import Connect, PlanBuilder, Serial, Stage
from marcer.manipulation.tasks.base import TaskBase, TaskContext, TaskFactory, TaskRequest

WAVE_POSE = (0.0, -0.25, 0.0, -1.3, 0.0, 1.6, 0.785)
WAVE_JOINT = 4
WAVE_AMPLITUDE_RAD = 0.5
WAVES = 3


class WaveMotion(Stage):
    """Swing one wrist joint back and forth around the wave pose, checked densely."""

    name = "wave"

    def run(self, b: PlanBuilder) -> Reason | None:
        """Append the scripted waving segment."""
        start = list(b.q)
        keys = [start]
        for _ in range(WAVES):
            for sign in (1, -1):
                q = list(start)
                q[WAVE_JOINT] += sign * WAVE_AMPLITUDE_RAD
                keys.append(q)
        keys.append(start)
        if not b.motion.dense_ok(keys):
            return Reason(FailureKind.SCRIPTED_COLLISION, "wave", b.handled)
        b.add_arm("motion", "wave", densify(keys, 0.05), speed=0.35)
        return None


@TaskFactory.register(SPEC)
class Wave(TaskBase):
    """Wave at the person."""

    def build(self, ctx: TaskContext, request: TaskRequest) -> str | Failure:
        """Connect to the wave pose, wave, connect home."""
        reason = Serial(Connect(list(WAVE_POSE), "raise the arm to wave"), WaveMotion(),
                        Connect(list(ctx.scene.robot.model.home), "back to ready")).run(
            ctx.builder)
        return "waving" if reason is None else self.failed(reason, "wave")
