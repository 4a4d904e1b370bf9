"""Every topic and service name the nodes use, in one place (documented in docs/ros.md)."""

from __future__ import annotations

from dataclasses import dataclass

# speech ⇄ language
USER_INPUT = "/user_input/speech"
USER_OUTPUT = "/user_output/speech"
# rule generator (language): drafts and their approval
GENERATOR_STATE = "/rule_generator/state"
GENERATOR_APPROVE = "/rule_generator/approve"
# rule monitor
RULES = "/rule_monitor/rules"
RULE_EVENTS = "/rule_monitor/events"
RULE_SERVICES = ("add", "remove", "enable", "disable", "rename", "reorder", "list", "cancel")
"""Each is the service /rule_monitor/<name>."""
# action dispatcher: an actionlib-like goal / cancel / feedback / result / state interface
DISPATCH_GOAL = "/action_dispatcher/goal"
DISPATCH_CANCEL = "/action_dispatcher/cancel"
DISPATCH_FEEDBACK = "/action_dispatcher/feedback"
DISPATCH_RESULT = "/action_dispatcher/result"
DISPATCH_STATE = "/action_dispatcher/state"
# scene graph
SCENE = "/scene_graph/scene"
GRAPH_STATE = "/scene_graph/state"
RELATIONS = "/scene_graph/relations"
GRAPH_QUERY = "/scene_graph/query"
GRAPH_REFRESH = "/scene_graph/refresh"
SET_ZONE = "/scene_graph/set_zone"
REMOVE_ZONE = "/scene_graph/remove_zone"
# perception
DETECTIONS = "/perception/detections"
DETECT = "/perception/detect"
# sim: world + manipulation executor
SIM_STATE = "/sim/state"
SIM_PLAN = "/sim/plan"
SIM_START = "/sim/start"
SIM_PREEMPT = "/sim/preempt"
SIM_MOVE_OBJECT = "/sim/move_object"
SIM_TRUTH = "/sim/truth"
JOINT_STATES = "/joint_states"
TF = "/tf"
MARKERS = "/scene/markers"
PLANNED_TRAJECTORY = "/sim/planned_trajectory"
# robot_driver: plans and executes over a controller interface (control_msgs actions)
DRIVER_PLAN = "/robot_driver/plan"
DRIVER_START = "/robot_driver/start"
DRIVER_PREEMPT = "/robot_driver/preempt"
DRIVER_STATE = "/robot_driver/state"
# robot_sim: the simulated hardware behind those interfaces, and its fault injection
ROBOT_SIM_FAULT = "/robot_sim/fault"
MOCAP_PREFIX = "/vicon"
"""vicon_bridge's convention: a tracked body's pose on /vicon/<subject>/<segment>."""


@dataclass(frozen=True)
class MotionLink:
    """Where the dispatcher's motion port reaches a motion server: the sim or the driver."""

    plan: str
    start: str
    preempt: str
    state: str
    state_kind: str
    peer: str
    """The node that serves it, for log lines."""


SIM_MOTION = MotionLink(SIM_PLAN, SIM_START, SIM_PREEMPT, SIM_STATE, "sim_state", "sim")
DRIVER_MOTION = MotionLink(DRIVER_PLAN, DRIVER_START, DRIVER_PREEMPT, DRIVER_STATE,
                           "driver_state", "robot_driver")


def frame_name(name: str) -> str:
    """A TF child frame (or mocap subject) for an object: its name with spaces as underscores."""
    return name.replace(" ", "_")


def rule_service(name: str) -> str:
    """The rule monitor's service of that name."""
    return f"/rule_monitor/{name}"


SERVICE_KINDS = {
    GENERATOR_APPROVE: "approve", GRAPH_QUERY: "query", GRAPH_REFRESH: "refresh",
    SET_ZONE: "set_zone", REMOVE_ZONE: "remove_zone", DETECT: "detect", SIM_PLAN: "plan",
    SIM_START: "start", SIM_PREEMPT: "preempt", SIM_MOVE_OBJECT: "move_object",
    SIM_TRUTH: "truth", DRIVER_PLAN: "plan", DRIVER_START: "start", DRIVER_PREEMPT: "preempt",
    ROBOT_SIM_FAULT: "fault", **{rule_service(n): f"rules/{n}" for n in RULE_SERVICES}}
"""Every JSON service and the payload kind of its requests."""
