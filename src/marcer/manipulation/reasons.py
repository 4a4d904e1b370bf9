"""Why manipulation failed, as data: what failed (a kind), where (the stage) and which object.

Each kind carries a rank and the ErrorCode a task reports for it. When every alternative of
a task failed (every grasp, every spot), the reason reported is the highest-ranked one: a
free move OMPL could not plan says more than a pose that has no IK solution, because it
means the target itself was reachable. Kinds met only while executing carry no code of
their own: the task's code (GRASP_FAILED for a pick, PLACE_FAILED for a place) applies.
"""

from __future__ import annotations

import logging
from collections.abc import Iterable
from dataclasses import dataclass, field
from enum import Enum

from marcer.errors import ErrorCode, Failure

log = logging.getLogger("marcer.manipulation")


class FailureKind(Enum):
    """What failed, with its rank (higher: more telling) and the code a task reports."""

    # -- planning: generators and propagators --------------------------------------------
    NO_CANDIDATES = ("no candidates", 0, ErrorCode.UNREACHABLE)
    """A fallback container had nothing to try (no free patch to wipe, say)."""
    PATH_MISMATCH = ("path does not start where the arm is", 0, ErrorCode.UNREACHABLE)
    """A precomputed path was composed after the wrong stage (a task's own mistake)."""
    NO_IK = ("no IK solution", 1, ErrorCode.UNREACHABLE)
    """No joint configuration reaches the pose (a grasp, a set-down, a hand pose)."""
    POSE_IN_COLLISION = ("pose in collision", 2, ErrorCode.UNREACHABLE)
    """Every IK solution for the pose touches something."""
    CARTESIAN_INCOMPLETE = ("straight move incomplete", 3, ErrorCode.UNREACHABLE)
    """A straight move lost its IK solution, or the arm would jump between branches."""
    CARTESIAN_COLLISION = ("straight move in collision", 3, ErrorCode.UNREACHABLE)
    """A straight move would touch something on the way."""
    SCRIPTED_COLLISION = ("scripted move in collision", 3, ErrorCode.UNREACHABLE)
    """A fixed joint-space gesture (the wave) would touch something."""
    # -- planning: connectors (OMPL free moves) ------------------------------------------
    BUDGET_SPENT = ("gave up after repeated free-move failures", 4,
                    ErrorCode.MOTION_PLANNING_FAILED)
    """The task stopped trying candidates after several free moves failed."""
    START_IN_COLLISION = ("start of the free move in collision", 5,
                          ErrorCode.MOTION_PLANNING_FAILED)
    GOAL_IN_COLLISION = ("goal of the free move in collision", 5,
                         ErrorCode.MOTION_PLANNING_FAILED)
    NO_PATH = ("no collision-free path found", 5, ErrorCode.MOTION_PLANNING_FAILED)
    """RRTConnect found no path within its time limit (3 tries)."""
    # -- execution (the task's own code applies) -----------------------------------------
    GRASP_MISSED = ("grasp missed", 6, ErrorCode.GRASP_FAILED)
    """The hand closed on nothing, or on something other than the object."""
    OBJECT_SLIPPED = ("object slipped out of the hand", 6, None)
    UNEXPECTED_CONTACT = ("unexpected contact", 6, None)
    TRACKING_ERROR = ("joint tracking error", 6, None)
    """The arm could not follow the trajectory (caught, blocked)."""
    END_NOT_REACHED = ("the arm did not reach the end of a segment", 6, None)
    STOPPED = ("stopped", 6, ErrorCode.PREEMPTED)

    def __init__(self, label: str, rank: int, code: ErrorCode | None):
        self.label, self.rank, self._code = label, rank, code

    @property
    def free_move(self) -> bool:
        """Whether a connector (an OMPL free move) failed: what a connect budget counts."""
        return self in _FREE_MOVE

    def code(self, task_code: ErrorCode) -> ErrorCode:
        """The ErrorCode to report, given the task's own code for execution failures."""
        return self._code if self._code is not None else task_code


_FREE_MOVE = frozenset({FailureKind.START_IN_COLLISION, FailureKind.GOAL_IN_COLLISION,
                        FailureKind.NO_PATH})


@dataclass(frozen=True)
class Reason:
    """Why a stage failed: what (kind), where (the stage's label) and which object."""

    kind: FailureKind
    stage: str
    """The failed stage's label ("approach red block", "grasp top-0", "move to red block")."""
    object: str = ""
    """The object being handled ("" for a move of the bare arm)."""
    touches: tuple[str, ...] = ()
    """For collisions and contacts: what the robot or the held object would touch."""
    detail: str = ""
    """A short note for logs ("step 3/8", "0.214 rad")."""

    def __str__(self) -> str:
        text = f"{self.stage}: {self.kind.label}"
        if self.touches:
            text += f" with {', '.join(self.touches)}"
        return f"{text} ({self.detail})" if self.detail else text


def worst(reasons: Iterable[Reason]) -> Reason | None:
    """The most telling reason: the highest rank, the first of those ranked alike."""
    best: Reason | None = None
    for r in reasons:
        if best is None or r.kind.rank > best.kind.rank:
            best = r
    return best


@dataclass(frozen=True)
class TaskFailure(Failure):
    """A task that could not be planned or executed: the Failure and the reason behind it."""

    reason: Reason = field(kw_only=True)


def task_failure(reason: Reason, what: str, task_code: ErrorCode) -> TaskFailure:
    """The failure a task reports for a reason: the code follows from the reason's kind."""
    return TaskFailure(reason.kind.code(task_code), what, str(reason), reason=reason)


def log_failure(task: str, failure: Failure, when: str) -> None:
    """Log a task's failure at INFO: its code, and the kind, stage and object behind it.

    The record carries the reason (`record.reason`, None for a failed precondition).
    """
    if not isinstance(failure, TaskFailure):
        log.info("%s %s failed in %s: %s, %s", task, failure.what, when, failure.code.value,
                 failure.detail, extra={"reason": None})
        return
    r = failure.reason
    log.info("%s %s failed in %s: %s (%s) in '%s', object %s%s%s", task, failure.what, when,
             r.kind.name, failure.code.value, r.stage, r.object or "none",
             f", touching {', '.join(r.touches)}" if r.touches else "",
             f", {r.detail}" if r.detail else "", extra={"reason": r})
