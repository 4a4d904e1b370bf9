"""The rule_monitor node: owns the rules (SQLite, so a restart keeps them) and fires them.

Triggers are watched over a mirror of the scene graph; a firing's actions go to the action
dispatcher as a goal, and its result comes back on /action_dispatcher/result.
"""

from __future__ import annotations

import threading
import time
import uuid
from datetime import datetime
from pathlib import Path
from typing import Any

from marcer.errors import ErrorCode, Failure
from marcer.ros import names
from marcer.ros.codec import action_to_wire
from marcer.ros.env import rospy
from marcer.ros.mirror import GraphMirror
from marcer.ros.node import Part
from marcer.ros.wire import Awaited, JsonPublisher, serve, subscribe
from marcer.rules import RuleMonitor, RuleStore
from marcer.rules.model import Rule

DISPATCHER_SILENT_S = 3.0
"""No dispatcher state for this long: treat it as busy, so no firing is sent into the void."""


class RuleMonitorPart(Part):
    """RuleMonitor + RuleStore behind /rule_monitor/* services and the rules topic."""

    name = "rule_monitor"
    rate_hz = 20.0

    def __init__(self, store_path: str | Path):
        self.store = RuleStore(store_path, shared=True)  # service threads, under self.lock
        self.monitor = RuleMonitor(self.store)
        self.mirror = GraphMirror()
        self.lock = threading.RLock()
        self.firings: dict[str, int] = {}
        """Goal request id → the firing it carries out."""
        self._session = uuid.uuid4().hex[:6]
        self._dispatcher: dict[str, Any] | None = None
        self._heard = 0.0
        self.dispatcher_up = Awaited(
            "the action_dispatcher node (its state and a goal connection) before firing rules",
            self._dispatcher_ready)
        rospy.loginfo("rule store %s: %d rules", store_path, len(self.monitor))

    def start(self) -> None:
        """Services, the rules topic, the dispatcher's state and results."""
        self.mirror.start()
        self.rules_pub = JsonPublisher(names.RULES, "rules", latch=True)
        self.events_pub = JsonPublisher(names.RULE_EVENTS, "rule_events", queue_size=50)
        self.goal_pub = JsonPublisher(names.DISPATCH_GOAL, "goal")
        subscribe(names.DISPATCH_STATE, "dispatcher_state", self._on_dispatcher)
        subscribe(names.DISPATCH_RESULT, "result", self._on_result)
        handlers = {"add": self._add, "remove": self._remove, "enable": self._enable,
                    "disable": self._disable, "rename": self._rename, "reorder": self._reorder,
                    "list": lambda d: self._rules(), "cancel": self._cancel}
        for service in names.RULE_SERVICES:
            serve(names.rule_service(service), f"rules/{service}",
                  self._changing(handlers[service]))
        self._publish_rules()

    # -- services -------------------------------------------------------------------------
    def _changing(self, handler: Any) -> Any:
        def run(d: dict[str, Any]) -> dict[str, Any]:
            with self.lock:
                out = handler(d)
                self._publish_rules()
                return dict(out)
        return run

    def _add(self, d: dict[str, Any]) -> dict[str, Any]:
        rule = Rule.from_json(d["rule"])
        position = d.get("position")
        added = self.monitor.add(rule, int(position) if position is not None else None,
                                 now_s=time.time())
        rospy.loginfo("added rule %s: %s", added.name, added.describe())
        return {"rule": added.to_json()}

    def _remove(self, d: dict[str, Any]) -> dict[str, Any]:
        return {"rule": self.monitor.remove(str(d["name"])).to_json()}

    def _enable(self, d: dict[str, Any]) -> dict[str, Any]:
        return {"rule": self.monitor.enable(str(d["name"])).to_json()}

    def _disable(self, d: dict[str, Any]) -> dict[str, Any]:
        return {"rule": self.monitor.disable(str(d["name"]), str(d.get("reason", ""))).to_json()}

    def _rename(self, d: dict[str, Any]) -> dict[str, Any]:
        return {"rule": self.monitor.rename(str(d["name"]), str(d["new"])).to_json()}

    def _reorder(self, d: dict[str, Any]) -> dict[str, Any]:
        return {"rule": self.monitor.reorder(str(d["name"]), int(d["position"])).to_json()}

    def _cancel(self, d: dict[str, Any]) -> dict[str, Any]:
        return {"dropped": [f.id for f in self.monitor.cancel(str(d.get("reason", "stopped")))]}

    def _rules(self) -> dict[str, Any]:
        return {"rules": [{**r.to_json(), "description": r.describe()}
                          for r in self.monitor.rules()]}

    def _publish_rules(self) -> None:
        self.rules_pub.publish(self._rules())

    # -- the dispatcher -------------------------------------------------------------------
    def _on_dispatcher(self, d: dict[str, Any]) -> None:
        old = self._dispatcher
        if old is not None and old.get("session") != d.get("session"):
            self._abandon("the action dispatcher restarted")
        self._dispatcher, self._heard = d, time.monotonic()

    def _abandon(self, why: str) -> None:
        """Firings sent to a dispatcher that is gone will never report: end them as failed."""
        with self.lock:
            for request, firing in list(self.firings.items()):
                rospy.logwarn("rule firing %s lost: %s", request, why)
                self.monitor.finished(firing, Failure(ErrorCode.PREEMPTED, "", why))
            self.firings.clear()
            self._drain()

    def _dispatcher_ready(self) -> bool:
        d = self._dispatcher
        return (d is not None and bool(d.get("ready")) and self.goal_pub.subscribed()
                and time.monotonic() - self._heard < DISPATCHER_SILENT_S)

    def _dispatcher_busy(self) -> bool:
        if not self._dispatcher_ready():
            if self.dispatcher_up.found:  # it was up and went silent
                self.dispatcher_up.lost()
                self._abandon("the action dispatcher went silent")
            self.dispatcher_up()
            return True
        self.dispatcher_up()
        return bool(self._dispatcher and self._dispatcher.get("busy"))

    def _on_result(self, d: dict[str, Any]) -> None:
        firing = self.firings.pop(str(d["id"]), None)
        if firing is None:
            return
        error = d.get("error")
        with self.lock:
            self.monitor.finished(firing, ErrorCode(error) if error else None)
            self._drain()

    # -- the loop -------------------------------------------------------------------------
    def step(self, dt: float) -> None:
        """Watch triggers over the mirrored scene; send a due firing to the dispatcher."""
        graph = self.mirror.graph
        if graph is None:
            return
        busy = self._dispatcher_busy()
        with self.lock, self.mirror.lock:
            for firing in self.monitor.tick(time.time(), datetime.now(), graph, busy=busy):
                request = f"rule-{self._session}-{firing.id}"
                self.firings[request] = firing.id
                self.goal_pub.publish({"id": request, "source": f"rule {firing.rule}",
                                       "actions": [action_to_wire(a) for a in firing.actions]})
                rospy.loginfo("rule %s fired: %s", firing.rule,
                              "; ".join(str(a) for a in firing.actions))
                # Busy until the dispatcher says otherwise: one firing at a time.
                if self._dispatcher is not None:
                    self._dispatcher = {**self._dispatcher, "busy": True}
            self._drain()

    def _drain(self) -> None:
        events = self.monitor.drain_events()
        for e in events:
            self.events_pub.publish(e.to_json())
        if events:
            self._publish_rules()

    def close(self) -> None:
        """Close the store (everything is already written)."""
        self.store.close()
