"""MARCER over ROS: each part its own process on a real roscore; outcomes checked in physics."""

from __future__ import annotations

import json
import re

import pytest

from marcer.ros import names
from marcer.ros.envelope import encode
from tests.ros.conftest import RosGraph

pytestmark = pytest.mark.slow

ZONE = {"name": "zone 1", "center": [0.70, -0.30], "size": [0.12, 0.12, 0.10], "on": "table"}
ZONE_RULE = {"name": "green_back_home",
             "trigger": {"class": "zone", "where": "zone 1", "what": "green block"},
             "actions": [["pick", "green block"], ["place", "yellow block"]],
             "description": "when the green block is put in zone 1, put it back on the yellow "
                            "block"}


def test_nodes_wait_for_their_peers_with_a_log_line(ros: RosGraph) -> None:
    """Started before the sim and the scene graph, the dispatcher said what it waited for."""
    ros.wait(lambda: "action dispatcher ready" in ros.log("action_dispatcher"), 60,
             "the dispatcher to be ready")
    log = ros.log("action_dispatcher")
    assert re.search(r"waiting for .*/scene_graph/scene.*scene_graph node", log), log
    assert "found" in log


def test_a_text_command_on_user_input_stacks_the_blocks(ros: RosGraph) -> None:
    """A line published on /user_input/speech by the speech node ends stacked in physics."""
    assert ros.support("red block") == "table"
    ros.node("speech", "--text", "stack the red block on the blue block")
    ros.settled_support("red block", "blue block", timeout_s=150)
    assert "heard 'stack the red block on the blue block'" in ros.log("rule_generator")
    ros.wait(lambda: '"busy":false' in ros.latest(names.DISPATCH_STATE), 10,
             "the dispatcher to report it is not busy")
    ros.kill("speech")


@pytest.mark.parametrize("topic, msg_type", [
    (names.JOINT_STATES, "sensor_msgs/JointState"), (names.TF, "tf2_msgs/TFMessage"),
    (names.MARKERS, "visualization_msgs/MarkerArray"),
    (names.PLANNED_TRAJECTORY, "trajectory_msgs/JointTrajectory"),
])
def test_rviz_users_get_standard_messages(ros: RosGraph, topic: str, msg_type: str) -> None:
    """The robot state, the scene and the last planned trajectory, as standard messages."""
    ros.seen(topic)
    count, got = ros.wait(lambda: (c := ros.seen(topic))[0] > 0 and c, 10, f"a message on {topic}")
    assert got == msg_type


def test_a_zone_rule_added_through_the_monitor_service_fires(ros: RosGraph) -> None:
    """Zone from the scene graph's service, rule from the monitor's; the move triggers it."""
    ros.call(names.SET_ZONE, ZONE)
    added = ros.call(names.rule_service("add"), {"rule": ZONE_RULE})
    assert added["rule"]["name"] == "green_back_home"
    ros.wait(lambda: "green_back_home" in ros.latest(names.RULES), 10, "the rules topic")
    ros.call(names.SIM_MOVE_OBJECT, {"object": "green block", "to": "zone 1"})
    ros.wait(lambda: "zone 1" in ros.truth()["objects"]["green block"]["zones"], 10,
             "the green block to be in zone 1")
    ros.settled_support("green block", "yellow block", timeout_s=150)
    assert "rule green_back_home fired" in ros.log("rule_monitor")


def test_a_killed_rule_monitor_restarts_with_its_rules(ros: RosGraph) -> None:
    """SIGKILL, restart on the same store: the rule is back and fires again."""
    before = ros.call(names.rule_service("list"))["rules"]
    assert [r["name"] for r in before] == ["green_back_home"]
    ros.kill("rule_monitor")
    assert not ros.try_call(names.rule_service("list"))["ok"]
    ros.node("rule_monitor")
    ros.wait(lambda: ros.try_call(names.rule_service("list"))["ok"], 60, "the monitor's restart")
    after = ros.call(names.rule_service("list"))["rules"]
    assert [(r["name"], r["enabled"], r["trigger"]) for r in after] == \
        [(r["name"], r["enabled"], r["trigger"]) for r in before]
    ros.call(names.SIM_MOVE_OBJECT, {"object": "green block", "to": "zone 1"})
    ros.settled_support("green block", "yellow block", timeout_s=150)


@pytest.mark.parametrize("topic, text, node, why", [
    (names.USER_INPUT, "stack the red block on the blue block", "rule_generator", "not JSON"),
    (names.DISPATCH_GOAL, json.dumps({"schema": "marcer/goal", "version": 99, "data": {}}),
     "action_dispatcher", "version 99"),
    (names.DISPATCH_GOAL, encode("goal", {"id": "x", "actions": [{"op": "fly", "target": "moon"}]}),
     "action_dispatcher", "unknown action 'fly'"),
    (names.USER_INPUT, encode("user_input", {"txt": "hi"}), "rule_generator", "KeyError"),
])
def test_a_malformed_message_is_dropped_with_a_log_line(ros: RosGraph, topic: str, text: str,
                                                        node: str, why: str) -> None:
    """Logged with the reason; no goal starts, no rule changes, the objects stay put."""
    rules = ros.call(names.rule_service("list"))
    positions = {n: o["position"] for n, o in ros.truth()["objects"].items()}
    goals = ros.log("action_dispatcher").count("] goal ")
    ros.publish_raw(topic, text)
    ros.wait(lambda: why in ros.log(node) and f"on {topic}" in ros.log(node), 15,
             f"{node} to log the dropped message")
    assert ros.call(names.rule_service("list")) == rules
    assert ros.log("action_dispatcher").count("] goal ") == goals
    for n, o in ros.truth()["objects"].items():
        assert o["position"] == pytest.approx(positions[n], abs=1e-3), n
    assert all(p.poll() is None for p in ros.procs.values()), "a node died"
