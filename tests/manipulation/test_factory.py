"""The Task Factory: its registry, composition checks, and a smoke test of every task type."""

from __future__ import annotations

import pytest

from marcer.actions import pick, specs
from marcer.errors import ErrorCode, Failure
from marcer.manipulation import DONE, Manipulator, Solution, TaskBase, TaskFactory, TaskRequest
from marcer.manipulation.stages import Serial
from marcer.scene.spec import SceneSpec
from marcer.sim.world import World

ALL_TASKS = ["close_hand", "move_to", "open_hand", "pick", "place", "pour", "ready", "wave",
             "wipe"]


def test_every_task_type_is_registered() -> None:
    assert TaskFactory.types() == ALL_TASKS
    # Every action type but goal planning (the dispatcher's) is carried out by a task.
    assert sorted(s.name for s in specs() if not s.plans_goal) == ALL_TASKS
    for name in ALL_TASKS:
        task = TaskFactory.create(name)
        assert isinstance(task, TaskBase) and task.type == name


def test_factory_refuses_duplicates_and_names_known_types() -> None:
    with pytest.raises(ValueError, match="already registered"):
        @TaskFactory.register(pick.SPEC)
        class Again(TaskBase):
            pass
    with pytest.raises(KeyError, match="known: close_hand"):
        TaskFactory.create("juggle")


def test_an_empty_composition_fails_at_construction() -> None:
    with pytest.raises(ValueError, match="at least one stage"):
        Serial()


# What each task needs in the hand first, and its request (kitchen scene).
SMOKE: dict[str, tuple[str | None, TaskRequest]] = {
    "pick": (None, TaskRequest("pick", object="cheezit")),
    "place": ("cheezit", TaskRequest("place", target="right table")),
    "pour": ("bottle", TaskRequest("pour", object="glass")),
    "wipe": ("sponge", TaskRequest("wipe", target="right table")),
    "wave": (None, TaskRequest("wave")),
    "open_hand": (None, TaskRequest("open_hand")),
    "close_hand": (None, TaskRequest("close_hand")),
    "move_to": (None, TaskRequest("move_to", position=(0.4, 0.0, 0.3))),
    "ready": (None, TaskRequest("ready")),
}


@pytest.mark.slow
@pytest.mark.parametrize("name", ALL_TASKS)
def test_every_registered_task_plans_a_valid_solution(kitchen: SceneSpec, name: str) -> None:
    first, request = SMOKE[name]
    with World(kitchen) as world:
        manip = Manipulator(kitchen, seed=1)
        if first is not None:
            assert manip.run(world, TaskRequest("pick", object=first)).ok
        robot = world.robot
        plan = manip.plan(request, world.state(), robot.joint_positions(), robot.gripper_width())
        manip.close()
    assert isinstance(plan, Solution), plan
    assert plan.task == name and plan.segments
    limits = robot.model.velocity_limits
    for seg in plan.segments:
        for a, b, ta, tb in zip(seg.positions, seg.positions[1:], seg.times, seg.times[1:],
                                strict=False):
            assert tb > ta
            assert all(abs(y - x) / (tb - ta) <= v * 1.001
                       for x, y, v in zip(a, b, limits, strict=True))
    Solution.from_json(plan.to_json())


def test_done_resets_task_state_and_unknown_types_are_failures(kitchen: SceneSpec) -> None:
    with World(kitchen, settle_s=0.0) as world:
        manip = Manipulator(kitchen)
        manip.set_held("cheezit")
        args = (world.state(), world.robot.joint_positions(), world.robot.gripper_width())
        done = manip.plan(TaskRequest(DONE), *args)
        assert isinstance(done, Solution) and not done.segments
        assert manip.memory.held is None
        bad = manip.plan(TaskRequest("juggle"), *args)
        assert isinstance(bad, Failure) and bad.code is ErrorCode.NOT_UNDERSTOOD
        nothing = manip.plan(TaskRequest("place", target="right table"), *args)
        # place's hand precondition has one code everywhere (was PLACE_FAILED in this task).
        assert isinstance(nothing, Failure) and nothing.code is ErrorCode.NOT_HOLDING
        unknown = manip.plan(TaskRequest("pick", object="unicorn"), *args)
        assert isinstance(unknown, Failure) and unknown.code is ErrorCode.UNKNOWN_OBJECT
        manip.close()
