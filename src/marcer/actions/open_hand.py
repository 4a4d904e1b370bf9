"""open_hand(): open the gripper, letting go. Task: manipulation/tasks/open_hand.py."""

from marcer.actions.spec import ActionSpec, Effect, declare

SPEC = declare(ActionSpec(
    name="open_hand", summary="open the gripper", progress="Opening my hand.",
    phrase="open my hand", effect=Effect.HAND_EMPTY))
