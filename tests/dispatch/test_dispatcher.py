"""The Action Dispatcher in closed loop with PDDL planning, OMPL motion and physics."""

from __future__ import annotations

import numpy as np
import pytest

from marcer import robots
from marcer.actions import Action
from marcer.config import Settings
from marcer.dispatch import State
from marcer.errors import ErrorCode
from marcer.planning.goals import parse_goal
from marcer.scenario.runner import Runner
from marcer.scenario.spec import load_scenario
from marcer.scene.spec import load_scene
from marcer.system import System
from tests.conftest import SCENARIOS, SCENES

# What the example scenarios say, as goals given in code (language has its own issue).
GOALS = {
    "hey fetch, put the green block on the blue block": "on(green block, blue block)",
    "now stack the yellow block on the green one": "on(yellow block, green block)",
    "stack the red block on the yellow block": "on(red block, yellow block)",
    "put the blue block on top of the red block and the green block on the blue block":
        "on(blue block, red block), on(green block, blue block)",
}


def _run_with_goals(name: str) -> list[tuple[int, bool, str]]:
    runner = Runner(load_scenario(SCENARIOS / name))
    results = []
    try:
        for step in runner.scenario.steps:
            if step.kind == "say":
                runner.system.achieve(parse_goal(GOALS[step.value]))
                assert runner.system.run_until_idle(300.0)
            else:
                r = runner.run_step(step)
                results.append((step.index, r.passed, r.detail))
    finally:
        runner.system.close()
    return results


@pytest.mark.slow
@pytest.mark.parametrize("name", ["stack_two.yaml", "unstack_and_rebuild.yaml"])
def test_example_scenarios_through_goals(name: str) -> None:
    results = _run_with_goals(name)
    assert results and all(ok for _, ok, _ in results), results


@pytest.fixture
def blocks() -> System:
    system = System(load_scene(SCENES / "blocks.yaml"))
    yield system  # type: ignore[misc]
    system.close()


@pytest.mark.parametrize(("scene", "goal", "what"), [
    ("blocks.yaml", "on(red block, red block)", "on(red block, red block)"),
    ("kitchen.yaml", "on(cheezit, glass)", "on(cheezit, glass)"),
])
def test_impossible_goal_is_no_plan_and_nothing_moves(scene: str, goal: str, what: str) -> None:
    system = System(load_scene(SCENES / scene))
    try:
        before = system.world.state()
        system.achieve(parse_goal(goal))
        assert system.run_until_idle(30.0)
        assert system.outcome.error is ErrorCode.NO_PLAN
        assert what in system.outcome.reply
        after = system.world.state()
        for name, obj in before.objects.items():
            assert np.allclose(obj.position, after.objects[name].position, atol=0.002)
        assert system.action_log == []
    finally:
        system.close()


def _tick_until(system: System, cond, limit_s: float = 60.0) -> None:  # type: ignore[no-untyped-def]
    end = system.clock.sim_s + limit_s
    while not cond():
        assert system.clock.sim_s < end, "condition never came"
        system.tick()


@pytest.mark.slow
def test_knocked_off_block_is_noticed_and_the_goal_replanned(blocks: System) -> None:
    blocks.achieve(parse_goal("on(blue block, yellow block), on(red block, blue block)"))
    # Wait until the blue block sits on the yellow one, then a person knocks it off.
    rel = blocks.relations
    _tick_until(blocks, lambda: blocks.action_log[-1:] == [("place", "green block")]
                or rel().on("blue block", "yellow block") and blocks.dispatcher.state
                is State.PLANNING)
    blocks.world.teleport("blue block", (0.40, 0.25, 0.0255))
    assert blocks.run_until_idle(300.0)
    r = blocks.relations()
    assert r.on("blue block", "yellow block") and r.on("red block", "blue block")
    assert blocks.outcome.error is None
    assert any(f.error is ErrorCode.VERIFY_FAILED or f.state is State.TASK_PLANNING
               for f in blocks.feedback[3:])


