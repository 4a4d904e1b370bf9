"""What an utterance leads to: interpret it, act through the ports, and say what happened.

Shared by the one-process System and the ROS rule-generator node, so both answer alike.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Protocol

from marcer.actions import Action
from marcer.errors import ErrorCode
from marcer.language.answers import answer
from marcer.language.approval import ApprovalSession
from marcer.language.intents import (
    ActionsIntent,
    ApprovalIntent,
    GoalIntent,
    Interpretation,
    QueryIntent,
    RuleAdminIntent,
    RuleDraftIntent,
    StopIntent,
)
from marcer.language.interpreter import Interpreter
from marcer.language.reference import Resolver
from marcer.planning.goals import Goal
from marcer.rules.book import RuleBook
from marcer.rules_admin import administer, list_rules
from marcer.scene.graph import SceneGraph


class Ports(Protocol):
    """Where the conversation's decisions go."""

    @property
    def graph(self) -> SceneGraph:
        """The belief that references resolve against."""

    @property
    def rules(self) -> RuleBook:
        """The Rule Monitor, local or remote."""

    @property
    def approval(self) -> ApprovalSession:
        """The pending rule draft, if any."""

    def achieve(self, goal: Goal, source: str = "command") -> object:
        """Queue a goal for the dispatcher."""

    def do(self, actions: list[Action], source: str = "command") -> object:
        """Queue primitive actions for the dispatcher."""

    def stop(self) -> None:
        """Preempt the robot and drop queued rule firings."""

    def now_s(self) -> float:
        """The clock rules count from."""


@dataclass
class Reply:
    """The interpretation, what to say back, the error code, and the intent as JSON."""

    interpretation: Interpretation
    text: str
    error: ErrorCode | None
    intent: dict[str, Any] | None


def respond(text: str, interpreter: Interpreter, ports: Ports, approval: bool = False) -> Reply:
    """Interpret an utterance and act on it at once.

    With approval, the text answers the pending rule draft whatever it looks like.
    """
    interpreter.draft_pending = ports.approval.pending is not None
    interp = (interpreter.interpret_approval(text) if approval
              else interpreter.interpret(text))
    intent = interp.intent
    reply, error = interp.reply, interp.error.code if interp.error else None
    if isinstance(intent, GoalIntent):
        ports.achieve(intent.goal, source="speech")
        reply = f"{intent.note} Okay." if intent.note else "Okay."
    elif isinstance(intent, ActionsIntent):
        ports.do(list(intent.actions), source="speech")
        reply = f"{intent.note} Okay." if intent.note else "Okay."
    elif isinstance(intent, StopIntent):
        ports.stop()
        reply = "Stopping."
    elif isinstance(intent, QueryIntent):
        reply = list_rules(ports.rules) if intent.question == "rules" else \
            answer(intent, ports.graph)
    elif isinstance(intent, RuleDraftIntent):
        reply = ports.approval.propose(intent)
    elif isinstance(intent, ApprovalIntent):
        result = ports.approval.answer(intent, Resolver(ports.graph), now_s=ports.now_s())
        reply, error = result.reply, result.error
        intent = result.draft or intent
    elif isinstance(intent, RuleAdminIntent):
        reply, error = administer(ports.rules, intent)
    interpreter.draft_pending = ports.approval.pending is not None
    return Reply(interp, reply, error, intent.to_json() if intent else None)
