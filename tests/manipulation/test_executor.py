"""The executor's watchdogs in physics: unexpected contact, a dropped object, progress."""

from __future__ import annotations

import pybullet as p
import pytest

from marcer.errors import ErrorCode
from marcer.execution import ExecStatus
from marcer.manipulation import (
    Executor,
    FailureKind,
    Manipulator,
    Solution,
    TaskFailure,
    TaskRequest,
)
from marcer.sim.world import World
from tests.manipulation.conftest import block, scene


def _plan(manip: Manipulator, world: World, request: TaskRequest) -> Solution:
    robot = world.robot
    plan = manip.plan(request, world.state(), robot.joint_positions(), robot.gripper_width())
    assert isinstance(plan, Solution), plan
    return plan


@pytest.mark.slow
def test_something_put_in_the_way_is_an_unexpected_contact() -> None:
    spec = scene([block("red block", (0.5, -0.1)), block("blue block", (0.5, 0.25))])
    with World(spec) as world:
        manip = Manipulator(spec)
        plan = _plan(manip, world, TaskRequest("pick", object="red block"))
        approach = next(i for i, s in enumerate(plan.segments) if s.kind == "approach")
        ex = Executor(world, plan)
        progress = []
        while ex.step() is ExecStatus.RUNNING:
            world.step(1)
            progress.append(ex.progress)
            blue_y = world.object_pose("blue block").position[1]
            if ex.report.segment == approach - 1 and blue_y > 0:
                # Someone sets a block on top of the red one, right under the descending hand.
                world.teleport("blue block", (0.5, -0.1, 0.076))
        assert ex.status is ExecStatus.FAILED and isinstance(ex.report.failure, TaskFailure)
        reason = ex.report.failure.reason  # asserted by kind now, no longer by its wording
        assert reason.kind is FailureKind.UNEXPECTED_CONTACT and reason.touches == ("blue block",)
        assert reason.stage == plan.segments[approach].label
        assert ex.report.failure.code is ErrorCode.GRASP_FAILED  # a pick's own code
        assert progress == sorted(progress) and 0.0 < progress[-1] < 1.0
        manip.close()


@pytest.mark.slow
def test_an_object_that_drops_out_of_the_hand_is_detected() -> None:
    spec = scene([block("red block", (0.45, -0.2))])
    with World(spec) as world:
        manip = Manipulator(spec)
        assert manip.run(world, TaskRequest("pick", object="red block")).ok
        plan = _plan(manip, world, TaskRequest("place", target="table", xy=(0.45, 0.25)))
        ex = Executor(world, plan)
        for _ in range(60):
            ex.step()
            world.step(1)
        world.teleport("red block", (0.7, 0.3, 0.025))  # knocked out of the fingers
        while ex.step() is ExecStatus.RUNNING:
            world.step(1)
        assert isinstance(ex.report.failure, TaskFailure)
        assert ex.report.failure.code is ErrorCode.PLACE_FAILED
        # Asserted by kind now, no longer by its wording.
        assert ex.report.failure.reason.kind is FailureKind.OBJECT_SLIPPED
        assert ex.report.failure.reason.object == "red block"
        assert ex.report.failure.what == "red block"
        manip.close()


@pytest.mark.slow
def test_an_arm_that_cannot_follow_is_a_tracking_error() -> None:
    spec = scene([block("red block", (0.5, -0.1))])
    with World(spec) as world:
        manip = Manipulator(spec)
        plan = _plan(manip, world, TaskRequest("move_to", position=(0.45, 0.25, 0.25)))
        robot = world.robot
        # The wrist is caught on something the robot cannot see: pin it where it is.
        pos, orn = p.getLinkState(robot.body, 6, physicsClientId=world.client)[4:6]
        p.createConstraint(robot.body, 6, -1, -1, p.JOINT_FIXED, [0, 0, 0], [0, 0, 0], pos,
                           childFrameOrientation=orn, physicsClientId=world.client)
        ex = Executor(world, plan)
        while ex.step() is ExecStatus.RUNNING:
            world.step(1)
        assert ex.status is ExecStatus.FAILED and isinstance(ex.report.failure, TaskFailure)
        # Asserted by kind now, no longer by its wording.
        assert ex.report.failure.reason.kind is FailureKind.TRACKING_ERROR
        assert ex.report.failure.code is ErrorCode.MOTION_PLANNING_FAILED  # move_to's code
        manip.close()
