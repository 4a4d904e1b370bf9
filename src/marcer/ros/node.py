"""What every MARCER node shares: parts with a loop, started inside one rospy node.

A process is one ROS node holding one or more parts (`marcer ros all` holds them all).
Parts talk only over topics and services, even when they share a process.
"""

from __future__ import annotations

import faulthandler
import signal
import threading
import time
import traceback
from abc import ABC, abstractmethod
from collections.abc import Sequence

from marcer.ros.env import rospy


class Part(ABC):
    """One of MARCER's parts as a ROS participant: start() wires it, step() runs at rate_hz."""

    name: str = ""
    rate_hz: float = 20.0

    @abstractmethod
    def start(self) -> None:
        """Create publishers, subscribers and services (peers may not be up yet)."""

    def step(self, dt: float) -> None:  # noqa: B027  (a part may be purely reactive)
        """Periodic work, dt seconds after the previous step."""

    def close(self) -> None:  # noqa: B027  (nothing to release by default)
        """Release resources on shutdown."""


def _loop(part: Part, stop: threading.Event) -> None:
    period = 1.0 / part.rate_hz
    last = time.monotonic()
    while not stop.is_set() and not rospy.is_shutdown():
        now = time.monotonic()
        try:
            part.step(now - last)
        except Exception as exc:  # keep the node alive and say where it broke
            rospy.logerr("%s step failed: %s\n%s", part.name, exc, traceback.format_exc())
        last = now
        stop.wait(max(0.0, period - (time.monotonic() - now)))


def wait_for_master(every_s: float = 5.0) -> None:
    """Block until the ROS master answers, saying where it is looked for."""
    import os

    import rosgraph

    uri = os.environ.get("ROS_MASTER_URI", "http://localhost:11311")
    start = last = time.monotonic()
    while not rosgraph.is_master_online():
        if time.monotonic() - last >= every_s or last == start:
            print(f"[marcer] waiting for the ROS master at {uri} ...", flush=True)
            last = time.monotonic()
        time.sleep(0.2)


def run(node_name: str, parts: Sequence[Part]) -> None:
    """Register with the master, start the parts and loop them until shutdown (Ctrl-C)."""
    faulthandler.register(signal.SIGUSR1)  # `kill -USR1 PID` prints every thread's stack
    wait_for_master()
    rospy.init_node(node_name, anonymous=False, disable_signals=False)
    for part in parts:
        part.start()
        rospy.loginfo("%s part started", part.name)
    stop = threading.Event()
    threads = [threading.Thread(target=_loop, args=(p, stop), name=p.name, daemon=True)
               for p in parts[1:]]
    for t in threads:
        t.start()
    try:
        _loop(parts[0], stop)  # the first part (the sim when present) keeps the main thread
    finally:
        stop.set()
        for t in threads:
            t.join(timeout=2.0)
        for part in parts:
            part.close()
