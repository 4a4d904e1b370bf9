"""MTC-style stages: a builder that chains connectors, propagators and gripper actions.

A task composes stages in series (`Serial`) and tries alternatives in order
(`Fallbacks`, one per generated grasp or place candidate). Each stage extends the
plan under construction or returns a Reason (`reasons.py`); a fallback rolls the plan
back before trying the next alternative and, when none succeeds, reports the most
telling reason. Stages keep the planning copy in step with the plan. Every motion
planned is logged at DEBUG, every rejected alternative too.
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field

from marcer.manipulation.geometry import Transform
from marcer.manipulation.motion import MotionPlanner, PathResult
from marcer.manipulation.reasons import FailureKind, Reason, worst
from marcer.manipulation.scene import MARGIN_M, Attached, PlanningScene
from marcer.manipulation.solution import (
    HandEvent,
    Segment,
    SegmentKind,
    arm_segment,
    gripper_segment,
)

log = logging.getLogger("marcer.manipulation")

APPROACH_SPEED = 0.15
"""Fraction of joint speed limits used near objects (slow, as a careful robot moves)."""
FREE_SPEED = 0.5
MAX_CONNECT_FAILURES = 3
"""Free moves that may fail in one task before it stops trying further candidates."""
ESCAPE_UP_M = 0.05
"""How far the hand rises, straight up, out of a contact a stopped move left it in."""
ESCAPE_DEPTH_M = 0.01
"""The deepest overlap the hand rises out of; deeper than this it is stuck, and says so."""
TOUCH_M = 0.001
"""Nearer than this, the hand counts as touching (the free move's own fallback clearance)."""


@dataclass(frozen=True)
class Mark:
    """Where a plan under construction stood: to roll back to after a failed alternative."""

    segments: int
    events: int
    q: list[float]
    width_m: float
    attached: Attached | None
    poses: dict[int, tuple[tuple[float, ...], tuple[float, ...]]]


@dataclass
class PlanBuilder:
    """The plan under construction: segments, events, and where the arm and hand end up."""

    scene: PlanningScene
    motion: MotionPlanner
    q: list[float]
    width_m: float
    segments: list[Segment] = field(default_factory=list)
    events: list[HandEvent] = field(default_factory=list)
    attached: Attached | None = None
    subject: str = ""
    """The object the task concerns (a pick's object, a place's held one), for reasons and logs."""

    @property
    def handled(self) -> str:
        """The object a stage now moves or reaches for: the held one, else the subject."""
        return self.attached.name if self.attached is not None else self.subject

    @property
    def joint_names(self) -> list[str]:
        """Arm joint names of the robot model."""
        return list(self.scene.robot.model.arm_joints)

    @property
    def velocity_limits(self) -> tuple[float, ...]:
        """Arm joint velocity limits."""
        return self.scene.robot.model.velocity_limits

    def mark(self) -> Mark:
        """A snapshot to roll back to."""
        return Mark(len(self.segments), len(self.events), list(self.q), self.width_m,
                    self.attached, self.scene.object_poses())

    def restore(self, mark: Mark) -> None:
        """Roll the plan (and the planning copy, objects included) back to a snapshot."""
        del self.segments[mark.segments:]
        del self.events[mark.events:]
        self.q, self.width_m, self.attached = list(mark.q), mark.width_m, mark.attached
        self.scene.restore_poses(mark.poses)
        self.scene.attached = mark.attached
        self.scene.set_q(self.q, self.width_m)

    def add_arm(self, kind: SegmentKind, label: str, path: list[list[float]],
                speed: float, allowed: Sequence[str] = ()) -> None:
        """Append a timed arm segment and move the copy to its end."""
        if len(path) >= 2:
            self.segments.append(arm_segment(kind, label, self.joint_names, path,
                                             self.velocity_limits, speed_fraction=speed,
                                             allowed=list(allowed)))
        self.q = list(path[-1])
        self.scene.set_q(self.q, self.width_m)


class Stage:
    """One step of a task: extend the plan, or say why not."""

    name = "stage"

    def run(self, b: PlanBuilder) -> Reason | None:
        """Extend b; return None on success or the reason it failed."""
        raise NotImplementedError


class Serial(Stage):
    """Children in order; the first failure fails the whole."""

    name = "serial"

    def __init__(self, *children: Stage):
        if not children:
            raise ValueError("a Serial container needs at least one stage")
        self.children = children

    def run(self, b: PlanBuilder) -> Reason | None:
        """Run each child in turn."""
        for child in self.children:
            reason = child.run(b)
            if reason is not None:
                return reason
        return None


class Fallbacks(Stage):
    """Alternatives in order; the first that succeeds wins, the plan rolls back between."""

    name = "fallbacks"

    def __init__(self, alternatives: Iterable[Stage], *, label: str = "alternatives"):
        self.alternatives = alternatives
        self.label = label
        self.reasons: list[Reason] = []

    def run(self, b: PlanBuilder) -> Reason | None:
        """Try each alternative until one succeeds; else the most telling reason."""
        mark = b.mark()
        self.reasons = []
        for alt in self.alternatives:
            reason = alt.run(b)
            if reason is None:
                return None
            log.debug("rejected one of the %s: %s", self.label, reason, extra={"reason": reason})
            self.reasons.append(reason)
            b.restore(mark)
        return worst(self.reasons) or Reason(FailureKind.NO_CANDIDATES, self.label, b.handled)


class ConnectBudget:
    """How many free moves a task's alternatives may fail before the rest are not tried.

    A free move that OMPL cannot plan costs its full time limit; after a few, further
    grasps or spots of the same object rarely fare better.
    """

    def __init__(self, limit: int = MAX_CONNECT_FAILURES):
        self.limit, self.failures = limit, 0

    def refuse(self, stage: str, obj: str) -> Reason | None:
        """The reason not to try another alternative, once the budget is spent."""
        if self.failures < self.limit:
            return None
        return Reason(FailureKind.BUDGET_SPENT, stage, obj,
                      detail=f"{self.failures} free moves failed")

    def record(self, reason: Reason | None) -> Reason | None:
        """Count a failed free move; returns the reason unchanged."""
        if reason is not None and reason.kind.free_move:
            self.failures += 1
        return reason


def checked(result: PathResult, stage: str, obj: str) -> list[list[float]] | Reason:
    """A planner's path (logged at DEBUG), or the stage's reason for its failure."""
    if result.failure is not None:
        return result.reason(stage, obj)
    log.debug("planned '%s' (%s): %d waypoints in %.1f ms%s", stage, obj or "arm",
              len(result.path), result.seconds * 1000,
              f", {result.detail}" if result.detail else "", extra={"plan": result})
    return result.path


class Connect(Stage):
    """Connector: an OMPL free move from wherever the plan is to a goal configuration."""

    name = "connect"

    def __init__(self, goal: list[float], label: str):
        self.goal, self.label = goal, label

    def run(self, b: PlanBuilder) -> Reason | None:
        """Plan the free move (first rising out of a shallow contact, if it starts in one)."""
        result = b.motion.connect(b.q, self.goal)
        if result.failure is FailureKind.START_IN_COLLISION and _escape(b):
            result = b.motion.connect(b.q, self.goal)
        path = checked(result, self.label, b.handled)
        if isinstance(path, Reason):
            return path
        b.add_arm("free", self.label, path, FREE_SPEED)
        return None


def _escape(b: PlanBuilder) -> bool:
    """Rise straight up out of what the hand or held object touches, as MoveIt fixes a start
    state in collision: a move stopped on an unexpected contact must not strand the arm, with
    every later plan refused because it starts in that contact. Only shallow contacts, and
    only if the hand is clear of everything once up; the contact is allowed while it rises."""
    if b.scene.penetration_m(b.q) > ESCAPE_DEPTH_M:
        return False
    robot, held = b.scene.touching(b.q, TOUCH_M)
    b.scene.set_q(b.q, b.width_m)
    result = b.motion.cartesian(b.q, up(ESCAPE_UP_M)(b.scene.ee_pose()), margin_m=TOUCH_M,
                                ignore_robot=robot, ignore_held=held)
    if result.failure is not None or not b.scene.valid(result.path[-1], margin_m=TOUCH_M):
        return False
    names = sorted({b.scene.world.labels.get(x, "?") for x in robot | held})
    log.info("the %s starts touching %s: rising %.0f cm out of it first",
             b.handled or "hand", ", ".join(names), ESCAPE_UP_M * 100)
    b.add_arm("retreat", f"rise clear of {', '.join(names)}", result.path, APPROACH_SPEED,
              allowed=names)
    return True


class FollowPath(Stage):
    """Propagator: a precomputed, already checked joint path (an approach found by IK)."""

    name = "follow"

    def __init__(self, path: list[list[float]], kind: SegmentKind, label: str,
                 allowed: Sequence[str] = (), speed: float = APPROACH_SPEED):
        self.path, self.kind, self.label, self.allowed, self.speed = (
            path, kind, label, allowed, speed)

    def run(self, b: PlanBuilder) -> Reason | None:
        """Append the path if it starts where the plan is."""
        if max(abs(x - y) for x, y in zip(self.path[0], b.q, strict=True)) > 1e-3:
            return Reason(FailureKind.PATH_MISMATCH, self.label, b.handled)
        b.add_arm(self.kind, self.label, self.path, self.speed, self.allowed)
        return None


class Cartesian(Stage):
    """Propagator: a straight move of the grasp frame to a pose computed from the plan's end."""

    name = "cartesian"

    def __init__(self, target: Callable[[Transform], Transform], kind: SegmentKind, label: str,
                 *, allowed: Sequence[str] = (), ignore_robot: Sequence[str] = (),
                 ignore_held: Sequence[str] = (), margin_m: float = MARGIN_M,
                 speed: float = APPROACH_SPEED):
        self.target, self.kind, self.label = target, kind, label
        self.allowed, self.ignore_robot, self.ignore_held = allowed, ignore_robot, ignore_held
        self.margin_m, self.speed = margin_m, speed

    def run(self, b: PlanBuilder) -> Reason | None:
        """Move in a straight line, checked at every centimetre."""
        b.scene.set_q(b.q, b.width_m)
        goal = self.target(b.scene.ee_pose())
        path = checked(b.motion.cartesian(b.q, goal, margin_m=self.margin_m,
                                          ignore_robot=b.scene.bodies_of(self.ignore_robot),
                                          ignore_held=b.scene.bodies_of(self.ignore_held)),
                       self.label, b.handled)
        if isinstance(path, Reason):
            return path
        b.add_arm(self.kind, self.label, path, self.speed, self.allowed)
        return None


class Gripper(Stage):
    """Open or close the hand; closing on an object attaches it, opening detaches."""

    name = "gripper"

    def __init__(self, width_m: float, force_n: float, label: str, *, grasp: str | None = None,
                 min_width_m: float = 0.0, release: bool = False, allowed: Sequence[str] = ()):
        self.width_m, self.force_n, self.label = width_m, force_n, label
        self.grasp, self.min_width_m, self.release = grasp, min_width_m, release
        self.allowed = allowed

    def run(self, b: PlanBuilder) -> Reason | None:
        """Append the gripper action and the attach or detach event."""
        b.segments.append(gripper_segment(self.label, b.joint_names, b.q, self.width_m,
                                          self.force_n, grasp=self.grasp,
                                          min_width_m=self.min_width_m,
                                          allowed=list(self.allowed)))
        index = len(b.segments) - 1
        if self.grasp is not None:
            b.scene.set_q(b.q, self.min_width_m)
            b.scene.attach(self.grasp, self.min_width_m)
            b.attached = b.scene.attached
            b.width_m = self.min_width_m
            b.events.append(HandEvent("attach", self.grasp, index))
        elif self.release and b.attached is not None:
            b.events.append(HandEvent("detach", b.attached.name, index))
            b.scene.detach()
            b.attached = None
            b.width_m = self.width_m
            b.scene.set_q(b.q, self.width_m)
        else:
            b.width_m = self.width_m
        return None


def up(d_m: float) -> Callable[[Transform], Transform]:
    """A target function: the same pose raised by d_m."""
    return lambda pose: pose.translated((0.0, 0.0, d_m))


def along_approach(d_m: float) -> Callable[[Transform], Transform]:
    """A target function: the same pose moved d_m along the hand's approach axis (z)."""
    return lambda pose: pose.translated(pose.axis(2) * d_m)


def to(pose: Transform) -> Callable[[Transform], Transform]:
    """A target function: a fixed pose."""
    return lambda _: pose
