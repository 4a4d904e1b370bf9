"""The command interpreter: an utterance in, an Interpretation (intent, reply, error) out.

Strips the wake word, answers a pending clarification, routes approvals to a pending rule
draft, and hands everything else to the backend's parsers. Backends share this interface
(`grammar`, the offline default, and `llm`).
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass

from marcer.errors import ErrorCode, Failure, sentence
from marcer.language.intents import (
    ApprovalIntent,
    ClarifyIntent,
    GoalIntent,
    Intent,
    Interpretation,
    RuleAdminIntent,
    RuleDraftIntent,
)
from marcer.language.lexicon import normalize, strip_wake_word
from marcer.language.parser import CommandParser, ParseError
from marcer.language.reference import Context, Resolver, parse_phrase
from marcer.language.rulegen import draft_rule
from marcer.scene.graph import SceneGraph

_YES = re.compile(r"^(?:yes|yeah|yep|yup|sure|ok|okay|correct|right|approve|approved|do it|"
                  r"sounds good|that's right|that is right|go ahead|confirm|affirmative|"
                  r"perfect|great|exactly|good)(?: .*)?$")
_NO = re.compile(r"^(?:no|nope|nah|reject|cancel|never mind|nevermind|forget it|don't|do not|"
                 r"discard)(?: (?:thanks|thank you|forget it|cancel it|never mind))?$")
_ADMIN = re.compile(r"^(?P<op>enable|disable|turn on|turn off|activate|deactivate|pause|resume|"
                    r"delete|remove|forget|drop) (?:the )?(?:rule (?P<num>\w+)|(?P<words>.+?) "
                    r"rule)$")
_MOVE_RULE = re.compile(r"^(?:move|put) (?:the )?(?:rule (?P<num>\w+)|(?P<words>.+?) rule) "
                        r"(?:to )?(?:the )?(?:position )?(?P<to>top|bottom|first|last|front|"
                        r"end|\w+)$")
_RENAME = re.compile(r"^rename (?:the )?(?:rule (?P<num>\w+)|(?P<words>.+?) rule) (?:to|as) "
                     r"(?P<to>.+)$")
_COMMAND_START = re.compile(r"^(?:put|stack|move|pick|place|take|bring|build|make|pour|wipe|"
                            r"unstack|clear|when|whenever|if|every|in \w+|after|at|what|where|"
                            r"stop|wave|go|open|close|i want|disable|enable|delete|remove)\b")
_ADMIN_OPS = {"enable": "enable", "turn on": "enable", "activate": "enable", "resume": "enable",
              "disable": "disable", "turn off": "disable", "deactivate": "disable",
              "pause": "disable", "delete": "remove", "remove": "remove", "forget": "remove",
              "drop": "remove"}

RuleParser = Callable[[str, str, SceneGraph, Resolver], RuleDraftIntent | None]
"""(normalised text, original text, graph, resolver) → a rule draft, or None if not a rule."""


@dataclass
class _Pending:
    """A command waiting for the answer to "which one?"."""

    text: str
    words: str
    candidates: list[str]


class Interpreter:
    """Interprets utterances one after another, remembering the conversation."""

    def __init__(self, graph: SceneGraph, *, wake_word: str = "hey fetch",
                 rule_parser: RuleParser | None = draft_rule):
        self.graph = graph
        self.wake_word = wake_word
        self.context = Context()
        self.rule_parser = rule_parser
        """Stage (a)-(c) rule generation; the grammar's by default, an LLM's when configured."""
        self.pending: _Pending | None = None
        self.draft_pending = False
        """Set by the approval session while a draft waits for yes / no / feedback."""

    def interpret(self, utterance: str) -> Interpretation:
        """What the utterance means now, with the reply to give."""
        raw, woke = strip_wake_word(utterance, self.wake_word)
        text = normalize(raw)
        out = Interpretation(utterance, woke=woke)
        if not text:
            return self._error(out, ParseError(ErrorCode.NOT_UNDERSTOOD, "that"))
        try:
            out.intent = self._intent(text, raw)
        except ParseError as exc:
            return self._error(out, exc, text)
        if isinstance(out.intent, GoalIntent):
            self._remember_goal(out.intent)
        return out

    def interpret_approval(self, utterance: str) -> Interpretation:
        """Read an utterance as the answer to the pending draft: yes, no, or feedback."""
        raw, woke = strip_wake_word(utterance, self.wake_word)
        out = Interpretation(utterance, woke=woke)
        out.intent = self._approval(normalize(raw), raw)
        return out

    def _intent(self, text: str, raw: str) -> Intent:
        if self.pending is not None:
            answered = self._answer(text)
            if answered is not None:
                return answered
            self.pending = None
        if self.draft_pending:
            approval = self._approval(text, raw)
            if approval is not None:
                return approval
        admin = _admin(text)
        if admin is not None:
            return admin
        resolver = Resolver(self.graph, self.context)
        if self.rule_parser is not None:
            draft = self.rule_parser(text, raw, self.graph, resolver)
            if draft is not None:
                return draft
        return CommandParser(resolver).parse(text)

    def _approval(self, text: str, raw: str) -> ApprovalIntent:
        if _YES.match(text) and not re.search(r"\b(?:but|instead|change|make it|use)\b", text):
            return ApprovalIntent("yes", raw)
        if _NO.match(text):
            return ApprovalIntent("no", raw)
        return ApprovalIntent("feedback", raw)

    # -- clarification ----------------------------------------------------------------------
    def _answer(self, text: str) -> Intent | None:
        """Complete the pending command if the text picks one of its candidates."""
        pending = self.pending
        assert pending is not None
        choice = self._choose(text, pending.candidates)
        if choice is None:
            return None
        self.pending = None
        completed = _replace_phrase(pending.text, pending.words, choice)
        self.context.last_set = [c for c in pending.candidates if c != choice]
        return self._intent(completed, completed)

    def _choose(self, text: str, candidates: list[str]) -> str | None:
        if len(text.split()) > 7 or _COMMAND_START.match(text):
            return None  # a new command, not an answer
        t = re.sub(r"^(?:i mean |i meant |the one |it's |it is )", "", text)
        if t in candidates:
            return t
        resolver = Resolver(self.graph, self.context)
        descriptions = resolver.describe_choice(candidates)
        for name, desc in zip(candidates, descriptions, strict=True):
            if t == desc or t == desc.removeprefix("the one ") or f"the {t}" == desc:
                return name
        phrase = parse_phrase(t, self.graph)
        pool = [c for c in candidates if not phrase.colors or self.graph.object(c).color in
                phrase.colors]
        for ext in phrase.extremes:
            pool = resolver._extreme(pool, ext)  # noqa: SLF001 - the same filter, on the choice
        if phrase.name in candidates:
            return phrase.name
        return pool[0] if len(pool) == 1 and (phrase.extremes or phrase.colors) else None

    # -- replies ------------------------------------------------------------------------------
    def _error(self, out: Interpretation, exc: ParseError, text: str = "") -> Interpretation:
        if exc.code is ErrorCode.AMBIGUOUS_REFERENCE and exc.candidates:
            resolver = Resolver(self.graph, self.context)
            options = resolver.describe_choice(exc.candidates)
            question = f"Which {exc.what}: {_or_list(options)}?"
            self.pending = _Pending(text, exc.words or exc.what, list(exc.candidates))
            self.context.last_set = list(exc.candidates)
            out.intent = ClarifyIntent(question, tuple(exc.candidates), exc.words)
            out.reply = question
            out.error = Failure(exc.code, exc.what)
            return out
        what = exc.what
        if exc.code is ErrorCode.NOT_UNDERSTOOD:
            what = f"'{exc.what}'" if exc.what != "that" else "that"
        out.error = Failure(exc.code, what)
        out.reply = sentence(exc.code, what)
        return out

    def _remember_goal(self, intent: GoalIntent) -> None:
        objects = [lit.args[0] for lit in intent.goal.literals if lit.args]
        if objects and objects[-1] in self.graph.objects():
            Resolver(self.graph, self.context).remember(objects[0])


def _admin(text: str) -> RuleAdminIntent | None:
    m = _ADMIN.match(text)
    if m:
        return RuleAdminIntent(_ADMIN_OPS[m.group("op")], m.group("num") or m.group("words"))
    m = _MOVE_RULE.match(text)
    if m:
        return RuleAdminIntent("move", m.group("num") or m.group("words"), m.group("to"))
    m = _RENAME.match(text)
    if m:
        return RuleAdminIntent("rename", m.group("num") or m.group("words"), m.group("to"))
    return None


def _replace_phrase(text: str, words: str, name: str) -> str:
    w = " ".join(words.lower().split())
    if w and w in text:
        return text.replace(w, f"the {name}", 1) if not w.startswith("the ") else \
            text.replace(w, name, 1)
    return text


def _or_list(items: list[str]) -> str:
    return items[0] if len(items) == 1 else ", ".join(items[:-1]) + " or " + items[-1]
