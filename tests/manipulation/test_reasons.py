"""Failures as data: each kind provoked in real planning, ranked by kind, and logged."""

from __future__ import annotations

import dataclasses
import logging
import time
from collections.abc import Iterator

import pytest

from marcer.errors import ErrorCode, Failure, sentence
from marcer.manipulation import FailureKind, Manipulator, Reason, TaskFailure, TaskRequest
from marcer.manipulation.geometry import top_down
from marcer.manipulation.motion import budget
from marcer.manipulation.reasons import worst
from marcer.manipulation.stages import ConnectBudget
from marcer.scene.spec import SceneSpec
from marcer.sim.world import World
from tests.manipulation.conftest import behind_wall, block, scene

K = FailureKind

POST = {"name": "post", "kind": "box", "color": "gray", "size": [0.06, 0.3, 0.4],
        "on": "table", "at": [0.58, 0.0]}
"""A tall thin box standing between the two sides of the table."""


# -- ranking, codes and the budget, as data ---------------------------------------------------
def test_the_most_telling_reason_is_chosen_by_kind_whatever_the_order() -> None:
    no_ik = Reason(K.NO_IK, "grasp top 0", "red block")
    blocked = Reason(K.POSE_IN_COLLISION, "grasp top 90", "red block", ("wall",))
    lift = Reason(K.CARTESIAN_COLLISION, "lift red block", "red block", ("shelf",))
    no_path = Reason(K.NO_PATH, "move to red block", "red block")
    budget = Reason(K.BUDGET_SPENT, "grasp side 0", "red block")
    for order in ([no_ik, blocked, lift, no_path, budget], [budget, no_path, lift, blocked, no_ik]):
        assert worst(order) is no_path
    assert worst([no_ik, blocked]) is blocked and worst([lift, blocked]) is lift
    # Ranked alike: the first one tried (the preferred candidate) is the one reported.
    first = Reason(K.NO_IK, "grasp top 0", "red block")
    assert worst([first, no_ik]) is first
    assert worst([]) is None


def test_the_error_code_follows_from_the_kind() -> None:
    for kind in (K.NO_PATH, K.START_IN_COLLISION, K.GOAL_IN_COLLISION, K.BUDGET_SPENT):
        assert kind.code(ErrorCode.GRASP_FAILED) is ErrorCode.MOTION_PLANNING_FAILED
    for kind in (K.NO_IK, K.POSE_IN_COLLISION, K.CARTESIAN_COLLISION, K.CARTESIAN_INCOMPLETE):
        assert kind.code(ErrorCode.PLACE_FAILED) is ErrorCode.UNREACHABLE
    assert K.GRASP_MISSED.code(ErrorCode.MOTION_PLANNING_FAILED) is ErrorCode.GRASP_FAILED
    assert K.STOPPED.code(ErrorCode.PLACE_FAILED) is ErrorCode.PREEMPTED
    # Execution failures take the task's own code (a place's, a pick's).
    assert K.UNEXPECTED_CONTACT.code(ErrorCode.PLACE_FAILED) is ErrorCode.PLACE_FAILED
    assert K.OBJECT_SLIPPED.code(ErrorCode.GRASP_FAILED) is ErrorCode.GRASP_FAILED


def test_the_connect_budget_counts_only_failed_free_moves() -> None:
    budget = ConnectBudget(limit=2)
    budget.record(Reason(K.NO_IK, "grasp top 0"))
    budget.record(Reason(K.CARTESIAN_COLLISION, "approach red block"))
    budget.record(None)
    assert budget.refuse("grasp top 90", "red block") is None
    budget.record(Reason(K.NO_PATH, "move to red block"))
    budget.record(Reason(K.GOAL_IN_COLLISION, "move to red block"))
    refused = budget.refuse("grasp top 90", "red block")
    assert refused is not None and refused.kind is K.BUDGET_SPENT
    assert refused.stage == "grasp top 90" and refused.object == "red block"


# -- provoked in planning --------------------------------------------------------------------
@pytest.fixture(scope="module")
def post_scene() -> SceneSpec:
    """A table with a tall post in the middle and a block beside it."""
    return scene([POST, block("red block", (0.45, 0.32)), block("far block", (0.45, -0.32))])


@pytest.fixture(scope="module")
def rig(post_scene: SceneSpec) -> Iterator[tuple[World, Manipulator]]:
    """A settled world and a manipulator on the post scene."""
    world = World(post_scene, settle_s=0.2)
    manip = Manipulator(post_scene)
    yield world, manip
    manip.close()
    world.close()


