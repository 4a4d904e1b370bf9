"""Benchmark suite `ros`: what running MARCER's parts as separate ROS 1 processes costs, next
to the one-process System, measured in one run (so the ratio holds on a noisy machine).

| metric | how |
|---|---|
| `inprocess_goal_to_first_motion_seconds` | `System.say(text)`, tick until the first plan runs |
| `ros_nodes_start_seconds` | spawning every core node → /sim/truth answers |
| `ros_goal_to_first_motion_seconds` | text on /user_input/speech → a new plan on /sim/state |
| `ros_overhead_ratio` | the two goal-to-first-motion medians, ROS over in-process |
| `ros_service_round_trip_ms` | /rule_monitor/list, one call after another |
| `ros_joint_states_hz` | /joint_states messages a client receives per second |

Both goal runs start from the scene as written: the ROS side puts the objects back between
runs (/sim/move_object) and waits until the dispatcher is idle and everything is still.
The ROS client runs in its own process (marcer.bench.ros_client): rospy allows one node per
process, and `marcer bench` may run other suites in this one.
"""

from __future__ import annotations

import shutil
import statistics
import tempfile
import time
from pathlib import Path
from typing import Any

from marcer.bench.registry import BenchOptions, Metric, Progress, suite
from marcer.paths import examples_dir
from marcer.ros import names
from marcer.ros.launch import CORE_NODES, ClientProcess, RosLauncher
from marcer.scene.spec import SceneSpec, load_scene

TEXT = "stack the red block on the blue block"
SCENE = "blocks"
ROUND_TRIP_CALLS = 50
START_TIMEOUT_S = 120.0
GOAL_TIMEOUT_S = 120.0
"""A goal that takes longer than this to start (or finish, before a reset) fails the suite."""


def inprocess_goal_to_first_motion_s(spec: SceneSpec, text: str, runs: int) -> list[float]:
    """Wall seconds from `System.say(text)` to the first plan starting, one fresh System each.

    As planning's goal_to_first_motion_s, but from words: interpretation is included, as it
    is on the ROS side. Ticks run unpaced (as fast as the machine allows).
    """
    from marcer.config import load_settings
    from marcer.system import System

    out = []
    for _ in range(runs):
        system = System(spec, settings=load_settings())
        try:
            t0 = time.perf_counter()
            system.say(text)
            while system.motion.executor is None:
                if not system.dispatcher.busy or time.perf_counter() - t0 > GOAL_TIMEOUT_S:
                    raise RuntimeError(f"{text!r} started no motion: {system.outcome}")
                system.tick()
            out.append(time.perf_counter() - t0)
        finally:
            system.close()
    return out


class _BenchClient:
    """The bench's client process: ops with their own timeout; an error reply raises."""

    def __init__(self, proc: ClientProcess):
        self.proc = proc

    def ask(self, op: str, timeout_s: float = 60.0, **args: Any) -> dict[str, Any]:
        """Send one op; wait for its answer (its own timeout plus a margin)."""
        out = self.proc.ask({"op": op, "timeout_s": timeout_s, **args}, timeout_s + 30.0)
        if not out.get("ok"):
            raise RuntimeError(f"ROS bench client: {out.get('error')} (log: {self.proc.log})")
        return out

    def close(self) -> None:
        """End the client process."""
        self.proc.close()


def _median(xs: list[float], digits: int = 4) -> float:
    return round(statistics.median(xs), digits)


def _ros_metrics(scene: Path, runs: int, window_s: float, work: Path,
                 progress: Progress) -> dict[str, Any]:
    """Start a master, a client and every core node; measure; stop everything."""
    with RosLauncher(work / "logs", scene=scene,
                     env={"MARCER_DATA_DIR": str(work / "data")}) as ros:
        ros.start_master()
        client = _BenchClient(ros.client("marcer.bench.ros_client", "bench_client"))
        try:
            t0 = time.perf_counter()
            for node in CORE_NODES:
                ros.node(node)
            initial = client.ask("truth", START_TIMEOUT_S)["truth"]
            start_s = time.perf_counter() - t0
            client.ask("ready", START_TIMEOUT_S)
            progress.advance()
            goal_s = []
            for k in range(runs):
                if k:
                    client.ask("restore", GOAL_TIMEOUT_S, initial=initial)
                goal_s.append(client.ask("command", GOAL_TIMEOUT_S, text=TEXT)["seconds"])
                progress.advance()
            client.ask("restore", GOAL_TIMEOUT_S, initial=initial)  # no motion during the rest
            ms = client.ask("round_trip", service=names.rule_service("list"),
                            calls=ROUND_TRIP_CALLS)["ms"]
            hz = client.ask("rate", topic=names.JOINT_STATES, window_s=window_s)["hz"]
            progress.advance()
        finally:
            client.close()
    return {"start_s": start_s, "goal_s": goal_s, "ms": ms, "hz": hz}


@suite("ros")
def run(opts: BenchOptions, progress: Progress) -> list[Metric]:
    """Goal to first motion over ROS and in one process, and the ROS plumbing's own costs."""
    runs = 1 if opts.quick else 5
    window_s = 1.0 if opts.quick else 3.0
    path = examples_dir() / "scenes" / f"{SCENE}.yaml"
    progress.start("ros", 2 * runs + 2)
    inproc = []
    for _ in range(runs):
        inproc += inprocess_goal_to_first_motion_s(load_scene(path), TEXT, 1)
        progress.advance()
    work = Path(tempfile.mkdtemp(prefix="marcer-bench-ros-"))
    got = _ros_metrics(path, runs, window_s, work, progress)  # on failure the logs stay
    shutil.rmtree(work, ignore_errors=True)
    params = {"runs": runs, "scene": SCENE}
    ros_s, inproc_s = _median(got["goal_s"]), _median(inproc)
    return [
        Metric("inprocess_goal_to_first_motion_seconds", inproc_s, "s", params),
        Metric("ros_goal_to_first_motion_seconds", ros_s, "s", params),
        Metric("ros_overhead_ratio", round(ros_s / inproc_s, 3), "ratio", params),
        Metric("ros_nodes_start_seconds", round(got["start_s"], 3), "s",
               {"nodes": len(CORE_NODES), "scene": SCENE}),
        Metric("ros_service_round_trip_ms", _median(got["ms"], 2), "ms",
               {"calls": ROUND_TRIP_CALLS, "service": "/rule_monitor/list"}),
        Metric("ros_joint_states_hz", round(got["hz"], 1), "1/s", {"window_s": window_s}),
    ]
