"""`--robot-interface ros`: the system drives the robot_sim node through control_msgs actions.

A real roscore; robot_sim (PyBullet with physics behind FollowJointTrajectory and
GripperCommand servers, /joint_states, mocap topics) and `marcer ros all --robot-interface
ros` as processes. Outcomes are read from robot_sim's physics; faults are injected there.
"""

from __future__ import annotations

import json
import time
from collections.abc import Iterator
from typing import Any

import pytest

from marcer import robots
from marcer.ros import names
from marcer.ros.envelope import encode
from tests.ros.conftest import RosGraph

pytestmark = pytest.mark.slow

PANDA = robots.get("panda")
"""The ROS tests run the Panda (its names and limits come from its profile)."""

HALT_RAD_S = 0.05
"""Every arm joint slower than this (for 0.3 s): the arm has halted."""


@pytest.fixture(scope="module")
def robot(tmp_path_factory: pytest.TempPathFactory) -> Iterator[RosGraph]:
    """A master, the simulated robot and every part in one node against its interfaces."""
    graph = RosGraph(tmp_path_factory.mktemp("robot_ros"))
    try:
        graph.start_master()
        graph.node("robot_sim")
        graph.node("all", "--robot-interface", "ros")
        graph.wait(lambda: graph.try_call(names.SIM_TRUTH)["ok"], 90, "the robot_sim node")
        graph.wait(lambda: "action dispatcher ready" in graph.log("all"), 120,
                   "the dispatcher against the robot driver")
        for topic in (names.DISPATCH_RESULT, names.DRIVER_STATE, names.DISPATCH_STATE):
            graph.latest(topic)  # subscribe now: results are not latched
        yield graph
    finally:
        graph.close()


def _say(ros: RosGraph, text: str) -> None:
    ros.publish_raw(names.USER_INPUT, encode("user_input", {"text": text, "source": "text"}))


def _goal(ros: RosGraph, goal_id: str, *actions: dict[str, Any]) -> None:
    ros.publish_raw(names.DISPATCH_GOAL, encode("goal", {
        "id": goal_id, "source": "test",
        "actions": [{"op": "pick", "target": None, "xy": None, "goal": None, **a}
                    for a in actions]}))


def _result(ros: RosGraph, goal_id: str, timeout_s: float = 120) -> dict[str, Any]:
    def mine() -> dict[str, Any] | None:
        text = ros.latest(names.DISPATCH_RESULT)
        data = json.loads(text)["data"] if text else {}
        return data if data.get("id") == goal_id else None
    return dict(ros.wait(mine, timeout_s, f"the result of goal {goal_id}"))


def _free_block(ros: RosGraph) -> str:
    """A block with nothing on it, in physics now (the tests run in any order)."""
    objects = ros.truth()["objects"]
    under = {o["support"] for o in objects.values()}
    return min(name for name in objects if name not in under)


def _moving(ros: RosGraph) -> None:
    def running() -> bool:
        text = ros.latest(names.DRIVER_STATE)
        ex = json.loads(text)["data"]["execution"] if text else None
        return bool(ex and ex["status"] == "running" and ex["progress"] > 0.2)
    ros.wait(running, 60, "the arm to be moving", every_s=0.1)


def _idle(ros: RosGraph) -> None:
    ros.wait(lambda: '"busy":false' in ros.latest(names.DISPATCH_STATE), 60,
             "the dispatcher to be idle")


def test_stack_two_through_the_action_servers(robot: RosGraph) -> None:
    """examples/scenarios/stack_two.yaml, spoken as text; the blocks end stacked in physics."""
    _say(robot, "put the green block on the blue block")
    robot.settled_support("green block", "blue block", timeout_s=240)
    assert robot.support("blue block") == "red block"
    _idle(robot)
    _say(robot, "now stack the yellow block on the green one")
    robot.settled_support("yellow block", "green block", timeout_s=240)
    assert "trajectory of" in robot.log("robot_sim")  # the motion went through the server
    assert "succeeded" in robot.log("all")


