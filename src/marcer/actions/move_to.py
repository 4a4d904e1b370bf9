"""move_to(x): move the hand to a named pose or place. Task: manipulation/tasks/move_to.py."""

from marcer.actions.spec import POSE, ActionSpec, Arg, declare

SPEC = declare(ActionSpec(
    name="move_to", summary="move the hand to a named pose or place", progress="Moving to the {t}.",
    phrase="move to {t}", args=(Arg("x", POSE),)))
