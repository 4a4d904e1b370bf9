"""ready(): go to the ready pose, holding whatever is held. Task: manipulation/tasks/ready.py."""

from marcer.actions.spec import ActionSpec, declare

SPEC = declare(ActionSpec(
    name="ready", summary="go to the ready pose", progress="Going to the ready pose.",
    phrase="go to the ready pose", gesture=True))
