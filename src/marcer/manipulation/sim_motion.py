"""SimMotion: the dispatcher's MotionPort served in this process by the simulated world.

Plans with a Manipulator on the belief (the scene graph's perceived poses, the robot's own
joint state) and executes each Solution with an Executor in the World, one step per tick.
This is the edge where the core meets the simulator; over ROS, the sim node serves it and
the dispatcher's node reaches it through `ros.parts.dispatcher.RemoteMotion`.
"""

from __future__ import annotations

from collections.abc import Callable

from marcer.actions import Action
from marcer.errors import Failure
from marcer.execution import ExecStatus
from marcer.manipulation.executor import Executor
from marcer.manipulation.manipulator import Manipulator
from marcer.manipulation.solution import Solution
from marcer.manipulation.tasks import TaskRequest
from marcer.scene.graph import SceneGraph, belief_state
from marcer.scene.state import WorldState
from marcer.sim.world import World


def task_request(action: Action) -> TaskRequest:
    """The Task Factory request for a primitive action: an argument that must name an object
    (what the hand acts on) is the request's object, any other its target."""
    arg = action.spec.target
    if arg is not None and arg.kind.object_only is not None:
        return TaskRequest(action.op, object=action.target)
    return TaskRequest(action.op, target=action.target, xy=action.xy)


def grasp_looks(solution: Solution) -> dict[int, str]:
    """Segment index → object, for each grasp: the approach that ends in it (the hand above
    the object, nothing in the way yet), else the grasp segment itself."""
    out = {}
    for e in solution.events:
        if e.kind != "attach":
            continue
        k = e.after_segment
        approach = [i for i in range(k + 1) if solution.segments[i].kind == "approach"]
        out[approach[-1] if approach else k] = e.object
    return out


class SimMotion:
    """The MotionPort over the simulated World: plans with a Manipulator, runs an Executor."""

    def __init__(self, world: World, manipulator: Manipulator):
        self.world, self.manipulator = world, manipulator
        self.executor: Executor | None = None
        self.last_solution: Solution | None = None
        """The plan being executed, for the UI's preview."""
        self.on_look: Callable[[str], None] | None = None
        """Called with an object's name as the hand reaches the start of its grasp approach
        and once it has set it down and retreated: where a close (wrist) look pays."""
        self._looks: dict[int, str] = {}

    def plan(self, action: Action, graph: SceneGraph) -> object | Failure:
        """Plan one action over the belief from the robot's current joint state."""
        return self.plan_state(action, belief_state(graph))

    def plan_state(self, action: Action, belief: WorldState) -> Solution | Failure:
        """Plan one action over a belief snapshot (how the ROS sim node is asked)."""
        robot = self.world.robot
        self.manipulator.set_held(self.holding())
        return self.manipulator.plan(task_request(action), belief, robot.joint_positions(),
                                     robot.gripper_width())

    def show(self, solution: object) -> None:
        """Make a planned Solution the one the UI previews, without running it."""
        assert isinstance(solution, Solution)
        self.last_solution = solution

    def start(self, solution: object) -> None:
        """Begin executing a Solution."""
        assert isinstance(solution, Solution)
        self.last_solution = solution
        self.executor = Executor(self.world, solution, held=self.manipulator.memory.held)
        self._looks = grasp_looks(solution)

    def step(self) -> ExecStatus:
        """One executor step; commit what the hand holds when it ends."""
        ex = self.executor
        if ex is None:
            return ExecStatus.FAILED
        status = ex.step()
        look = self._looks.pop(ex.report.segment, None)
        if look is not None and status is ExecStatus.RUNNING and self.on_look is not None:
            self.on_look(look)
        if status is ExecStatus.SUCCEEDED:
            assert self.last_solution is not None
            self.manipulator.commit(self.last_solution)
            placed = [e.object for e in self.last_solution.events if e.kind == "detach"]
            if placed and self.on_look is not None:
                self.on_look(placed[-1])
        elif status is not ExecStatus.RUNNING:
            self.manipulator.set_held(ex.report.holding)
        return status

    def failure(self) -> Failure | None:
        """Why the last execution failed."""
        return self.executor.report.failure if self.executor else None

    def preempt(self) -> None:
        """Stop the arm where it is, keeping the grip."""
        if self.executor is not None:
            self.executor.preempt()

    def holding(self) -> str | None:
        """What both fingers touch: the hand's own sense of what it holds."""
        both = self.world.touching(self.world.robot.finger_links[0]) & \
            self.world.touching(self.world.robot.finger_links[1])
        return min(both) if both else None

    def progress(self) -> float:
        """0..1 through the current plan."""
        return self.executor.progress if self.executor else 0.0

    def set_zone(self, zone: object) -> None:
        """Mirror a zone change into the planning copy."""
        self.manipulator.set_zone(zone)

    def remove_zone(self, name: str) -> None:
        """Drop a zone from the planning copy."""
        self.manipulator.scene.world.zones.pop(name, None)

    def close(self) -> None:
        """Release the planning copy."""
        self.manipulator.close()
