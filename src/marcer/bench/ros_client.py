"""The `ros` bench suite's ROS client, run as its own process: JSON commands on stdin, one
JSON answer per line on stdout (`python -m marcer.bench.ros_client`).

rospy initialises one node per process, for life, and reads ROS_MASTER_URI only then; a
process of its own keeps that out of `marcer bench`, which may run other suites beside it.

| op | request | answer |
|---|---|---|
| `truth` | `{"timeout_s"}` | `{"truth"}` once /sim/truth answers |
| `ready` | `{"timeout_s"}` | `{}` once the dispatcher and the rule generator say ready |
| `command` | `{"text", "timeout_s"}` | `{"seconds", "plan"}`: publish → a new plan running |
| `restore` | `{"initial", "timeout_s"}` | `{"moved"}`: dispatcher idle, objects put back |
| `round_trip` | `{"service", "calls"}` | `{"ms": [...]}` per call |
| `rate` | `{"topic", "window_s"}` | `{"hz"}` of any-type messages seen |
"""

from __future__ import annotations

import threading
import time
from typing import Any

from marcer.ros import client

client.answers()  # before rospy comes in: its log lines must not reach stdout

from marcer.ros import names  # noqa: E402
from marcer.ros.env import rospy  # noqa: E402
from marcer.ros.launch import wait_until  # noqa: E402
from marcer.ros.wire import CallError, JsonPublisher, call, service_up, subscribe  # noqa: E402

SETTLED_SPEED_M_S = 0.01
"""Objects slower than this count as at rest."""
STILL_FOR_S = 0.5
"""How long things must stay at rest after a move before the next one."""
MOVED_M = 0.01
"""An object further than this from where it started is put back."""
BELIEF_SETTLE_S = 1.0
"""After a refresh, time for every mirror to take in the scene graph's new state."""


class Watch:
    """What the client has seen: plans starting on /sim/state, the dispatcher's state, replies.

    Reads /sim/state, /action_dispatcher/state, /rule_generator/state and
    /user_output/speech; writes /user_input/speech.
    """

    def __init__(self) -> None:
        self.cond = threading.Condition()
        self.plan_starts: list[tuple[float, int]] = []
        """(perf_counter when seen, plan id) for each plan first seen running."""
        self._last_plan: int | None = None
        self.dispatcher: dict[str, Any] = {}
        self.dispatcher_at = 0.0
        self.generator_ready = False
        self.replies: list[tuple[float, dict[str, Any]]] = []
        subscribe(names.SIM_STATE, "sim_state", self._on_sim)
        subscribe(names.DISPATCH_STATE, "dispatcher_state", self._on_dispatcher)
        subscribe(names.GENERATOR_STATE, "generator_state", self._on_generator)
        subscribe(names.USER_OUTPUT, "reply", self._on_reply)
        self.speech = JsonPublisher(names.USER_INPUT, "user_input")

    def _on_sim(self, d: dict[str, Any]) -> None:
        now = time.perf_counter()
        ex = d.get("execution")
        if not ex or ex["plan"] == self._last_plan:
            return
        self._last_plan = ex["plan"]  # a new id is a plan started (running, or already done)
        with self.cond:
            self.plan_starts.append((now, int(ex["plan"])))
            self.cond.notify_all()

    def _on_dispatcher(self, d: dict[str, Any]) -> None:
        with self.cond:
            self.dispatcher, self.dispatcher_at = d, time.perf_counter()
            self.cond.notify_all()

    def _on_generator(self, d: dict[str, Any]) -> None:
        self.generator_ready = bool(d["ready"])

    def _on_reply(self, d: dict[str, Any]) -> None:
        with self.cond:
            self.replies.append((time.perf_counter(), d))
            self.cond.notify_all()

    # -- ops ------------------------------------------------------------------------------
    def ready(self, timeout_s: float) -> dict[str, Any]:
        """Wait until the dispatcher and rule generator are ready and hear /user_input."""
        wait_until(lambda: self.dispatcher.get("ready") and not self.dispatcher.get("busy"),
                   timeout_s, "the action dispatcher to be ready")
        wait_until(lambda: self.generator_ready, timeout_s, "the rule generator to be ready")
        wait_until(self.speech.subscribed, timeout_s, f"a subscriber to {names.USER_INPUT}")
        return {}

    def command(self, text: str, timeout_s: float) -> dict[str, Any]:
        """Publish a line as typed; wall seconds until the sim shows a new plan running."""
        with self.cond:
            seen, replies = len(self.plan_starts), len(self.replies)
            t0 = time.perf_counter()
            self.speech.publish({"text": text, "source": "text"})
            end = t0 + timeout_s
            while len(self.plan_starts) == seen:
                failed = [r for _, r in self.replies[replies:] if r.get("error")]
                if failed:
                    raise RuntimeError(f"{text!r} was refused: {failed[0]}")
                left = end - time.perf_counter()
                if left <= 0:
                    raise TimeoutError(f"no plan started within {timeout_s:.0f} s of {text!r}")
                self.cond.wait(left)
            at, plan = self.plan_starts[seen]
        return {"seconds": at - t0, "plan": plan}

    def restore(self, initial: dict[str, Any], timeout_s: float) -> dict[str, Any]:
        """Wait for the dispatcher to finish; move objects back as in `initial` (a /sim/truth
        answer), lowest first, as a person would; wait until all is still and perceived."""
        since = self.plan_starts[-1][0] if self.plan_starts else 0.0
        wait_until(lambda: self.dispatcher_at > since and not self.dispatcher.get("busy"),
                   timeout_s, "the dispatcher to finish the goal")
        objects = initial["objects"]
        now = call(names.SIM_TRUTH, "truth", {})["objects"]
        moved = [n for n, o in objects.items() if now[n]["support"] != o["support"]
                 or _xy_distance_m(now[n]["position"], o["position"]) > MOVED_M]
        for name in sorted(moved, key=lambda n: float(objects[n]["position"][2])):
            support = objects[name]["support"]
            to = support if support in objects else objects[name]["position"][:2]
            call(names.SIM_MOVE_OBJECT, "move_object", {"object": name, "to": to})
            _wait_still({name: support}, timeout_s)  # one at a time, as a person would
        _wait_still({n: o["support"] for n, o in objects.items()}, timeout_s)
        call(names.GRAPH_REFRESH, "refresh", {})
        time.sleep(BELIEF_SETTLE_S)
        return {"moved": moved}


