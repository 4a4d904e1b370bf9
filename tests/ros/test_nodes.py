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


def _dispatcher_idle(ros: RosGraph, timeout_s: float) -> None:
    """Wait until the dispatcher says it is not busy: the goal it ran (verify included) ended."""
    ros.wait(lambda: '"busy":false' in ros.latest(names.DISPATCH_STATE), timeout_s,
             "the dispatcher to report it is not busy")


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
    _dispatcher_idle(ros, 10)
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
    _dispatcher_idle(ros, 60)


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
    # The block rests before the firing ends (retreat, verify): the next tests start after.
    _dispatcher_idle(ros, 60)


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


def _timed_utterance() -> str:
    """A daily rule due twelve hours from now, so it cannot fire during the test."""
    from datetime import datetime

    hour = (datetime.now().hour + 12) % 24
    return f"every day at {hour % 12 or 12} {'am' if hour < 12 else 'pm'} " \
        "put the green block on the red block"


def _pending(ros: RosGraph) -> dict[str, object] | None:
    text = ros.latest(names.GENERATOR_STATE)
    return json.loads(text)["data"]["pending"] if text else None


def test_a_draft_waits_for_the_approval_service_then_reaches_the_monitor(ros: RosGraph) -> None:
    """Rejecting adds nothing; approving adds the rule; /rule_generator/state shows the draft."""
    names_before = [r["name"] for r in ros.call(names.rule_service("list"))["rules"]]
    ros.latest(names.GENERATOR_STATE)
    ros.publish_raw(names.USER_INPUT, encode("user_input", {"text": _timed_utterance()}))
    draft = ros.wait(lambda: _pending(ros), 20, "the draft on /rule_generator/state")
    assert draft["name"] == "green_block_to_red_block"
    assert "Shall I add this rule?" in str(draft["question"])
    no = ros.call(names.GENERATOR_APPROVE, {"answer": "no"})
    assert no["error"] == "RULE_REJECTED"
    assert [r["name"] for r in ros.call(names.rule_service("list"))["rules"]] == names_before
    ros.wait(lambda: _pending(ros) is None, 10, "the draft to be dropped")
    ros.publish_raw(names.USER_INPUT, encode("user_input", {"text": _timed_utterance()}))
    ros.wait(lambda: _pending(ros), 20, "the second draft")
    yes = ros.call(names.GENERATOR_APPROVE, {"answer": "yes"})
    assert yes["error"] is None and "added the rule" in str(yes["reply"])
    listed = ros.call(names.rule_service("list"))["rules"]
    assert [r["name"] for r in listed] == [*names_before, "green_block_to_red_block"]
    assert listed[-1]["trigger"]["class"] == "time"


def test_the_monitor_services_reorder_disable_enable_and_remove(ros: RosGraph) -> None:
    """Each service changes the stored rules, and /rule_monitor/rules follows."""
    rule = "green_block_to_red_block"
    def order() -> list[str]:
        return [r["name"] for r in ros.call(names.rule_service("list"))["rules"]]
    assert rule in order()
    ros.call(names.rule_service("reorder"), {"name": rule, "position": 0})
    assert order()[0] == rule
    ros.call(names.rule_service("disable"), {"name": rule, "reason": "test"})
    ros.wait(lambda: '"enabled":false' in ros.latest(names.RULES), 10, "the rules topic")
    ros.call(names.rule_service("enable"), {"name": rule})
    assert ros.call(names.rule_service("list"))["rules"][0]["enabled"] is True
    missing = ros.try_call(names.rule_service("remove"), {"name": "no_such_rule"})
    assert not missing["ok"] and "no_such_rule" in missing["error"]
    ros.call(names.rule_service("remove"), {"name": rule})
    assert rule not in order()


def test_a_rule_firing_lost_with_the_dispatcher_is_ended_as_failed(ros: RosGraph) -> None:
    """Kill the dispatcher mid-firing and restart it: the monitor ends that firing (so the
    rule is free to fire again) instead of waiting forever for its result."""
    # A rule does not fire again while its last firing runs: let that one end first.
    _dispatcher_idle(ros, 60)
    fired = ros.log("action_dispatcher").count("goal rule-")
    ros.call(names.SIM_MOVE_OBJECT, {"object": "green block", "to": "zone 1"})
    ros.wait(lambda: ros.log("action_dispatcher").count("goal rule-") > fired, 30,
             "the rule's goal to reach the dispatcher")
    ros.kill("action_dispatcher")
    ros.node("action_dispatcher")
    ros.wait(lambda: "lost: the action dispatcher" in ros.log("rule_monitor"), 60,
             "the monitor to end the lost firing")
    assert re.search(r"rule firing rule-\w+-\d+ lost", ros.log("rule_monitor"))
    ros.wait(lambda: "action dispatcher ready" in ros.log("action_dispatcher"), 60,
             "the restarted dispatcher")
