"""The action_dispatcher node: goals in, feedback / result / state out (actionlib-like).

The ActionDispatcher runs here unchanged; its motion port is the sim node's /sim/plan,
/sim/start and /sim/state (or, with `--robot-interface ros`, the robot_driver's
/robot_driver/*), its perception port the scene_graph node's /scene_graph/refresh.
"""

from __future__ import annotations

import queue
import time
import uuid
from functools import partial
from typing import Any

from marcer.actions import Action
from marcer.dispatch import ActionDispatcher, DispatchPorts, Feedback
from marcer.errors import ErrorCode, Failure
from marcer.execution import ExecStatus
from marcer.ros import names
from marcer.ros.codec import (
    action_from_wire,
    action_to_wire,
    failure_from_wire,
    feedback_to_wire,
    state_to_wire,
)
from marcer.ros.env import rospy
from marcer.ros.mirror import GraphMirror
from marcer.ros.node import Part
from marcer.ros.wire import Awaited, CallError, JsonPublisher, call, service_up, subscribe
from marcer.scene.graph import SceneGraph, belief_state

SIM_SILENT_S = 5.0
"""No /sim/state for this long while executing: the sim node is gone, the action failed."""


class RemoteMotion:
    """The dispatcher's MotionPort over a motion server's services and state topic: the sim
    node's, or the robot_driver's in front of a real arm's controllers."""

    def __init__(self, link: names.MotionLink = names.SIM_MOTION) -> None:
        self.link = link
        self.sim: dict[str, Any] | None = None
        self._heard = 0.0
        self.current: int | None = None
        self._failure: Failure | None = None

    def take(self, d: dict[str, Any]) -> None:
        """Keep one /sim/state message."""
        self.sim, self._heard = d, time.monotonic()

    def plan(self, action: Action, graph: SceneGraph) -> object | Failure:
        """Ask the sim node to plan over our belief."""
        try:
            r = call(self.link.plan, "plan", {"action": action_to_wire(action),
                                              "belief": state_to_wire(belief_state(graph))},
                     timeout_s=60.0)
        except CallError as exc:
            return Failure(ErrorCode.MOTION_PLANNING_FAILED, action.target or action.op, str(exc))
        failure = failure_from_wire(r.get("failure"))
        return failure if failure is not None else int(r["plan"])

    def show(self, solution: object) -> None:
        """The sim node already published the plan on /sim/planned_trajectory."""

    def start(self, solution: object) -> None:
        """Start a plan in the sim."""
        self._failure = None
        self.current = int(solution)  # type: ignore[call-overload]
        try:
            call(self.link.start, "start", {"plan": self.current})
        except CallError as exc:
            self._failure = Failure(ErrorCode.MOTION_PLANNING_FAILED, "", str(exc))

    def _execution(self) -> dict[str, Any] | None:
        ex = (self.sim or {}).get("execution")
        return ex if ex and ex.get("plan") == self.current else None

    def step(self) -> ExecStatus:
        """Where execution stands, from the sim's latest state."""
        if self._failure is not None:
            return ExecStatus.FAILED
        if time.monotonic() - self._heard > SIM_SILENT_S:
            self._failure = Failure(ErrorCode.MOTION_PLANNING_FAILED, "",
                                    f"no {self.link.state} for {SIM_SILENT_S:.0f} s")
            return ExecStatus.FAILED
        ex = self._execution()
        return ExecStatus(ex["status"]) if ex else ExecStatus.RUNNING

    def failure(self) -> Failure | None:
        """Why the last execution failed."""
        ex = self._execution()
        return self._failure or (failure_from_wire(ex.get("failure")) if ex else None)

    def preempt(self) -> None:
        """Stop the arm now."""
        try:
            call(self.link.preempt, "preempt", {})
        except CallError as exc:
            rospy.logerr("could not preempt: %s", exc)

    def holding(self) -> str | None:
        """What the hand holds, by the sim's gripper contacts."""
        held = (self.sim or {}).get("held")
        return str(held) if held else None

    def progress(self) -> float:
        """0..1 through the running plan."""
        ex = self._execution()
        return float(ex["progress"]) if ex else 0.0


