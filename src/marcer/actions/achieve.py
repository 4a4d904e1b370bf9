"""achieve(goal): plan a goal with PDDL, then carry out its steps (the dispatcher; no task)."""

from marcer.actions.spec import GOAL, ActionSpec, Arg, Effect, declare

SPEC = declare(ActionSpec(
    name="achieve", summary="plan and carry out a goal", progress="Working out how to do that.",
    phrase="make {t} true", args=(Arg("goal", GOAL),), effect=Effect.GOAL_HOLDS))
