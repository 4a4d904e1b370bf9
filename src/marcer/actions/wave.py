"""wave(): wave at the person. Task: manipulation/tasks/wave.py."""

from marcer.actions.spec import ActionSpec, declare

SPEC = declare(ActionSpec(name="wave", summary="wave hello", progress="Waving.", phrase="wave",
                          gesture=True))