class DispatcherPart(Part):
    """ActionDispatcher behind /action_dispatcher/{goal,cancel,feedback,result,state}."""

    name = "action_dispatcher"
    rate_hz = 50.0

    def __init__(self, link: names.MotionLink = names.SIM_MOTION) -> None:
        self.mirror = GraphMirror()
        self.motion = RemoteMotion(link)
        self.inbox: queue.Queue[tuple[str, Any]] = queue.Queue()
        self.dispatcher: ActionDispatcher | None = None
        self.requests: dict[int, str] = {}
        """Dispatcher job → the goal's request id, for feedback and result."""
        self._last_state: dict[str, Any] | None = None
        self._state_at = 0.0
        self.session = uuid.uuid4().hex[:8]
        """Changes when the node restarts, so senders know their goals are gone."""
        self.peers = [self.mirror.ready] + [
            Awaited(f"service {service} (the {peer} node)", partial(service_up, service))
            for service, peer in ((link.plan, link.peer), (names.GRAPH_REFRESH, "scene_graph"))]

    def start(self) -> None:
        """Topics; the dispatcher is built once the scene is known."""
        self.mirror.start()
        subscribe(self.motion.link.state, self.motion.link.state_kind, self.motion.take,
                  queue_size=1)
        subscribe(names.DISPATCH_GOAL, "goal", self._on_goal)
        subscribe(names.DISPATCH_CANCEL, "cancel", lambda d: self.inbox.put(("cancel", d)))
        self.feedback_pub = JsonPublisher(names.DISPATCH_FEEDBACK, "feedback", queue_size=50)
        self.result_pub = JsonPublisher(names.DISPATCH_RESULT, "result", queue_size=50)
        self.state_pub = JsonPublisher(names.DISPATCH_STATE, "dispatcher_state", latch=True)

    def _on_goal(self, d: dict[str, Any]) -> None:
        request = str(d["id"])
        actions = [action_from_wire(a) for a in d["actions"]]
        if not actions:
            raise ValueError("a goal needs at least one action")
        self.inbox.put(("goal", (request, str(d.get("source", "ros")), actions)))

    def _build(self) -> bool:
        if not all(peer() for peer in self.peers):
            return False
        assert self.mirror.graph is not None
        self.dispatcher = ActionDispatcher(DispatchPorts(
            self.motion, self.mirror.graph, perceive=self._perceive, publish=self._on_feedback))
        rospy.loginfo("action dispatcher ready")
        return True

    def _perceive(self) -> None:
        try:
            self.mirror.apply(call(names.GRAPH_REFRESH, "refresh", {}))
        except CallError as exc:
            rospy.logwarn("fresh perception failed, using the last belief: %s", exc)

    def _on_feedback(self, fb: Feedback) -> None:
        request = self.requests.get(fb.job, "")
        rospy.loginfo("%s %s%s%s", request, fb.state.value, f" {fb.action}" if fb.action else "",
                      f": {fb.error.value} {fb.message}" if fb.error else "")
        self.feedback_pub.publish({"id": request, **feedback_to_wire(fb)})
        if fb.done:
            self.requests.pop(fb.job, None)
            self.result_pub.publish({"id": request, "job": fb.job, "ok": fb.error is None,
                                     "error": fb.error.value if fb.error else None,
                                     "what": fb.what, "message": fb.message})

    def step(self, dt: float) -> None:
        """Take new goals and cancels, advance the dispatcher, publish its state."""
        if self.dispatcher is None and not self._build():
            self._publish_state()
            return
        d = self.dispatcher
        assert d is not None
        while not self.inbox.empty():
            kind, item = self.inbox.get_nowait()
            if kind == "cancel":
                d.stop()
            else:
                request, source, actions = item
                self.requests[d.submit(actions, source)] = request
                rospy.loginfo("goal %s from %s: %s", request, source,
                              ", ".join(str(a) for a in actions))
        with self.mirror.lock:
            d.step(dt)
        self._publish_state()

    def _publish_state(self) -> None:
        d = self.dispatcher
        state = {"session": self.session, "ready": d is not None,
                 "state": d.state.value if d else "starting",
                 "busy": d.busy if d else True,
                 "request": self.requests.get(d.job.id, "") if d and d.job else "",
                 "action": str(d.action) if d and d.action and d.job else "",
                 "queued": len(d.jobs) if d else 0}
        now = time.monotonic()
        if state != self._last_state or now - self._state_at > 1.0:
            self._last_state, self._state_at = state, now
            self.state_pub.publish(state)