def _plan(rig: tuple[World, Manipulator], request: TaskRequest,
          q: list[float] | None = None) -> TaskFailure:
    world, manip = rig
    result = manip.plan(request, world.state(), q or world.robot.joint_positions(),
                        world.robot.gripper_width())
    assert isinstance(result, TaskFailure), result
    return result


def _ik(manip: Manipulator, xyz: tuple[float, float, float]) -> list[float]:
    pose = top_down(xyz, 90.0)
    q = manip.motion.ik(pose, manip.motion.seeds_for(pose, list(manip.scene.robot.model.home)))
    assert q is not None, xyz
    return q


def test_an_object_out_of_reach_has_no_ik(rig: tuple[World, Manipulator]) -> None:
    world, _ = rig
    world.teleport("far block", (0.3, -1.3, 0.025))  # a person carries it off the table
    try:
        failure = _plan(rig, TaskRequest("pick", object="far block"))
    finally:
        world.teleport("far block", (0.45, -0.32, 0.025))
    assert failure.reason.kind is K.NO_IK and failure.reason.object == "far block"
    assert failure.reason.stage.startswith("grasp ")  # a grasp candidate's label
    assert failure.code is ErrorCode.UNREACHABLE
    assert failure.sentence == sentence(ErrorCode.UNREACHABLE, "far block")


def test_a_hand_pose_beyond_reach_or_inside_the_table(rig: tuple[World, Manipulator]) -> None:
    beyond = _plan(rig, TaskRequest("move_to", position=(1.5, 0.0, 0.3)))
    assert beyond.reason.kind is K.NO_IK and beyond.code is ErrorCode.UNREACHABLE
    inside = _plan(rig, TaskRequest("move_to", position=(0.4, 0.1, 0.0)))
    assert inside.reason.kind is K.POSE_IN_COLLISION and "table" in inside.reason.touches
    assert inside.code is ErrorCode.UNREACHABLE


def test_a_grasp_blocked_by_a_wall_is_a_pose_in_collision() -> None:
    spec = behind_wall()
    with World(spec, settle_s=0.2) as world:
        manip = Manipulator(spec)
        try:
            failure = _plan((world, manip), TaskRequest("pick", object="red block"))
        finally:
            manip.close()
    assert failure.reason.kind is K.POSE_IN_COLLISION and failure.reason.touches == ("wall",)
    assert failure.what == "red block" and failure.code is ErrorCode.UNREACHABLE


def test_free_moves_from_or_to_a_pose_in_the_table(rig: tuple[World, Manipulator]) -> None:
    world, manip = rig
    home = list(manip.scene.robot.model.home)
    manip.scene.sync(world.state().objects, home, world.robot.gripper_width())
    sunk = _ik(manip, (0.4, 0.1, 0.0))
    to = manip.motion.connect(home, sunk)
    assert to.failure is K.GOAL_IN_COLLISION and "table" in to.touches and not to.path
    back = manip.motion.connect(sunk, home)
    assert back.failure is K.START_IN_COLLISION and "table" in back.touches
    assert back.reason("back home", "").kind is K.START_IN_COLLISION


def test_straight_moves_into_the_table_or_out_of_reach(rig: tuple[World, Manipulator]) -> None:
    world, manip = rig
    manip.scene.sync(world.state().objects, list(manip.scene.robot.model.home),
                     world.robot.gripper_width())
    above = _ik(manip, (0.4, 0.1, 0.3))
    down = manip.motion.cartesian(above, top_down((0.4, 0.1, -0.05), 90.0))
    assert down.failure is K.CARTESIAN_COLLISION and down.touches == ("table",)
    high = _ik(manip, (0.35, 0.0, 0.6))  # above the post
    away = manip.motion.cartesian(high, top_down((1.4, 0.0, 0.6), 90.0))
    assert away.failure is K.CARTESIAN_INCOMPLETE and not away.touches
    fine = manip.motion.cartesian(above, top_down((0.4, 0.1, 0.2), 90.0))
    assert fine.failure is None and len(fine.path) > 2


