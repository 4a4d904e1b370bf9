"""Task planning: a goal over the belief → a sequence of pick / place steps, or NO_PLAN."""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass, field

from marcer.errors import ErrorCode, Failure
from marcer.planning.engines import (
    DEFAULT_ENGINE,
    NO_CHOICE,
    EngineError,
    EngineFault,
    EngineResult,
    get_engine,
)
from marcer.planning.goals import Goal, Literal
from marcer.planning.problem import (
    GoalError,
    PlanningInput,
    Problem,
    Reachable,
    Slot,
    Thing,
    build_problem,
    domain_text,
)
from marcer.scene.layout import Layout

log = logging.getLogger("marcer.planning")

DEFAULT_TIMEOUT_S = 60.0
_FAULT_WORDS = {EngineFault.MISSING: "is not installed", EngineFault.CRASHED: "crashed",
                EngineFault.KILLED: "was stopped before it finished",
                EngineFault.OUT_OF_TIME: "ran out of time"}
"""How the spoken sentence names each engine fault."""


@dataclass(frozen=True)
class PlanStep:
    """One task-level action with scene names; a put-down names its slot."""

    action: str
    """pick-up | put-down | unstack | stack"""
    thing: str
    target: str
    """The object it is stacked on / unstacked from, or the region of its slot."""
    slot: Slot | None = None

    def to_json(self) -> list[str]:
        """["unstack", "blue block", "red block"] as in `marcer plan --json`."""
        return [self.action, self.thing, self.target]


@dataclass
class TaskPlan:
    """A plan for a goal, or the failure that explains why there is none."""

    goal: Goal
    engine: str
    steps: list[PlanStep] = field(default_factory=list)
    seconds: float = 0.0
    failure: Failure | None = None
    problem: Problem | None = None
    result: EngineResult | None = None
    """What the engine returned for the plan (which search ran, and why)."""

    def to_json(self) -> dict[str, object]:
        """The `marcer plan --json` object."""
        return {"goal": self.goal.to_json(), "engine": self.engine,
                "plan": [s.to_json() for s in self.steps], "length": len(self.steps),
                "seconds": round(self.seconds, 3),
                "error": self.failure.code.value if self.failure else None,
                "reason": self.failure.detail if self.failure else None,
                **(NO_CHOICE if self.result is None else self.result.choice_json())}


def input_from_layout(layout: Layout) -> PlanningInput:
    """The planner's input for a scene as its file describes it (objects at their start)."""
    things = {n: Thing(n, layout.objects[n].kind, p.position, p.yaw_deg, p.dims, p.support)
              for n, p in layout.placements.items()}
    return PlanningInput(things, None, dict(layout.regions), dict(layout.zones),
                         {k: v.boards for k, v in layout.shelves.items()})


def with_handempty(goal: Goal) -> Goal:
    """The goal, ending with the hand empty unless it asks for something to be held."""
    if any(lit.predicate in ("holding", "handempty") for lit in goal.literals):
        return goal
    return Goal((*goal.literals, Literal("handempty")))


def _steps(result: EngineResult, problem: Problem) -> list[PlanStep]:
    out = []
    for action, thing, target in (a[:3] for a in result.plan or []):
        slot = problem.slots.get(target)
        out.append(PlanStep(action, problem.scene_name(thing), problem.scene_name(target), slot))
    return out


def _solve(state: PlanningInput, goal: Goal, engine: str, timeout_s: float, spare: int,
           reachable: Reachable | None) -> tuple[EngineResult, Problem]:
    kw = {"reachable": reachable} if reachable is not None else {}
    problem = build_problem(state, goal, spare_slots=spare, **kw)
    return get_engine(engine).solve(domain_text(), problem.text, timeout_s), problem


def plan_goal(state: PlanningInput, goal: Goal, *, engine: str = DEFAULT_ENGINE,
              timeout_s: float = DEFAULT_TIMEOUT_S,
              reachable: Reachable | None = None) -> TaskPlan:
    """Plan a goal; NO_PLAN names the literal that cannot hold, engine failures are reported."""
    t0 = time.perf_counter()
    full = with_handempty(goal)
    plan = TaskPlan(goal, engine)
    try:
        # Few spare spots keep the search small; more are offered if the plan needs them.
        for spare in sorted({3, len(state.things)}):
            result, problem = _solve(state, full, engine, timeout_s, spare, reachable)
            if result.plan is not None:
                plan.steps, plan.problem = _steps(result, problem), problem
                plan.engine, plan.result = result.engine, result
                break
        else:
            culprit = _culprit(state, goal, engine, timeout_s, reachable)
            plan.failure = Failure(ErrorCode.NO_PLAN, culprit,
                                   f"no sequence of actions makes {culprit} true")
    except GoalError as exc:
        plan.failure = Failure(ErrorCode.NO_PLAN, exc.literal, str(exc))
    except EngineError as exc:
        plan.failure = Failure(ErrorCode.PLANNER_FAILED, _FAULT_WORDS[exc.fault], str(exc))
    plan.seconds = time.perf_counter() - t0
    if plan.failure is None:
        log.info("goal %s: %d steps from %s in %.2f s", goal, len(plan.steps), plan.engine,
                 plan.seconds)
    else:
        log.info("goal %s: %s %s after %.2f s (%s)", goal, plan.failure.code.value,
                 plan.failure.what, plan.seconds, plan.failure.detail,
                 extra={"code": plan.failure.code})
    return plan


def _culprit(state: PlanningInput, goal: Goal, engine: str, timeout_s: float,
             reachable: Reachable | None) -> str:
    """The first literal that cannot hold even alone, else the whole conjunction."""
    for lit in goal.literals:
        result, _ = _solve(state, with_handempty(Goal((lit,))), engine, timeout_s,
                           len(state.things), reachable)
        if result.plan is None:
            return str(lit)
    return str(goal)
