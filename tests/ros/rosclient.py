"""A test's ROS client in its own process: JSON commands on stdin, one JSON answer per line.

Keeps rospy (one master per process, for life) out of pytest's own process, so each test
module can have its own master and network settings.
"""

from __future__ import annotations

import time
from typing import Any

from marcer.ros import client

client.answers()  # before rospy comes in: its log lines must not reach stdout

from marcer.ros.env import rospy, std_msgs  # noqa: E402
from marcer.ros.wire import CallError, call  # noqa: E402

publishers: dict[str, Any] = {}
latest: dict[str, str] = {}
seen: dict[str, list[Any]] = {}
"""Topic → [message count, message type] for topics of any type."""


def _count(msg: Any, topic: str) -> None:
    seen[topic][0] += 1
    seen[topic][1] = msg._connection_header["type"]


def handle(cmd: dict[str, Any]) -> dict[str, Any]:
    """Carry out one command."""
    op = cmd["op"]
    if op == "call":
        try:
            return {"ok": True, "data": call(cmd["service"], cmd["kind"], cmd.get("data", {}),
                                             timeout_s=cmd.get("timeout_s", 20.0))}
        except CallError as exc:
            return {"ok": False, "error": str(exc)}
    if op == "publish":
        topic = cmd["topic"]
        pub = publishers.get(topic)
        if pub is None:
            pub = publishers[topic] = rospy.Publisher(topic, std_msgs.String, queue_size=10)
        end = time.monotonic() + cmd.get("timeout_s", 15.0)
        while pub.get_num_connections() < cmd.get("subscribers", 1):
            if time.monotonic() > end:
                return {"ok": False, "error": f"nobody subscribes to {topic}"}
            time.sleep(0.05)
        pub.publish(std_msgs.String(data=cmd["text"]))
        return {"ok": True}
    if op == "latest":
        topic = cmd["topic"]
        if topic not in latest:
            latest[topic] = ""
            rospy.Subscriber(topic, std_msgs.String,
                             lambda m, t=topic: latest.__setitem__(t, m.data))
        return {"ok": True, "text": latest[topic]}
    if op == "seen":
        topic = cmd["topic"]
        if topic not in seen:
            seen[topic] = [0, ""]
            rospy.Subscriber(topic, rospy.AnyMsg, _count, callback_args=topic)
        return {"ok": True, "count": seen[topic][0], "type": seen[topic][1]}
    if op == "node_uri":
        import rosgraph

        return {"ok": True, "uri": rosgraph.Master(rospy.get_name()).lookupNode(cmd["node"])}
    return {"ok": False, "error": f"unknown op {op!r}"}


def _stop_and_time(cmd: dict[str, Any]) -> dict[str, Any]:
    """Publish a stop, then time how long until every arm joint stays below a speed."""
    from marcer.ros.env import sensor_msgs

    speeds: list[tuple[float, float]] = []
    sub = rospy.Subscriber(cmd["joint_states"], sensor_msgs.JointState,
                           lambda m: speeds.append((time.monotonic(),
                                                    max(map(abs, m.velocity), default=0.0))))
    time.sleep(0.3)
    moving = max((v for _, v in speeds), default=0.0)
    out = handle({"op": "publish", "topic": cmd["topic"], "text": cmd["text"]})
    t0 = time.monotonic()
    quiet_s, limit = float(cmd.get("quiet_s", 0.3)), float(cmd["threshold"])
    while time.monotonic() - t0 < 5.0:
        time.sleep(0.05)
        after = [(t, v) for t, v in speeds if t > t0]
        last_fast = max((t for t, v in after if v >= limit), default=t0)
        if after and after[-1][0] - last_fast >= quiet_s:
            sub.unregister()
            return {"ok": out["ok"], "moving_rad_s": moving, "halt_s": last_fast - t0}
    sub.unregister()
    return {"ok": False, "error": "the arm did not halt within 5 s", "moving_rad_s": moving}


def main() -> None:
    """Serve commands until stdin closes."""
    client.serve("marcer_test_client", lambda: _handle_any)


def _handle_any(cmd: dict[str, Any]) -> dict[str, Any]:
    return _stop_and_time(cmd) if cmd["op"] == "stop_and_time" else handle(cmd)


if __name__ == "__main__":
    main()
