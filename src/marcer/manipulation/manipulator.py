"""The Manipulator: task requests planned on one planning copy, with the task memory.

It hosts MARCER's Task Factory: `plan(request, state, q, width)` takes perceived object
poses and the robot's joint readings and returns a Solution or a Failure; whoever runs
the Solution (SimMotion, a test, a benchmark) calls `commit()` once it succeeded, or
`set_held()` after a failure; a DONE request resets. It never touches the simulator
except in `run`, the plan-and-execute shortcut for tests and benchmarks.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

from marcer.errors import ErrorCode, Failure
from marcer.execution import ExecStatus
from marcer.manipulation.executor import ExecReport, execute
from marcer.manipulation.motion import RRT_ITERATIONS, WALL_CAP_S, MotionPlanner
from marcer.manipulation.scene import PlanningScene
from marcer.manipulation.solution import Solution
from marcer.manipulation.tasks.base import TaskContext, TaskFactory, TaskRequest, TaskState
from marcer.scene.layout import Layout
from marcer.scene.spec import SceneSpec
from marcer.scene.state import WorldState
from marcer.sim.world import World

log = logging.getLogger("marcer.manipulation")

DONE = "DONE"


@dataclass
class TaskRun:
    """A request planned and executed: the plan (or why not) and what execution reported."""

    plan: Solution | Failure
    report: ExecReport | None = None

    @property
    def ok(self) -> bool:
        """Whether it was planned and executed to the end."""
        return self.report is not None and self.report.status is ExecStatus.SUCCEEDED

    @property
    def failure(self) -> Failure | None:
        """Why it did not succeed, if it did not."""
        if isinstance(self.plan, Failure):
            return self.plan
        return self.report.failure if self.report else None


class Manipulator:
    """Plans manipulation tasks on a planning copy of the scene; never touches the sim."""

    def __init__(self, spec: SceneSpec, layout: Layout | None = None, *, seed: int = 0,
                 timeout_s: float = WALL_CAP_S, iterations: int = RRT_ITERATIONS):
        self.scene = PlanningScene(spec, layout)
        self.layout = self.scene.layout
        self.motion = MotionPlanner(self.scene, timeout_s=timeout_s, seed=seed,
                                    iterations=iterations)
        self.memory = TaskState()

    def plan(self, request: TaskRequest, state: WorldState, q: list[float],
             width_m: float) -> Solution | Failure:
        """Plan one request from a state snapshot; a Solution or a Failure with a reason."""
        if request.type == DONE:
            self.reset()
            return Solution(task=DONE, target="", segments=[])
        try:
            task = TaskFactory.create(request.type)
        except KeyError as exc:
            return Failure(ErrorCode.NOT_UNDERSTOOD, request.type, str(exc))
        unmodelled = [n for n in (request.object, request.target)
                      if n and n in state.objects and n not in self.scene.world.objects]
        if unmodelled:
            # Found by the cameras only (not in the scene file): planning has no body for it.
            log.info("%s refused: %s is seen but not in the planning scene", request.type,
                     unmodelled[0])
            return Failure(ErrorCode.NOT_GRASPABLE, unmodelled[0],
                           "seen by perception only; the planning scene has no model of it")
        held = self.memory.held if self.memory.held in state.objects else None
        self.memory.held = held
        self.scene.sync(state.objects, q, width_m, held=held)
        ctx = TaskContext(self.scene, self.motion, self.layout, state, list(q), width_m,
                          self.memory)
        return task.plan(ctx, request)

    def run(self, world: World, request: TaskRequest) -> TaskRun:
        """Plan from the world's true state and execute to the end (tests, benchmarks, scripts)."""
        robot = world.robot
        plan = self.plan(request, world.state(), robot.joint_positions(), robot.gripper_width())
        if isinstance(plan, Failure):
            return TaskRun(plan)
        report = execute(world, plan, held=self.memory.held)
        if report.status is ExecStatus.SUCCEEDED:
            self.commit(plan)
        else:
            self.set_held(report.holding)
        return TaskRun(plan, report)

    def commit(self, solution: Solution) -> None:
        """Record the effect of a solution that executed successfully (what the hand holds)."""
        self.memory.held = solution.held_after(self.memory.held)

    def set_held(self, name: str | None) -> None:
        """Tell planning what the hand holds (after a failure, from the executor's report)."""
        self.memory.held = name

    def reset(self) -> None:
        """Forget all task state (a DONE request)."""
        self.memory = TaskState()

    def set_zone(self, zone: object) -> None:
        """Mirror a zone change into the planning copy (zones are targets for place)."""
        from marcer.scene.layout import ZoneBox

        assert isinstance(zone, ZoneBox)
        self.scene.world.zones[zone.name] = zone

    def close(self) -> None:
        """Release the planning copy."""
        self.scene.close()