def _wait_still(supports: dict[str, str | None], timeout_s: float) -> None:
    """Wait until, for STILL_FOR_S on end, nothing moves, the hand is empty and each object
    rests on its support (a teleported object floats a millimetre before it lands)."""
    since: list[float] = []

    def still() -> bool:
        t = call(names.SIM_TRUTH, "truth", {})
        now = time.monotonic()
        if t["speed_m_s"] < SETTLED_SPEED_M_S and t["holding"] is None and all(
                t["objects"][n]["support"] == s for n, s in supports.items()):
            since[:] = since or [now]
            return now - since[0] >= STILL_FOR_S
        since.clear()
        return False
    wait_until(still, timeout_s, f"{', '.join(supports)} to rest", every_s=0.1)


def _xy_distance_m(a: list[float], b: list[float]) -> float:
    return float(((a[0] - b[0]) ** 2 + (a[1] - b[1]) ** 2) ** 0.5)


def truth(timeout_s: float) -> dict[str, Any]:
    """Wait until /sim/truth answers; its answer."""
    def answer() -> dict[str, Any] | None:
        if not service_up(names.SIM_TRUTH):
            return None
        try:
            return call(names.SIM_TRUTH, "truth", {}, timeout_s=1.0)
        except CallError:
            return None
    return {"truth": wait_until(answer, timeout_s, "the sim node (/sim/truth)", every_s=0.02)}


def round_trip(service: str, calls: int) -> dict[str, Any]:
    """Milliseconds per call of a JSON service, one after another (the first connects)."""
    kind = names.SERVICE_KINDS[service]
    call(service, kind, {}, timeout_s=10.0)
    out = []
    for _ in range(calls):
        t0 = time.perf_counter()
        call(service, kind, {}, timeout_s=10.0)
        out.append((time.perf_counter() - t0) * 1000.0)
    return {"ms": out}


def rate(topic: str, window_s: float) -> dict[str, Any]:
    """Messages per second of any type seen on a topic over window_s, after the first."""
    stamps: list[float] = []
    sub = rospy.Subscriber(topic, rospy.AnyMsg, lambda _m: stamps.append(time.monotonic()))
    try:
        wait_until(lambda: stamps, 10.0, f"a message on {topic}")
        start = len(stamps)
        time.sleep(window_s)
        return {"hz": (len(stamps) - start) / window_s}
    finally:
        sub.unregister()


def handle(watch: Watch, cmd: dict[str, Any]) -> dict[str, Any]:
    """Carry out one command."""
    op = cmd["op"]
    if op == "truth":
        return truth(cmd["timeout_s"])
    if op == "ready":
        return watch.ready(cmd["timeout_s"])
    if op == "command":
        return watch.command(cmd["text"], cmd["timeout_s"])
    if op == "restore":
        return watch.restore(cmd["initial"], cmd["timeout_s"])
    if op == "round_trip":
        return round_trip(cmd["service"], cmd["calls"])
    if op == "rate":
        return rate(cmd["topic"], cmd["window_s"])
    raise ValueError(f"unknown op {op!r}")


def main() -> None:
    """Serve commands until stdin closes."""
    def setup() -> client.Handler:
        watch = Watch()
        return lambda cmd: {"ok": True, **handle(watch, cmd)}
    client.serve("marcer_bench_client", setup)


if __name__ == "__main__":
    main()
