"""Tasks executed in physics: stacking, placing beside obstacles, unreachable objects,
missed grasps, preemption, and pour / wipe / wave without collisions."""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Iterator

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
from marcer.scene.layout import footprint_half_extents
from marcer.scene.spec import SceneSpec
from marcer.sim.world import World
from tests.manipulation.conftest import behind_wall, block, relations, scene


def _positions(world: World) -> dict[str, tuple[float, float, float]]:
    return {n: world.object_pose(n).position for n in world.objects}


@pytest.mark.slow
def test_stack_three_blocks_into_a_tower_that_stands() -> None:
    spec = scene([block("red block", (0.45, -0.2), yaw=20.0),
                  block("green block", (0.6, 0.0), yaw=-30.0, color="green"),
                  block("blue block", (0.45, 0.2), yaw=10.0, color="blue")])
    with World(spec) as world:
        manip = Manipulator(spec)
        for upper, lower in [("green block", "red block"), ("blue block", "green block")]:
            assert manip.run(world, TaskRequest("pick", object=upper)).ok
            assert manip.run(world, TaskRequest("place", target=lower)).ok
        assert manip.run(world, TaskRequest("ready")).ok
        world.settle(3.0)
        world.step(480)  # two more seconds: a tower that stands keeps standing
        rel = relations(world)
        assert rel.on("green block", "red block") and rel.on("blue block", "green block")
        assert rel.on("red block", "table")
        top = world.object_pose("blue block").position
        bottom = world.object_pose("red block").position
        assert math.dist(top[:2], bottom[:2]) < 0.015  # stacks stay centred
        assert top[2] == pytest.approx(0.125, abs=0.01)
        manip.close()


CEREAL = {"name": "cereal", "kind": "box", "color": "yellow", "size": [0.06, 0.16, 0.22],
          "on": "table", "at": [0.5, 0.05], "mass": 0.4}


def _gap_y(world: World) -> float:
    """The free gap (m) between the red block and the cereal box, across y."""
    red, cereal = world.object_pose("red block"), world.object_pose("cereal")
    return abs(red.position[1] - cereal.position[1]) - 0.08 - footprint_half_extents(
        (0.05, 0.05, 0.05), red.yaw_deg)[1]


@pytest.mark.slow
def test_place_beside_an_obstacle_without_touching_it() -> None:
    obstacle = CEREAL
    spec = scene([block("red block", (0.45, -0.25)), obstacle])
    with World(spec) as world:
        manip = Manipulator(spec)
        before = world.object_pose("cereal")
        assert manip.run(world, TaskRequest("pick", object="red block")).ok
        # Ask for the spot right against the obstacle: the task finds the nearest free one.
        placed = manip.run(world, TaskRequest("place", target="table", xy=(0.5, -0.06)))
        assert placed.ok, placed.failure
        assert placed.report and placed.report.max_penetration_mm == 0.0
        assert manip.run(world, TaskRequest("ready")).ok
        rel = relations(world)
        assert rel.on("red block", "table")
        after = world.object_pose("cereal")
        assert math.dist(before.position, after.position) < 0.001
        assert abs(before.yaw_deg - after.yaw_deg) < 0.5
        assert 0.0 < _gap_y(world) < 0.06  # beside it, and clear of it
        manip.close()


@pytest.fixture
def lifted() -> Iterator[tuple[World, Manipulator]]:
    """The red block picked up and held; a blue block stands elsewhere."""
    spec = scene([block("red block", (0.45, -0.25)),
                  block("blue block", (0.6, 0.2), color="blue")])
    with World(spec) as world:
        manip = Manipulator(spec)
        assert manip.run(world, TaskRequest("pick", object="red block")).ok
        yield world, manip
        manip.close()


def _believe_blue_at(rig: tuple[World, Manipulator], where: tuple[float, ...]) -> list[float]:
    """The planning copy synced with the blue block believed at `where`; the arm's q."""
    world, manip = rig
    state, q = world.state(), world.robot.joint_positions()
    blue = dataclasses.replace(state.objects["blue block"], position=where)
    manip.scene.sync({**state.objects, "blue block": blue}, q, world.robot.gripper_width(),
                     held="red block")
    return q


def test_the_planning_copy_sees_an_object_where_it_was_moved_to(
        lifted: tuple[World, Manipulator]) -> None:
    world, manip = lifted
    # Once checked where it stands, the blue block is believed inside the lifted red one:
    # the copy's boxes must follow it (a stale box once culled exactly this contact).
    state = world.state().objects
    assert manip.scene.valid(_believe_blue_at(lifted, state["blue block"].position),
                             margin_m=0.005)
    assert not manip.scene.valid(_believe_blue_at(lifted, state["red block"].position),
                                 margin_m=0.005)