@pytest.mark.parametrize("how", ["said", "cancel topic"])
def test_stop_cancels_the_goal_and_the_arm_halts(robot: RosGraph, how: str) -> None:
    """'stop' mid-motion (said, or on the dispatcher's cancel topic): the FollowJointTrajectory
    goal is canceled and the arm is at rest within 0.5 s."""
    _idle(robot)
    goal_id = f"t-stop-{how.split()[0]}"
    _goal(robot, goal_id, {"target": _free_block(robot)})
    _moving(robot)
    canceled = robot.log("robot_sim").count("trajectory canceled")
    topic, text = ((names.USER_INPUT, encode("user_input", {"text": "stop", "source": "text"}))
                   if how == "said" else (names.DISPATCH_CANCEL, encode("cancel", {})))
    out = robot._ask({"op": "stop_and_time", "topic": topic, "text": text,
                      "joint_states": PANDA.ros.joint_states, "threshold": HALT_RAD_S})
    assert out["ok"], out
    print(f"halt after stop ({how}): {out['halt_s']:.3f} s "
          f"(moving at {out['moving_rad_s']:.2f} rad/s)")
    assert out["moving_rad_s"] > HALT_RAD_S  # it was moving when stopped
    assert out["halt_s"] < 0.5
    assert _result(robot, goal_id)["error"] == "PREEMPTED"
    robot.wait(lambda: robot.log("robot_sim").count("trajectory canceled") > canceled, 10,
               "robot_sim to cancel the trajectory")


@pytest.mark.parametrize("fault, what", [
    ({"abort_after_s": 0.3}, "the arm controller aborted the motion"),
    ({"nudge_rad": 0.2}, "the arm is not where the motion starts"),
    ({"silence_s": 1.5}, "no joint states for 0.5 seconds"),
])
def test_a_fault_ends_in_a_clear_failure(robot: RosGraph, fault: dict[str, float],
                                         what: str) -> None:
    """A controller abort, a start off the current state, silent joint states: ROBOT_FAULT."""
    _idle(robot)
    goal_id = f"t-fault-{next(iter(fault))}"
    if "nudge_rad" in fault:  # the bump comes after the next trajectory: set before the goal
        robot.call(names.ROBOT_SIM_FAULT, fault)
    _goal(robot, goal_id, {"target": _free_block(robot)})
    if "nudge_rad" not in fault:  # the controller fails, the joint states stop, mid-motion
        _moving(robot)
        robot.call(names.ROBOT_SIM_FAULT, fault)
    result = _result(robot, goal_id)
    assert result["error"] == "ROBOT_FAULT", result
    assert result["what"] == what
    assert f"I stopped the arm: {what}." in result["message"]
    assert all(proc.poll() is None for proc in robot.procs.values())  # no node went down
    time.sleep(3.0)  # a recovery (back to ready, a re-plan) would be running by now
    text = robot.latest(names.DRIVER_STATE)
    ex = json.loads(text)["data"]["execution"] if text else None
    assert not (ex and ex["status"] == "running"), f"the arm moved after the fault: {ex}"
    if "silence_s" in fault:  # the robot speaks again: the next test has joint states
        robot.seen(PANDA.ros.joint_states)
        count = robot.wait(lambda: robot.seen(PANDA.ros.joint_states)[0], 10, "joint states")
        robot.wait(lambda: robot.seen(PANDA.ros.joint_states)[0] > count + 50, 10,
                   "joint states flowing again")


def test_after_the_faults_the_robot_still_works(robot: RosGraph) -> None:
    """Nothing else broke: a pick and a place still run and end right in physics."""
    _idle(robot)
    block = _free_block(robot)
    _goal(robot, "t-after", {"target": block}, {"op": "place", "target": "table"})
    result = _result(robot, "t-after", timeout_s=180)
    assert result["ok"], result
    robot.settled_support(block, "table", timeout_s=30)


def test_each_part_its_own_node_against_the_robot(
        tmp_path_factory: pytest.TempPathFactory) -> None:
    """robot_sim, robot_driver, scene_graph and `perception` / `action_dispatcher` with
    `--robot-interface ros`, each its own process (as `ROBOT_INTERFACE=ros make ros-demo`):
    a pick and a place end right in physics."""
    graph = RosGraph(tmp_path_factory.mktemp("robot_nodes"))
    try:
        graph.start_master()
        for node in ("robot_sim", "robot_driver", "scene_graph"):
            graph.node(node)
        for node in ("perception", "action_dispatcher"):
            graph.node(node, "--robot-interface", "ros")
        graph.wait(lambda: "action dispatcher ready" in graph.log("action_dispatcher"), 150,
                   "the dispatcher against the robot_driver node")
        graph.latest(names.DISPATCH_RESULT)
        block = _free_block(graph)
        _goal(graph, "t-nodes", {"target": block}, {"op": "place", "target": "table"})
        result = _result(graph, "t-nodes", timeout_s=180)
        assert result["ok"], result
        graph.settled_support(block, "table", timeout_s=30)
        assert "trajectory of" in graph.log("robot_sim")  # through the action server
        assert "plan 2 succeeded" in graph.log("robot_driver")
    finally:
        graph.close()