@pytest.mark.slow
def test_grasp_failing_twice_ends_at_ready_with_nothing_held(blocks: System) -> None:
    blocks.do([Action("pick", "blue block")])
    spots = iter([(0.40, 0.25, 0.0255), (0.62, -0.05, 0.0255)])
    for _ in range(2):
        _tick_until(blocks, lambda: blocks.dispatcher.state is State.EXECUTING
                    and blocks.motion.progress() > 0.25)
        blocks.world.teleport("blue block", next(spots))
        _tick_until(blocks, lambda: blocks.dispatcher.state is not State.EXECUTING)
    assert blocks.run_until_idle(120.0)
    assert blocks.outcome.error is ErrorCode.GRASP_FAILED
    assert blocks.relations().holding() is None and blocks.motion.holding() is None
    home = robots.get("panda").home
    assert np.allclose(blocks.world.robot.joint_positions(), home, atol=0.05)


@pytest.mark.slow
def test_preemption_stops_the_arm_within_half_a_second(blocks: System) -> None:
    blocks.do([Action("pick", "blue block"), Action("place", "table")])
    _tick_until(blocks, lambda: blocks.dispatcher.state is State.EXECUTING
                and blocks.motion.progress() > 0.2)
    blocks.stop()
    t0 = blocks.clock.sim_s
    _tick_until(blocks, lambda: max(abs(v) for v in blocks.world.robot.joint_velocities())
                < 0.02, limit_s=0.5)
    assert blocks.clock.sim_s - t0 <= 0.5
    assert blocks.run_until_idle(10.0)
    assert blocks.outcome.error is ErrorCode.PREEMPTED
    assert not blocks.dispatcher.busy


def test_constraints_are_checked_before_execution(blocks: System) -> None:
    blocks.do([Action("place", "table")])
    assert blocks.run_until_idle(30.0)
    # place's hand precondition: the spec's one code (the dispatcher said PLACE_FAILED before).
    assert blocks.outcome.error is ErrorCode.NOT_HOLDING
    assert blocks.action_log == []


def test_required_execute_holds_the_plan_until_approved(blocks: System) -> None:
    from marcer.events import Execute, RequireExecute

    blocks.submit(RequireExecute(True))
    blocks.do([Action("pick", "blue block")])
    _tick_until(blocks, lambda: blocks.dispatcher.state is State.AWAITING_EXECUTE)
    start = list(blocks.world.robot.joint_positions())
    blocks.advance(2.0)  # the plan is shown, and nothing moves
    assert np.allclose(blocks.world.robot.joint_positions(), start, atol=1e-3)
    assert blocks.motion.last_solution is not None  # what the UI previews
    blocks.submit(Execute())
    assert blocks.run_until_idle(60.0)
    assert blocks.outcome.error is None and blocks.relations().holding() == "blue block"


@pytest.mark.slow
def test_knocked_off_block_is_noticed_by_the_camera_and_the_goal_reached() -> None:
    """With RGB-D only: a person takes a stacked block off mid-task. The camera sees its
    place empty, the belief drops it there and finds it where it lies, the goal is
    re-planned from that and reached, checked in physics."""
    system = System(load_scene(SCENES / "blocks.yaml"), Settings().merged(perception="rgbd"))
    try:
        system.achieve(parse_goal("on(blue block, yellow block), on(red block, blue block)"))
        # Once the blue block stands on the yellow one and the red block is being fetched,
        # the person moves the blue block away across the table.
        _tick_until(system, lambda: system.relations().on("blue block", "yellow block")
                    and system.dispatcher.state is State.EXECUTING
                    and system.dispatcher.action == Action("pick", "red block"), 200.0)
        system.world.teleport("blue block", (0.40, 0.25, 0.0255))
        assert system.run_until_idle(400.0)
        r = system.relations()
        assert r.on("blue block", "yellow block") and r.on("red block", "blue block"), (
            r.support_of("blue block"), r.support_of("red block"))
        assert system.outcome.error is None, system.outcome.reply
        # Noticed: the goal was planned again after the first plan's steps.
        assert sum(f.state is State.TASK_PLANNING for f in system.feedback) >= 2
        # The belief agrees with the table.
        for name in ("blue block", "red block", "yellow block"):
            truth = system.world.state().objects[name].position
            assert np.linalg.norm(np.subtract(system.graph.object(name).position, truth)) < 0.01
    finally:
        system.close()
