"""A ROS client in a process of its own: JSON commands on stdin, one JSON answer per line.

rospy allows one node per process, for life, and reads ROS_MASTER_URI only at start; a
client process keeps that out of the process that drives it (pytest, `marcer bench`).
Start it with `launch.ClientProcess`.
"""

from __future__ import annotations

import json
import sys
from collections.abc import Callable
from typing import Any

Handler = Callable[[dict[str, Any]], dict[str, Any]]


def serve(node_name: str, setup: Callable[[], Handler]) -> None:
    """Start the node, build the handler (subscriptions need the node), then answer commands
    until stdin closes; an exception becomes {"ok": false, "error"}.

    Call `answers()` before importing rospy (marcer.ros.env), so that rospy's log lines go to
    stderr and stdout carries answers alone.
    """
    from marcer.ros.env import rospy

    rospy.init_node(node_name, anonymous=True, disable_signals=True)
    handle = setup()
    _say({"ok": True, "ready": True})
    for line in sys.stdin:
        try:
            out = handle(json.loads(line))
        except Exception as exc:  # report, keep serving
            out = {"ok": False, "error": f"{type(exc).__name__}: {exc}"}
        _say(out)


_ANSWERS = sys.stdout


def answers() -> None:
    """From now on print() and rospy's logs go to stderr; stdout is for answers only."""
    sys.stdout = sys.stderr


def _say(out: dict[str, Any]) -> None:
    print(json.dumps(out), file=_ANSWERS, flush=True)
