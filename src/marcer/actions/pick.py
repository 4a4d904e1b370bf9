"""pick(obj): grasp an object and lift it. Task: manipulation/tasks/pick.py."""

from marcer.actions.spec import HAND_EMPTY, OBJECT, ActionSpec, Arg, Effect, declare

SPEC = declare(ActionSpec(
    name="pick", summary="pick up an object", progress="Picking up the {t}.",
    phrase="pick up {t}", args=(Arg("obj", OBJECT),), precondition=HAND_EMPTY,
    effect=Effect.HOLDS_TARGET))