def test_no_path_found_spends_the_budget_and_is_a_motion_planning_failure(
        post_scene: SceneSpec, rig: tuple[World, Manipulator],
        caplog: pytest.LogCaptureFixture) -> None:
    world, _ = rig
    # The arm starts on the far side of the post: every pre-grasp needs RRTConnect, which is
    # given no budget at all, so each free move fails as a search that found no path.
    starved = Manipulator(post_scene, iterations=0)
    try:
        start = _ik(starved, (0.45, -0.32, 0.2))
        moves0 = len(starved.motion.stats.free_move_rrt)
        with caplog.at_level(logging.DEBUG, logger="marcer.manipulation"):
            failure = _plan((world, starved), TaskRequest("pick", object="red block"), start)
        rrt = starved.motion.stats.free_move_rrt[moves0:]
    finally:
        starved.close()
    assert failure.reason.kind is K.NO_PATH and failure.reason.object == "red block"
    assert failure.code is ErrorCode.MOTION_PLANNING_FAILED
    assert failure.sentence == sentence(ErrorCode.MOTION_PLANNING_FAILED, "red block")
    assert rrt == [True] * 3  # the budget: three failed searches, then no more tried
    rejected = [r.reason.kind for r in caplog.records if getattr(r, "reason", None)]
    assert rejected[:3] == [K.NO_PATH] * 3 and K.BUDGET_SPENT in rejected
    # Given time, the same pick plans: the failure was the search's, not the scene's.
    world_, manip = rig
    ok = manip.plan(TaskRequest("pick", object="red block"), world_.state(), start,
                    world_.robot.gripper_width())
    assert not isinstance(ok, TaskFailure), ok


def test_a_pick_logs_each_motion_plan_and_a_failure_its_kind(
        rig: tuple[World, Manipulator], caplog: pytest.LogCaptureFixture) -> None:
    world, manip = rig
    with caplog.at_level(logging.DEBUG, logger="marcer.manipulation"):
        manip.plan(TaskRequest("pick", object="far block"), world.state(),
                   world.robot.joint_positions(), world.robot.gripper_width())
        _plan(rig, TaskRequest("move_to", position=(1.5, 0.0, 0.3)))
    plans = [r for r in caplog.records if hasattr(r, "plan")]
    stages = [r.getMessage().split("'")[1] for r in plans]
    # The approach (checked first, backwards), the free move to the pre-grasp, the lift.
    assert {"move to far block", "lift far block"} <= set(stages), stages
    assert all(r.levelno == logging.DEBUG and "(far block)" in r.getMessage()
               and "waypoints in" in r.getMessage() for r in plans)
    failed = [r for r in caplog.records if r.levelno == logging.INFO]
    assert len(failed) == 1 and failed[0].reason.kind is K.NO_IK  # type: ignore[attr-defined]
    assert "NO_IK (UNREACHABLE) in 'move to (1.50, 0.00, 0.30)'" in failed[0].getMessage()


def test_the_same_free_move_plans_the_same_path_whatever_was_planned_before(
        rig: tuple[World, Manipulator]) -> None:
    world, manip = rig
    manip.scene.sync(world.state().objects, list(manip.scene.robot.model.home),
                     world.robot.gripper_width())
    left, right = _ik(manip, (0.45, 0.3, 0.25)), _ik(manip, (0.45, -0.3, 0.25))
    # Around the post: the straight joint line is blocked, so RRTConnect must search.
    first = manip.motion.connect(left, right)
    assert first.failure is None and first.detail == "RRTConnect"
    other = manip.motion.connect(right, _ik(manip, (0.6, 0.3, 0.3)))  # draws OMPL numbers too
    assert other.failure is None
    again = manip.motion.connect(left, right)
    assert again.path == first.path


def test_the_search_budget_counts_checks_not_seconds(caplog: pytest.LogCaptureFixture) -> None:
    # A slow machine gets the same number of checks: OMPL's solve(1.0) gave it fewer.
    slow = budget(3, cap_s=10.0)
    answers = []
    for _ in range(5):
        time.sleep(0.02)
        answers.append(slow.eval())
    assert answers == [False, False, False, True, True]
    # Only a stalled machine meets the wall-clock cap, and the log says the search was cut.
    stalled = budget(10**9, cap_s=0.01)
    time.sleep(0.02)
    with caplog.at_level(logging.WARNING, logger="marcer.manipulation"):
        assert stalled.eval() and stalled.eval()
    assert caplog.text.count("wall-clock cap") == 1


def test_an_object_seen_only_by_the_cameras_is_refused_not_planned_for(
        rig: tuple[World, Manipulator]) -> None:
    world, manip = rig
    state = world.state()
    # A track the cameras started (no scene entry): the planning scene has no body for it.
    extra = dataclasses.replace(state.objects["red block"], position=(0.6, 0.3, 0.025))
    state = dataclasses.replace(state, objects={**state.objects, "red block 2": extra})
    for request in (TaskRequest("pick", object="red block 2"),
                    TaskRequest("place", target="red block 2")):
        failure = manip.plan(request, state, world.robot.joint_positions(),
                             world.robot.gripper_width())
        assert isinstance(failure, Failure), failure
        assert failure.code is ErrorCode.NOT_GRASPABLE and failure.what == "red block 2"
