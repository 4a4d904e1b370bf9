"""MARCER's Action Dispatcher: action lists in, planned / executed / verified motion out.

A state machine advanced once per System tick. For each action of the list in turn:
PLANNING (a motion plan from the manipulation node, up to 2 retries) → EXECUTING →
VERIFYING (a fresh perception must show the expected effect, the Baxter system's scene
check) → the next action. A goal (`achieve`) is first task-planned with PDDL into
primitive actions. On failure, RECOVERY: place again elsewhere if the object is still
held, re-plan a goal from the perceived state (at most 3 times), or go to the ready pose
and report; before each, the belief is refreshed (`DispatchPorts.refresh`: a careful look,
several frames), since the failure may have moved things. It knows nothing of the
simulator: motion (a MotionPort) and perception are ports given by system.py.
"""

from __future__ import annotations

import itertools
import logging
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Protocol

from marcer.actions import Action, Effect
from marcer.dispatch.feedback import Feedback, State
from marcer.errors import ErrorCode, Failure
from marcer.execution import ExecStatus
from marcer.planning.belief import goal_holds, literal_holds, planning_input
from marcer.planning.engines import DEFAULT_ENGINE
from marcer.planning.goals import Goal, Literal
from marcer.planning.planner import DEFAULT_TIMEOUT_S, PlanStep, plan_goal
from marcer.scene.graph import SceneGraph

log = logging.getLogger("marcer.dispatch")


class MotionPort(Protocol):
    """Motion planning and execution as the dispatcher uses them (SimMotion, RemoteMotion)."""

    def plan(self, action: Action, graph: SceneGraph) -> object | Failure:
        """A motion plan (opaque Solution) for an action over the belief, or a Failure."""

    def show(self, solution: object) -> None:
        """Offer a plan for preview before it runs (the UI draws it)."""

    def start(self, solution: object) -> None:
        """Begin executing a plan; progress comes from step()."""

    def step(self) -> ExecStatus:
        """Advance execution one tick and say where it stands."""

    def failure(self) -> Failure | None:
        """Why the last execution failed."""

    def preempt(self) -> None:
        """Stop safely at once, keeping hold of what is held."""

    def holding(self) -> str | None:
        """What the hand holds, by its own sensing."""

    def progress(self) -> float:
        """0..1 through the current plan."""


@dataclass
class DispatchPorts:
    """What system.py gives the dispatcher."""

    motion: MotionPort
    graph: SceneGraph
    perceive: Callable[[], None]
    """Take a fresh perception into the scene graph now."""
    publish: Callable[[Feedback], None]
    refresh: Callable[[str], None] | None = None
    """Look again with care after a failure concerning the named object ("" for none):
    several frames, and a close look at it where the perception mode has one, so that
    recovery and re-planning start from what is on the table now; None: one fresh
    perception."""
    engine: str = DEFAULT_ENGINE
    plan_timeout_s: float = DEFAULT_TIMEOUT_S
    """The task planner's time limit; past it the goal ends PLANNER_FAILED, nothing moved."""


@dataclass
class Job:
    """One action list being carried out."""

    id: int
    source: str
    pending: deque[Action]
    goal: Goal | None = None
    replans: int = 0
    total: int = 0
    done_count: int = 0
    failure: Failure | None = None
    """Set while recovering: the failure reported once the arm is back at the ready pose."""
    executed: list[Action] = field(default_factory=list)
    moved: bool = False
    """Whether any motion started: only then is there a ready pose to go back to."""


