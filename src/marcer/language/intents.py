"""What a person's utterance means: typed intents, as the language backends return them."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from marcer.actions import Action
from marcer.errors import Failure
from marcer.planning.goals import Goal


@dataclass(frozen=True)
class GoalIntent:
    """Make these literals true (task-planned)."""

    goal: Goal
    note: str = ""
    """Something the person must be told first (e.g. the LLM was unavailable)."""

    def to_json(self) -> dict[str, Any]:
        """{"type": "goal", "literals": [...]}"""
        return {"type": "goal", "literals": self.goal.to_json()}


@dataclass(frozen=True)
class ActionsIntent:
    """Do these primitive actions in order (pour, wipe, wave, ready, hand)."""

    actions: tuple[Action, ...]
    note: str = ""
    """Something the person must be told first (e.g. the LLM was unavailable)."""

    def to_json(self) -> dict[str, Any]:
        """{"type": "actions", "actions": [["pick", "bottle"], ...]}"""
        return {"type": "actions", "actions": [a.to_json() for a in self.actions]}


@dataclass(frozen=True)
class StopIntent:
    """Stop at once (preempt)."""

    def to_json(self) -> dict[str, Any]:
        """{"type": "stop"}"""
        return {"type": "stop"}


@dataclass(frozen=True)
class QueryIntent:
    """A question about the scene or the rules; the answer is the reply."""

    question: str
    """on | where | holding | rules | see"""
    subject: str | None = None

    def to_json(self) -> dict[str, Any]:
        """{"type": "query", "question": "where", "subject": "cup"}"""
        return {"type": "query", "question": self.question, "subject": self.subject}


@dataclass(frozen=True)
class RuleAdminIntent:
    """Manage rules: list, enable, disable, remove, reorder or rename, by number or words."""

    op: str
    """list | enable | disable | remove | move | rename"""
    rule: str | None = None
    """A rule number ("2") or words from its description ("shelf")."""
    value: str | None = None
    """move: the new position ("1", "top", "bottom"); rename: the new name."""

    def to_json(self) -> dict[str, Any]:
        """{"type": "rule_admin", "op": "disable", "rule": "shelf", "value": null}"""
        return {"type": "rule_admin", "op": self.op, "rule": self.rule, "value": self.value}


@dataclass(frozen=True)
class ClarifyIntent:
    """A question back to the person, with the candidates it chooses between."""

    question: str
    candidates: tuple[str, ...]
    words: str = ""
    """The phrase that was ambiguous."""

    def to_json(self) -> dict[str, Any]:
        """{"type": "clarify", "question": "...", "candidates": [...]}"""
        return {"type": "clarify", "question": self.question,
                "candidates": list(self.candidates)}


@dataclass(frozen=True)
class ApprovalIntent:
    """The answer to a pending rule draft."""

    answer: str
    """yes | no | feedback"""
    text: str = ""

    def to_json(self) -> dict[str, Any]:
        """{"type": "approval", "answer": "feedback", "text": "no, the bottom shelf"}"""
        return {"type": "approval", "answer": self.answer, "text": self.text}


@dataclass(frozen=True)
class RuleDraftIntent:
    """A proposed trigger-action rule, validated by the rules sandbox, waiting for approval."""

    trigger: dict[str, Any]
    """{"class": "zone", "where": "zone 1", "seconds": null, ...}"""
    actions: tuple[Action, ...]
    source: str
    description: str
    name: str = ""
    utterance: str = ""
    rule: Any = None
    """The rules package's Rule, ready for the monitor once approved."""
    note: str = ""
    """Something the person must be told first (e.g. the LLM was unavailable)."""

    def to_json(self) -> dict[str, Any]:
        """{"type": "rule_draft", "trigger": {...}, "actions": [...], "source", "description"}"""
        return {"type": "rule_draft", "trigger": self.trigger,
                "actions": [a.to_json() for a in self.actions], "source": self.source,
                "description": self.description, "name": self.name}


Intent = (GoalIntent | ActionsIntent | StopIntent | QueryIntent | RuleAdminIntent
          | ClarifyIntent | ApprovalIntent | RuleDraftIntent)


@dataclass
class Interpretation:
    """What an utterance meant, what to say back, and the failure if it meant nothing usable."""

    text: str
    intent: Intent | None = None
    reply: str = ""
    error: Failure | None = None
    woke: bool = False
    extra: dict[str, Any] = field(default_factory=dict)

    def to_json(self) -> dict[str, Any]:
        """The `marcer interpret --json` object."""
        return {"intent": self.intent.to_json() if self.intent else None, "reply": self.reply,
                "error": self.error.code.value if self.error else None}
