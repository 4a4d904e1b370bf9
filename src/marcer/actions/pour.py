"""pour(target): pour the held container into another object. Task: manipulation/tasks/pour.py."""

from marcer.actions.spec import CONTAINER, HOLDING_CONTAINER, ActionSpec, Arg, Effect, declare

SPEC = declare(ActionSpec(
    name="pour", summary="pour the held container into a target",
    progress="Pouring into the {t}.", phrase="pour into {t}", args=(Arg("target", CONTAINER),),
    precondition=HOLDING_CONTAINER, effect=Effect.KEEPS_HOLD))