class ActionDispatcher:
    """Processes action lists sequentially; call step() once per tick."""

    def __init__(self, ports: DispatchPorts, *, plan_retries: int = 2, max_replans: int = 3,
                 pick_attempts: int = 2, settle_s: float = 0.4):
        self.ports = ports
        self.plan_retries, self.max_replans = plan_retries, max_replans
        self.pick_attempts, self.settle_s = pick_attempts, settle_s
        self._state = State.IDLE
        self.jobs: deque[Job] = deque()
        self.job: Job | None = None
        self.action: Action | None = None
        self._attempt = 0
        self._exec_attempts = 0
        self._timer = 0.0
        self._ids = itertools.count(1)
        self.log: list[Action] = []
        """Every primitive action that executed to the end, in order."""
        self.require_execute = False
        """Show each motion plan and wait for execute() before moving (MARCER's AR preview)."""
        self._planned: object | None = None
        self._held_at_start: str | None = None
        """What the hand held when the current action began to move (KEEPS_HOLD checks it)."""

    @property
    def state(self) -> State:
        """Where the state machine is (every change is logged at DEBUG)."""
        return self._state

    @state.setter
    def state(self, new: State) -> None:
        if new is not self._state:
            job = self.job.id if self.job else 0
            log.debug("job %d: %s -> %s %s", job, self._state, new, self._label(),
                      extra={"job": job, "state": new})
        self._state = new

    # -- inputs ---------------------------------------------------------------------------
    def submit(self, actions: list[Action], source: str = "command") -> int:
        """Queue an action list; returns its job id (reported back in Feedback.action)."""
        job = Job(next(self._ids), source, deque(actions), total=len(actions))
        self.jobs.append(job)
        log.info("job %d queued from %s: %s", job.id, source, "; ".join(map(str, actions)),
                 extra={"job": job.id})
        return job.id

    def execute(self) -> bool:
        """Start the motion plan that waits for approval; False if none waits."""
        if self.state is not State.AWAITING_EXECUTE or self._planned is None:
            return False
        solution, self._planned = self._planned, None
        self._start(solution)
        return True

    def stop(self) -> None:
        """Preempt: halt the arm safely now and drop everything queued."""
        if self.busy:
            log.info("stop: preempting job %d and dropping %d queued",
                     self.job.id if self.job else 0, len(self.jobs))
        self.jobs.clear()
        self._planned = None
        if self.state is State.EXECUTING:
            self.ports.motion.preempt()
        elif self.job is not None:
            self._finish(Failure(ErrorCode.PREEMPTED, self._label()))

    @property
    def busy(self) -> bool:
        """Whether an action list is running or queued."""
        return self.job is not None or bool(self.jobs)

    # -- the machine ----------------------------------------------------------------------
    def step(self, dt_s: float) -> None:
        """Advance the state machine by one tick of dt_s simulated seconds."""
        if self.job is None:
            if not self.jobs:
                return
            self.job = self.jobs.popleft()
            self._next_action()
        elif self.state is State.PLANNING:
            self._plan_motion()
        elif self.state is State.EXECUTING:
            self._execute()
        elif self.state is State.VERIFYING:
            self._timer -= dt_s
            if self._timer <= 0:
                self._verify()

    def _publish(self, state: State, *, error: ErrorCode | None = None, what: str = "",
                 message: str = "") -> None:
        self.state = state
        job = self.job
        progress = job.done_count / max(job.total, 1) if job else 0.0
        self.ports.publish(Feedback(state, self._label(), progress=progress, error=error,
                                    what=what, message=message, job=job.id if job else 0))

    def _label(self) -> str:
        return str(self.action) if self.action else ""

    def _next_action(self) -> None:
        job = self.job
        assert job is not None
        if not job.pending:
            self._end_of_list(job)
            return
        self.action = job.pending.popleft()
        self._attempt = 0
        if self.action.goal is not None:
            job.goal = self.action.goal
            self._plan_goal(job)
            return
        problem = self._unmet_precondition(self.action)
        if problem:
            log.info("job %d refuses %s: %s", job.id, self.action, _told(problem),
                     extra={"job": job.id, "code": problem.code})
            self._fail(problem)
            return
        self._publish(State.PLANNING, message=self.action.progress_sentence())

    def _end_of_list(self, job: Job) -> None:
        if job.failure is not None:
            self._finish(job.failure)
            return
        if job.goal is not None:
            self.ports.perceive()
            unmet = goal_holds(self.ports.graph, job.goal)
            if unmet is not None:
                self._replan_or_fail(Failure(ErrorCode.VERIFY_FAILED, str(unmet),
                                             f"after the plan, {unmet} does not hold"))
                return
        self._finish(None)

    def _finish(self, failure: Failure | None) -> None:
        job = self.job
        self.state = State.IDLE  # first, so its log line still names the job
        self.job, self.action = None, None
        job_id = job.id if job else 0
        if failure is None:
            log.info("job %d done", job_id, extra={"job": job_id})
            self.ports.publish(Feedback(State.IDLE, "", 1.0, message="Done.", done=True,
                                        job=job_id))
        else:
            log.info("job %d stops: %s", job_id, _told(failure),
                     extra={"job": job_id, "code": failure.code})
            self.ports.publish(Feedback.failed(State.IDLE, "", failure.code, failure.what,
                                               job_id))

    # -- goals ----------------------------------------------------------------------------
    def _plan_goal(self, job: Job) -> None:
        assert job.goal is not None
        self._publish(State.TASK_PLANNING,
                      message=Action("achieve", goal=job.goal).progress_sentence())
        plan = plan_goal(planning_input(self.ports.graph), job.goal, engine=self.ports.engine,
                         timeout_s=self.ports.plan_timeout_s)
        if plan.failure is not None:
            self._finish(plan.failure)
            return
        steps = [_primitive(s) for s in plan.steps]
        log.info("job %d: task plan of %d steps for %s: %s", job.id, len(steps), job.goal,
                 "; ".join(map(str, steps)), extra={"job": job.id})
        job.pending = deque(steps) + job.pending
        job.total = job.done_count + len(job.pending)
        self._next_action()

    def _replan_or_fail(self, failure: Failure) -> None:
        job = self.job
        assert job is not None
        if job.goal is not None and job.replans < self.max_replans:
            job.replans += 1
            log.info("job %d: replanning the goal from what is seen now (%d of %d) after %s",
                     job.id, job.replans, self.max_replans, _told(failure),
                     extra={"job": job.id, "code": failure.code})
            self._refresh(failure.what)
            job.pending = deque()
            self._plan_goal(job)
            return
        self._recover(failure)

    # -- one action -----------------------------------------------------------------------
    def _unmet_precondition(self, action: Action) -> Failure | None:
        """The action's hand precondition, checked on what the hand senses it holds."""
        held = self.ports.motion.holding()
        graph = self.ports.graph
        kind = graph.object(held).kind if held is not None and held in graph.objects() else None
        return action.spec.unmet(held, kind)

    def _plan_motion(self) -> None:
        assert self.action is not None
        result = self.ports.motion.plan(self.action, self.ports.graph)
        if isinstance(result, Failure):
            self._attempt += 1
            log.info("%s: no motion plan, attempt %d of %d: %s", self.action, self._attempt,
                     self.plan_retries + 1, _told(result), extra={"code": result.code})
            if self._attempt > self.plan_retries:
                self._fail(result)
            return
        if self.require_execute:
            self._planned = result
            self.ports.motion.show(result)
            self._publish(State.AWAITING_EXECUTE, message="Here is my plan. Press Execute to "
                                                          "go ahead.")
            return
        self._start(result)

    def _start(self, solution: object) -> None:
        assert self.action is not None and self.job is not None
        log.info("job %d executes %s", self.job.id, self.action, extra={"job": self.job.id})
        self.ports.motion.start(solution)
        self.job.moved = True
        self._held_at_start = self.ports.motion.holding()
        self._publish(State.EXECUTING, message=self.action.progress_sentence())

    def _execute(self) -> None:
        status = self.ports.motion.step()
        if status is ExecStatus.RUNNING:
            return
        if status is ExecStatus.PREEMPTED:
            self.jobs.clear()
            self._finish(Failure(ErrorCode.PREEMPTED, self._label()))
        elif status is ExecStatus.SUCCEEDED:
            self._timer = self.settle_s
            self._publish(State.VERIFYING)
        else:
            failure = self.ports.motion.failure() or Failure(ErrorCode.MOTION_PLANNING_FAILED,
                                                             self._label())
            self._fail(failure)

    def _verify(self) -> None:
        assert self.action is not None and self.job is not None
        self.ports.perceive()
        problem = self._effect_missing(self.action)
        if problem is not None:
            self._fail(problem)
            return
        self.log.append(self.action)
        self.job.executed.append(self.action)
        self.job.done_count += 1
        self._exec_attempts = 0
        self._next_action()

    def _effect_missing(self, action: Action) -> Failure | None:
        """The action's declared effect, checked on a fresh perception and the hand's sense."""
        graph, held = self.ports.graph, self.ports.motion.holding()
        effect, target = action.spec.effect, action.target or ""
        if effect is Effect.HOLDS_TARGET and (held != target or graph.held() != target):
            return Failure(ErrorCode.GRASP_FAILED, target,
                           f"after {action} the hand holds {held or 'nothing'}")
        if effect is Effect.ON_TARGET:
            obj = self._placed_object()
            if held is not None or obj is None:
                return Failure(ErrorCode.PLACE_FAILED, target, "still holding")
            if target and obj in graph.objects() and not _placed(graph, obj, target):
                return Failure(ErrorCode.VERIFY_FAILED, obj,
                               f"the {obj} is not on the {target} after placing")
        if effect is Effect.HAND_EMPTY and held is not None:
            return Failure(ErrorCode.VERIFY_FAILED, held, f"after {action} the hand holds {held}")
        was = self._held_at_start
        if effect is Effect.KEEPS_HOLD and was is not None and held != was:
            return Failure(ErrorCode.VERIFY_FAILED, was, f"the {was} left the hand during {action}")
        return None

    def _placed_object(self) -> str | None:
        """The object being placed: the target of the last executed action that took hold of it."""
        job = self.job
        assert job is not None
        picks = [a.target for a in job.executed if a.spec.effect is Effect.HOLDS_TARGET]
        return picks[-1] if picks else None

    # -- failures -------------------------------------------------------------------------
    def _refresh(self, what: str) -> None:
        """After a failure about `what`: the belief from a careful new look, not from before."""
        if self.ports.refresh is not None:
            self.ports.refresh(what)
        else:
            self.ports.perceive()

    def _fail(self, failure: Failure) -> None:
        job, action = self.job, self.action
        assert job is not None
        if job.moved:
            # Whatever went wrong may have moved things (a knocked block, a dropped one).
            self._refresh(failure.what)
        if failure.code is ErrorCode.ROBOT_FAULT:
            # A controller that faulted is not commanded again (no re-place, re-plan or
            # return to ready): on a real arm the person looks first and decides.
            log.warning("job %d ends on a controller fault, without recovery motion: %s",
                        job.id, _told(failure), extra={"job": job.id, "code": failure.code})
            self._finish(failure)
            return
        held = self.ports.motion.holding()
        effect = action.spec.effect if action is not None else Effect.NONE
        if effect is Effect.ON_TARGET and held is not None and \
                self._attempt < self.plan_retries and failure.code is not ErrorCode.VERIFY_FAILED:
            # Still holding it: try to place again, at another free spot.
            self._attempt += 1
            log.info("job %d recovers from %s: placing again elsewhere", job.id,
                     _told(failure), extra={"job": job.id, "code": failure.code})
            self._publish(State.RECOVERY, error=failure.code, what=failure.what)
            self.state = State.PLANNING
            return
        if effect is Effect.HOLDS_TARGET and failure.code is ErrorCode.GRASP_FAILED \
                and held is None and self._exec_attempts + 1 < self.pick_attempts:
            self._exec_attempts += 1
            log.info("job %d recovers from %s: looking again and picking again", job.id,
                     _told(failure), extra={"job": job.id, "code": failure.code})
            self._attempt = 0
            self._publish(State.RECOVERY, error=failure.code, what=failure.what)
            self.state = State.PLANNING
            return
        self._exec_attempts = 0
        if job.goal is not None and job.replans < self.max_replans and \
                failure.code is not ErrorCode.NO_PLAN and job.failure is None:
            self._replan_or_fail(failure)
            return
        self._recover(failure)

    def _recover(self, failure: Failure) -> None:
        job = self.job
        assert job is not None
        if job.failure is not None or not job.moved or (
                self.action is not None and self.action.op == "ready"):
            self._finish(job.failure or failure)
            return
        log.info("job %d recovers from %s: back to the ready pose", job.id, _told(failure),
                 extra={"job": job.id, "code": failure.code})
        self._publish(State.RECOVERY, error=failure.code, what=failure.what,
                      message="Going back to the ready pose.")
        job.failure = failure
        job.goal = None
        job.pending = deque([Action("ready")])
        self._next_action()


def _told(f: Failure) -> str:
    """A failure for the log: its code, what it concerns and its detail."""
    return " ".join(p for p in (f.code.value, f.what, f"({f.detail})" if f.detail else "") if p)


def _primitive(step: PlanStep) -> Action:
    """A task-plan step as a primitive action."""
    if step.action in ("pick-up", "unstack"):
        return Action("pick", step.thing)
    if step.action == "stack":
        return Action("place", step.target)
    slot = step.slot
    return Action("place", slot.support if slot else step.target, xy=slot.xy if slot else None)


def _placed(graph: SceneGraph, obj: str, target: str) -> bool:
    """Whether the belief has obj on a place or object, or inside a zone or area."""
    zone_like = target in graph.zones or (
        target in graph.regions and graph.regions[target].kind == "area")
    return literal_holds(graph, Literal("in" if zone_like else "on", (obj, target)))
