"""The approval session: a rule draft is shown, then approved, rejected or revised."""

from __future__ import annotations

from dataclasses import dataclass

from marcer.errors import ErrorCode, sentence
from marcer.language.failures import ParseError
from marcer.language.intents import ApprovalIntent, RuleDraftIntent
from marcer.language.lexicon import normalize
from marcer.language.reference import Resolver
from marcer.language.rulegen import revise_draft
from marcer.rules import Rule
from marcer.rules.book import RuleBook
from marcer.scene.graph import SceneGraph


@dataclass
class ApprovalResult:
    """What an answer did: the reply, an error code, the new draft or the added rule."""

    reply: str
    error: ErrorCode | None = None
    draft: RuleDraftIntent | None = None
    added: Rule | None = None


class ApprovalSession:
    """Holds at most one pending draft; answers go to the Rule Monitor."""

    def __init__(self, monitor: RuleBook, graph: SceneGraph):
        self.monitor, self.graph = monitor, graph
        self.pending: RuleDraftIntent | None = None

    def propose(self, draft: RuleDraftIntent) -> str:
        """Show a draft; returns the question to ask."""
        self.pending = draft
        return self.question(draft)

    @staticmethod
    def question(draft: RuleDraftIntent) -> str:
        """What the person is asked about a draft."""
        note = f"{draft.note} " if draft.note else ""
        return f"{note}{draft.description} Shall I add this rule?"

    def answer(self, approval: ApprovalIntent, resolver: Resolver,
               now_s: float | None = None) -> ApprovalResult:
        """Approve (the rule goes to the monitor), reject, or revise by feedback."""
        draft = self.pending
        if draft is None:
            return ApprovalResult("There is no rule waiting for approval.",
                                  ErrorCode.NOT_UNDERSTOOD)
        if approval.answer == "yes":
            rule = draft.rule.with_(name=self._free_name(draft.rule.name))
            added = self.monitor.add(rule, now_s=now_s)
            self.pending = None
            return ApprovalResult(f"Okay, I added the rule: {added.describe()}", added=added)
        if approval.answer == "no":
            self.pending = None
            return ApprovalResult(sentence(ErrorCode.RULE_REJECTED, draft.name),
                                  ErrorCode.RULE_REJECTED)
        try:
            revised = revise_draft(draft, normalize(approval.text), self.graph, resolver)
        except ParseError:
            revised = None
        if revised is None:
            return ApprovalResult("Sorry, I did not understand the change. Say yes to add the "
                                  "rule, no to drop it, or tell me what to change.",
                                  ErrorCode.NOT_UNDERSTOOD, draft)
        return ApprovalResult(self.propose(revised), draft=revised)

    def _free_name(self, name: str) -> str:
        if name not in self.monitor:
            return name
        k = 2
        while f"{name}_{k}" in self.monitor:
            k += 1
        return f"{name}_{k}"