@pytest.mark.slow
def test_object_behind_a_wall_is_refused_fast() -> None:
    spec = behind_wall()
    with World(spec) as world:
        manip = Manipulator(spec)
        t0 = time.perf_counter()
        result = manip.run(world, TaskRequest("pick", object="red block"))
        assert time.perf_counter() - t0 < 5.0
        assert result.report is None  # refused at planning: the arm never moved
        assert result.failure is not None
        assert result.failure.code in (ErrorCode.UNREACHABLE, ErrorCode.MOTION_PLANNING_FAILED)
        assert result.failure.what == "red block"
        manip.close()


@pytest.mark.slow
def test_a_missed_grasp_is_detected() -> None:
    spec = scene([block("red block", (0.5, -0.1))])
    with World(spec) as world:
        manip = Manipulator(spec)
        robot = world.robot
        plan = manip.plan(TaskRequest("pick", object="red block"), world.state(),
                          robot.joint_positions(), robot.gripper_width())
        assert isinstance(plan, Solution)
        approach = next(i for i, s in enumerate(plan.segments) if s.kind == "approach")
        ex = Executor(world, plan)
        moved = False
        while ex.step() is ExecStatus.RUNNING:
            world.step(1)
            if not moved and ex.report.segment == approach:
                world.teleport("red block", (0.5, 0.3, 0.025))  # a person takes it away
                moved = True
        assert moved
        assert ex.status is ExecStatus.FAILED
        assert isinstance(ex.report.failure, TaskFailure)
        assert ex.report.failure.code is ErrorCode.GRASP_FAILED
        assert ex.report.failure.reason.kind is FailureKind.GRASP_MISSED
        assert ex.report.failure.what == "red block"
        assert ex.report.holding is None
        manip.close()


@pytest.mark.slow
def test_preempt_stops_the_arm_and_keeps_holding() -> None:
    spec = scene([block("red block", (0.45, -0.2))])
    with World(spec) as world:
        manip = Manipulator(spec)
        assert manip.run(world, TaskRequest("pick", object="red block")).ok
        robot = world.robot
        plan = manip.plan(TaskRequest("place", target="table", xy=(0.45, 0.25)), world.state(),
                          robot.joint_positions(), robot.gripper_width())
        assert isinstance(plan, Solution)
        ex = Executor(world, plan)
        for _ in range(120):
            ex.step()
            world.step(1)
        ex.preempt()
        assert ex.status is ExecStatus.PREEMPTED and isinstance(ex.report.failure, TaskFailure)
        assert ex.report.failure.code is ErrorCode.PREEMPTED
        assert ex.report.failure.reason.kind is FailureKind.STOPPED
        assert ex.report.failure.reason.object == "red block"
        q_stop = robot.joint_positions()
        for _ in range(240):
            assert ex.step() is ExecStatus.PREEMPTED
            world.step(1)
        assert max(abs(a - b) for a, b in zip(q_stop, robot.joint_positions(), strict=True)) < 0.05
        assert relations(world).holding() == "red block"
        assert world.object_pose("red block").position[2] > 0.05
        manip.close()


def _run_all(spec: SceneSpec, requests: list[TaskRequest]) -> tuple[World, list[float]]:
    world = World(spec)
    manip = Manipulator(spec, seed=3)
    depths = []
    for req in requests:
        result = manip.run(world, req)
        assert result.ok, f"{req.type}: {result.failure}"
        assert result.report is not None
        depths.append(result.report.max_penetration_mm)
    manip.close()
    return world, depths


@pytest.mark.slow
def test_pour_wipe_and_wave_execute_without_collisions(kitchen: SceneSpec) -> None:
    world, depths = _run_all(kitchen, [
        TaskRequest("wave"),
        TaskRequest("pick", object="bottle"), TaskRequest("pour", object="glass"),
        TaskRequest("place", target="left table"),
        TaskRequest("pick", object="sponge"), TaskRequest("wipe", target="right table"),
        TaskRequest("place", target="right table"), TaskRequest("ready")])
    try:
        # The executor fails on any unexpected contact; the deepest overlap stays tiny.
        assert max(depths) <= 2.0
        rel = relations(world)
        assert rel.on("glass", "right table") and rel.on("mustard", "right table")
        assert rel.on("bottle", "left table") and rel.on("sponge", "right table")
        for name in ("cheezit", "pringles", "mustard", "glass"):
            assert rel.on(name, kitchen_support(name))
    finally:
        world.close()


def kitchen_support(name: str) -> str:
    """Where each untouched kitchen object starts."""
    return {"cheezit": "left table", "pringles": "left table", "mustard": "right table",
            "glass": "right table"}[name]
