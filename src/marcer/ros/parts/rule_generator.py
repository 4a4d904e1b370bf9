"""The rule_generator node: what the person says becomes goals, rule drafts and answers.

It hears /user_input/speech, interprets over a mirror of the scene graph (grammar or LLM rule
generator), sends goals to the action dispatcher, keeps the pending draft (state on
/rule_generator/state, answer it by voice or the /rule_generator/approve service) and adds
approved rules through the rule monitor's services. Replies go to /user_output/speech.
"""

from __future__ import annotations

import queue
import threading
import time
import uuid
from typing import Any

from marcer.actions import Action
from marcer.config import Settings
from marcer.conversation import respond
from marcer.language.approval import ApprovalSession
from marcer.language.backends import rule_parser_for
from marcer.language.interpreter import Interpreter
from marcer.planning.goals import Goal
from marcer.ros import names
from marcer.ros.codec import action_to_wire
from marcer.ros.env import rospy
from marcer.ros.mirror import GraphMirror
from marcer.ros.node import Part
from marcer.ros.wire import CallError, JsonPublisher, call, serve, subscribe
from marcer.rules.model import Rule
from marcer.scene.graph import SceneGraph


class RemoteRules:
    """The RuleBook over the rule monitor's services (a CallError becomes a ValueError)."""

    def _call(self, service: str, data: dict[str, Any]) -> dict[str, Any]:
        try:
            return call(names.rule_service(service), f"rules/{service}", data)
        except CallError as exc:
            raise ValueError(str(exc)) from None

    def _rule(self, service: str, data: dict[str, Any]) -> Rule:
        return Rule.from_json(self._call(service, data)["rule"])

    def add(self, rule: Rule, position: int | None = None, now_s: float | None = None) -> Rule:
        """Add a rule on the monitor."""
        return self._rule("add", {"rule": rule.to_json(), "position": position})

    def remove(self, name: str) -> Rule:
        """Delete a rule."""
        return self._rule("remove", {"name": name})

    def enable(self, name: str) -> Rule:
        """Turn a rule on."""
        return self._rule("enable", {"name": name})

    def disable(self, name: str, reason: str = "") -> Rule:
        """Turn a rule off."""
        return self._rule("disable", {"name": name, "reason": reason})

    def rename(self, old: str, new: str) -> Rule:
        """Rename a rule."""
        return self._rule("rename", {"name": old, "new": new})

    def reorder(self, name: str, position: int) -> Rule:
        """Move a rule to a position (0 = first)."""
        return self._rule("reorder", {"name": name, "position": position})

    def rules(self) -> list[Rule]:
        """Every rule in priority order."""
        return [Rule.from_json(r) for r in self._call("list", {})["rules"]]

    def get(self, name: str) -> Rule:
        """One rule by name."""
        for r in self.rules():
            if r.name == name:
                return r
        raise KeyError(f"no rule named {name!r}")

    def __contains__(self, name: object) -> bool:
        return any(r.name == name for r in self.rules())


class RuleGeneratorPart(Part):
    """The conversation: Interpreter + ApprovalSession, acting through ROS."""

    name = "rule_generator"
    rate_hz = 20.0

    def __init__(self, settings: Settings | None = None):
        self.settings = settings or Settings()
        self.mirror = GraphMirror()
        self.rules = RemoteRules()
        self.inbox: queue.Queue[dict[str, Any]] = queue.Queue()
        self.lock = threading.Lock()
        self.interpreter: Interpreter | None = None
        self._approval: ApprovalSession | None = None
        self.last: dict[str, Any] = {}

    # -- the conversation's ports ------------------------------------------------------------
    @property
    def graph(self) -> SceneGraph:
        """The mirrored belief."""
        assert self.mirror.graph is not None
        return self.mirror.graph

    @property
    def approval(self) -> ApprovalSession:
        """The pending draft."""
        assert self._approval is not None
        return self._approval

    def achieve(self, goal: Goal, source: str = "command") -> str:
        """Send a goal to the dispatcher; returns its request id."""
        return self.do([Action("achieve", goal=goal)], source)

    def do(self, actions: list[Action], source: str = "command") -> str:
        """Send an action list to the dispatcher; returns its request id."""
        request = f"say-{uuid.uuid4().hex[:8]}"
        self.goal_pub.publish({"id": request, "source": source,
                               "actions": [action_to_wire(a) for a in actions]})
        return request

    def stop(self) -> None:
        """Cancel the dispatcher and the monitor's queued firings."""
        self.cancel_pub.publish({})
        try:
            call(names.rule_service("cancel"), "rules/cancel", {"reason": "stopped"})
        except CallError as exc:
            rospy.logwarn("could not cancel queued rule firings: %s", exc)

    def now_s(self) -> float:
        """Rules count wall-clock seconds over ROS."""
        return time.time()

    # -- ROS ----------------------------------------------------------------------------
    def start(self) -> None:
        """Topics and the approval service."""
        self.mirror.start()
        self.goal_pub = JsonPublisher(names.DISPATCH_GOAL, "goal")
        self.cancel_pub = JsonPublisher(names.DISPATCH_CANCEL, "cancel")
        self.reply_pub = JsonPublisher(names.USER_OUTPUT, "reply")
        self.state_pub = JsonPublisher(names.GENERATOR_STATE, "generator_state", latch=True)
        subscribe(names.USER_INPUT, "user_input", self._on_input)
        serve(names.GENERATOR_APPROVE, "approve", self._approve)

    def _on_input(self, d: dict[str, Any]) -> None:
        text = d["text"]
        if not isinstance(text, str) or not text.strip():
            raise ValueError("'text' must be a non-empty string")
        self.inbox.put(d)

    def _approve(self, d: dict[str, Any]) -> dict[str, Any]:
        answer = d["answer"]
        if not isinstance(answer, str) or not answer.strip():
            raise ValueError("'answer' must be yes, no, or what to change")
        if not self._ready():
            raise ValueError("the rule generator is still waiting for the scene")
        return self._say(answer, approval=True)

    def _ready(self) -> bool:
        if self.interpreter is None and self.mirror.ready():
            graph = self.graph
            self.interpreter = Interpreter(graph, wake_word=self.settings.wake_word,
                                           rule_parser=rule_parser_for(self.settings))
            self._approval = ApprovalSession(self.rules, graph)
            self._publish_state()
            rospy.loginfo("rule generator ready")
        return self.interpreter is not None

    def step(self, dt: float) -> None:
        """Answer what was heard, in order."""
        if not self._ready():
            return
        while not self.inbox.empty():
            d = self.inbox.get_nowait()
            self._say(str(d["text"]), approval=bool(d.get("approval", False)))

    def _say(self, text: str, approval: bool = False) -> dict[str, Any]:
        assert self.interpreter is not None
        with self.lock, self.mirror.lock:
            r = respond(text, self.interpreter, self, approval=approval)
        rospy.loginfo("heard %r → %s", text, r.text)
        self.last = {"heard": text, "reply": r.text,
                     "error": r.error.value if r.error else None, "intent": r.intent}
        self.reply_pub.publish({"text": r.text, "error": self.last["error"]})
        self._publish_state()
        return self.last

    def _publish_state(self) -> None:
        pending = self._approval.pending if self._approval else None
        self.state_pub.publish({
            "ready": self.interpreter is not None, "last": self.last,
            "pending": None if pending is None else {
                **pending.to_json(), "question": ApprovalSession.question(pending)}})
