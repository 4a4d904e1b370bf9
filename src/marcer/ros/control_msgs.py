"""control_msgs' FollowJointTrajectory and GripperCommand actions, built at run time.

Debian ships actionlib but no control_msgs, so the two actions a real arm's controllers
speak (ros_control's joint_trajectory_controller and gripper_action_controller) are
generated here with genpy from the noetic .action text, the way actionlib's genaction
expands an action into its seven messages. Their md5sums equal the published ones (checked
in tests/ros/test_control_msgs.py), so these classes talk to real control_msgs peers.
"""

from __future__ import annotations

from functools import cache
from types import SimpleNamespace
from typing import Any

from marcer.ros.env import actionlib_msgs, std_msgs, trajectory_msgs

SEPARATOR = "\n" + "=" * 80 + "\n"

JOINT_TOLERANCE = """\
string name
float64 position
float64 velocity
float64 acceleration
"""
GRIPPER_COMMAND = """\
float64 position
float64 max_effort
"""
FOLLOW_JOINT_TRAJECTORY = """\
trajectory_msgs/JointTrajectory trajectory
JointTolerance[] path_tolerance
JointTolerance[] goal_tolerance
duration goal_time_tolerance
---
int32 error_code
int32 SUCCESSFUL = 0
int32 INVALID_GOAL = -1
int32 INVALID_JOINTS = -2
int32 OLD_HEADER_TIMESTAMP = -3
int32 PATH_TOLERANCE_VIOLATED = -4
int32 GOAL_TOLERANCE_VIOLATED = -5
string error_string
---
Header header
string[] joint_names
trajectory_msgs/JointTrajectoryPoint desired
trajectory_msgs/JointTrajectoryPoint actual
trajectory_msgs/JointTrajectoryPoint error
"""
_GRIPPER_STATE = """\
float64 position
float64 effort
bool stalled
bool reached_goal
"""
GRIPPER_COMMAND_ACTION = "GripperCommand command\n---\n" + _GRIPPER_STATE + "---\n" + _GRIPPER_STATE
"""Result and feedback alike: the gap between the fingers (m), the effort (N), whether the
gripper stalled (closed on something) and whether it reached the commanded gap."""

_OWN = {"control_msgs/JointTolerance": JOINT_TOLERANCE,
        "control_msgs/GripperCommand": GRIPPER_COMMAND}
"""control_msgs' plain messages the actions use."""
_INSTALLED = {"std_msgs/Header": std_msgs.Header,
              "actionlib_msgs/GoalID": actionlib_msgs.GoalID,
              "actionlib_msgs/GoalStatus": actionlib_msgs.GoalStatus,
              "trajectory_msgs/JointTrajectory": trajectory_msgs.JointTrajectory,
              "trajectory_msgs/JointTrajectoryPoint": trajectory_msgs.JointTrajectoryPoint}
"""Dependencies Debian has; their definitions come from the installed classes."""


def expand_action(name: str, text: str) -> dict[str, str]:
    """The seven message definitions of an action, as actionlib's genaction writes them."""
    goal, result, feedback = (part.strip("\n") + "\n" for part in text.split("\n---\n"))
    return {
        f"{name}Goal": goal, f"{name}Result": result, f"{name}Feedback": feedback,
        f"{name}ActionGoal": f"Header header\nactionlib_msgs/GoalID goal_id\n{name}Goal goal\n",
        f"{name}ActionResult": ("Header header\nactionlib_msgs/GoalStatus status\n"
                                f"{name}Result result\n"),
        f"{name}ActionFeedback": ("Header header\nactionlib_msgs/GoalStatus status\n"
                                  f"{name}Feedback feedback\n"),
        f"{name}Action": (f"{name}ActionGoal action_goal\n{name}ActionResult action_result\n"
                          f"{name}ActionFeedback action_feedback\n"),
    }


def _definitions() -> dict[str, str]:
    defs = dict(_OWN)
    for base, text in (("FollowJointTrajectory", FOLLOW_JOINT_TRAJECTORY),
                       ("GripperCommand", GRIPPER_COMMAND_ACTION)):
        for short, body in expand_action(base, text).items():
            defs[f"control_msgs/{short}"] = body
    return defs


def _installed_definitions() -> dict[str, str]:
    out: dict[str, str] = {}
    for name, cls in _INSTALLED.items():
        # _full_text: the type's own text, then each dependency after a MSG: header
        own, *deps = cls._full_text.split(SEPARATOR)
        out[name] = own
        for dep in deps:
            head, _, body = dep.partition("\n")
            out[head.removeprefix("MSG: ").strip()] = body
    return out


@cache
def messages() -> SimpleNamespace:
    """Every generated class by its short name (FollowJointTrajectoryAction, ...GoalStatus
    not included: that one is actionlib_msgs')."""
    import genpy.dynamic

    own = _definitions()
    known = {**_installed_definitions(), **own}
    cat = SEPARATOR.join(f"MSG: {name}\n{text}" for name, text in known.items())
    classes: dict[str, Any] = {}
    for name, text in own.items():
        generated = genpy.dynamic.generate_dynamic(name, text + SEPARATOR + cat)
        classes[name.split("/")[1]] = generated[name]
    return SimpleNamespace(**classes)


def follow_joint_trajectory() -> Any:
    """control_msgs/FollowJointTrajectoryAction (the action spec actionlib takes)."""
    return messages().FollowJointTrajectoryAction


def gripper_command() -> Any:
    """control_msgs/GripperCommandAction."""
    return messages().GripperCommandAction
