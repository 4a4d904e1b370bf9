"""close_hand(): close the gripper (it grasps nothing). Task: manipulation/tasks/close_hand.py."""

from marcer.actions.spec import ActionSpec, declare

SPEC = declare(ActionSpec(
    name="close_hand", summary="close the gripper", progress="Closing my hand.",
    phrase="close my hand"))
