"""TaskBase, the request and context every task receives, and the TaskFactory registry.

Task types map to classes as in MARCER's Task Factory: each task class registers with the
action type it carries out (`@TaskFactory.register(pick.SPEC)`), and
`TaskFactory.create(name)` gives a fresh task. A task reads the context (planning copy,
perceived objects, what the hand holds) and returns a Solution, or a Failure naming the
object or place (a TaskFailure, with its typed reason, when a stage failed). Each outcome
is logged.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import ClassVar, Literal, TypeVar

from marcer.actions import ActionSpec
from marcer.errors import ErrorCode, Failure
from marcer.manipulation.motion import MotionPlanner
from marcer.manipulation.reasons import Reason, TaskFailure, log_failure, task_failure
from marcer.manipulation.scene import PlanningScene
from marcer.manipulation.solution import SceneInfo, Solution
from marcer.manipulation.stages import PlanBuilder
from marcer.registry import Registry
from marcer.scene.layout import Layout
from marcer.scene.state import ObjectState, WorldState

log = logging.getLogger("marcer.manipulation")

GraspPreference = Literal["auto", "top", "side"]


@dataclass(frozen=True)
class TaskRequest:
    """What to do: a task type and its arguments."""

    type: str
    """A registered task type (the name of the action type it carries out), or DONE (reset
    all task state)."""
    object: str | None = None
    """The object to pick, or the container to pour into."""
    target: str | None = None
    """Where to place or wipe: a surface, board, shelf, area, zone or object."""
    xy: tuple[float, float] | None = None
    """A requested spot (m, world frame) for place; the nearest free spot is used."""
    position: tuple[float, float, float] | None = None
    """A grasp-frame position for move_to (m, world frame)."""
    yaw_deg: float | None = None
    """Hand yaw for move_to (top-down), or the held object's yaw for place."""
    grasp: GraspPreference = "auto"


@dataclass
class TaskState:
    """What tasks remember between requests (reset by DONE)."""

    held: str | None = None
    """The object in the hand, as far as planning knows."""


@dataclass
class TaskContext:
    """Everything a task plans with."""

    scene: PlanningScene
    motion: MotionPlanner
    layout: Layout
    state: WorldState
    """Perceived (or true) object poses, synced into the planning copy."""
    q: list[float]
    width_m: float
    memory: TaskState
    builder: PlanBuilder = field(init=False)

    def __post_init__(self) -> None:
        self.builder = PlanBuilder(self.scene, self.motion, list(self.q), self.width_m,
                                   attached=self.scene.attached)

    @property
    def objects(self) -> Mapping[str, ObjectState]:
        """Object states by name."""
        return self.state.objects


class TaskBase:
    """A manipulation task: implement `build` (stages into the builder); `plan` wraps it.

    `plan` first checks the action type's hand precondition (its spec's one code), so
    `build` may assume it holds.
    """

    spec: ClassVar[ActionSpec]
    """The action type this task carries out (set by `TaskFactory.register`)."""
    type: ClassVar[str] = ""
    failure_code: ClassVar[ErrorCode] = ErrorCode.MOTION_PLANNING_FAILED
    """Code reported when execution of this task's solution goes wrong."""

    def plan(self, ctx: TaskContext, request: TaskRequest) -> Solution | Failure:
        """Plan the task from the context's state; a Solution or a Failure (never raises)."""
        held = ctx.builder.attached.name if ctx.builder.attached is not None else None
        unmet = self.spec.unmet(held, ctx.objects[held].kind if held is not None else None)
        if unmet is not None:
            log_failure(self.type, unmet, "the precondition check")
            return unmet
        t0 = time.perf_counter()
        checks0 = ctx.scene.checks
        moves0 = len(ctx.motion.stats.free_move_seconds)
        ctx.builder.subject = request.object or held or ""
        result = self.build(ctx, request)
        if isinstance(result, Failure):
            log_failure(self.type, result, "planning")
            return result
        b = ctx.builder
        solution = Solution(
            task=self.type, target=result, segments=list(b.segments), events=list(b.events),
            scene=scene_info(ctx), failure_code=self.failure_code,
            planning_seconds=time.perf_counter() - t0,
            free_move_seconds=list(ctx.motion.stats.free_move_seconds[moves0:]),
            free_move_rrt=list(ctx.motion.stats.free_move_rrt[moves0:]),
            collision_checks=ctx.scene.checks - checks0)
        log.debug("planned %s %s: %d segments, %.1f s of motion, in %.0f ms", self.type,
                  result, len(solution.segments), solution.duration_s,
                  solution.planning_seconds * 1000)
        return solution

    def build(self, ctx: TaskContext, request: TaskRequest) -> str | Failure:
        """Add the task's stages to ctx.builder; return what it concerns, or a Failure."""
        raise NotImplementedError

    def failed(self, reason: Reason, what: str) -> TaskFailure:
        """The failure to report for a stage's reason (its code follows from the kind)."""
        return task_failure(reason, what, self.failure_code)


def scene_info(ctx: TaskContext) -> SceneInfo:
    """Object and surface poses for drawing a plan."""
    objects = {n: [*o.position, *o.orientation] for n, o in ctx.objects.items()}
    surfaces = {n: [r.center[0], r.center[1], r.size[0], r.size[1], r.top]
                for n, r in ctx.layout.regions.items()}
    return SceneInfo(objects, surfaces)


T = TypeVar("T", bound=type[TaskBase])


class TaskFactory:
    """Registry of task types; refuses duplicates; creates fresh task objects."""

    _tasks: ClassVar[Registry[type[TaskBase]]] = Registry("task type")

    @classmethod
    def register(cls, spec: ActionSpec) -> Callable[[T], T]:
        """Class decorator: register a task class as the one that carries out an action type."""
        def deco(task_cls: T) -> T:
            cls._tasks.add(spec.name, task_cls)
            task_cls.spec = spec
            task_cls.type = spec.name
            return task_cls
        return deco

    @classmethod
    def create(cls, name: str) -> TaskBase:
        """A new task of a registered type, or a KeyError naming the known ones."""
        return cls._tasks.get(name)()

    @classmethod
    def types(cls) -> list[str]:
        """Registered task types (for the CLI and the UI)."""
        return cls._tasks.names()
