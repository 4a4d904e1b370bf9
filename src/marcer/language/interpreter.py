"""The command interpreter: an utterance in, an Interpretation (intent, reply, error) out.

Strips the wake word, answers a pending clarification, routes approvals to a pending rule
draft, and hands everything else to the backend's parsers. Backends share this interface
(`grammar`, the offline default, and `llm`).
"""

from __future__ import annotations

import json
import logging
import re
from collections.abc import Callable
from dataclasses import dataclass

from marcer.errors import ErrorCode, Failure, default_what, sentence
from marcer.language.admin import parse_admin
from marcer.language.corrections import other_object_words, with_object
from marcer.language.failures import ParseError
from marcer.language.intents import (
    ApprovalIntent,
    ClarifyIntent,
    GoalIntent,
    Intent,
    Interpretation,
)
from marcer.language.lexicon import normalize, strip_wake_word
from marcer.language.parser import CommandParser
from marcer.language.reference import Context, Resolver, parse_phrase
from marcer.language.rulegen import draft_rule
from marcer.language.verbs import starts_command
from marcer.scene.graph import SceneGraph

log = logging.getLogger("marcer.language")

MAX_UTTERANCE_CHARS = 400
"""Longer input is no spoken command (the corpora's longest is 114): the parser's phrase
matching grows faster than the length, and 10 kB took seconds (found by tests/fuzz)."""
_YES = re.compile(r"^(?:yes|yeah|yep|yup|sure|ok|okay|correct|right|approve|approved|do it|"
                  r"(?:sounds|looks|seems) (?:good|great|perfect|fine|right|ok|okay)|"
                  r"that's right|that is right|go ahead|confirm|affirmative|"
                  r"perfect|great|exactly|good)(?: .*)?$")
_NO = re.compile(r"^(?:no|nope|nah|reject|cancel|never mind|nevermind|forget it|don't|do not|"
                 r"discard)(?: (?:thanks|thank you|forget it|cancel it|never mind|no|"
                 r"please|do not|don't))*$")
_NEW_SENTENCE = frozenset({"when", "whenever", "if", "every", "in", "after", "at", "what",
                           "where", "which", "i", "disable", "enable", "delete", "rename"})
"""First words that start a new command rather than answer "which one?"."""
_CHOICE_LEAD = re.compile(r"^(?:i mean |i meant |i said |no |sorry |oh |um |the one |it is |"
                          r"that is |on |in |onto |to |put it on |put it in )+")

RuleParser = Callable[[str, str, SceneGraph, Resolver], Intent | None]
"""(normalised text, original text, graph, resolver) → the intent, or None to leave the text
to the command parser. The grammar's (`draft_rule`) gives rule drafts only; the LLM
backend's (`language.llm.LlmBackend`) reads every command."""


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
        """Stage (a)-(c) generation: the grammar's rules by default; with the LLM backend,
        every command that is not an answer, a rule edit, a stop or a question."""
        self.pending: _Pending | None = None
        self.last_goal: GoalIntent | None = None
        """The last goal understood, for a follow-up that names another object."""
        self.draft_pending = False
        """Set by the approval session while a draft waits for yes / no / feedback."""

    def interpret(self, utterance: str) -> Interpretation:
        """What the utterance means now, with the reply to give."""
        out = self._interpret(utterance)
        if log.isEnabledFor(logging.INFO):
            meaning = (f"{out.error.code.value} {out.error.what}" if out.error is not None
                       else json.dumps(out.intent.to_json()) if out.intent is not None else "-")
            log.info("%r means %s", utterance, meaning)
        return out

    def _interpret(self, utterance: str) -> Interpretation:
        if len(utterance) > MAX_UTTERANCE_CHARS:
            return self._error(Interpretation(utterance),
                               ParseError(ErrorCode.NOT_UNDERSTOOD, "that"))
        raw, woke = strip_wake_word(utterance, self.wake_word)
        text = normalize(raw)
        out = Interpretation(utterance, woke=woke)
        if not text and self.draft_pending and raw.strip(" ,.!?"):
            out.intent = self._approval(_plain(raw), raw)
            return out
        if not text:
            return self._error(out, ParseError(ErrorCode.NOT_UNDERSTOOD, "that"))
        try:
            out.intent = self._intent(text, raw)
        except ParseError as exc:
            return self._error(out, exc, text, raw)
        if isinstance(out.intent, GoalIntent):
            self._remember_goal(out.intent)
            self.last_goal = out.intent
        return out

    def interpret_approval(self, utterance: str) -> Interpretation:
        """Read an utterance as the answer to the pending draft: yes, no, or feedback."""
        raw, woke = strip_wake_word(utterance, self.wake_word)
        out = Interpretation(utterance, woke=woke)
        out.intent = self._approval(_plain(raw), raw)
        return out

    def _intent(self, text: str, raw: str) -> Intent:
        if self.pending is not None:
            answered = self._answer(text)
            if answered is not None:
                return answered
            self.pending = None
        if self.draft_pending:
            approval = self._approval(_plain(raw), raw)
            if approval is not None:
                return approval
        admin = parse_admin(text)
        if admin is not None:
            return admin
        resolver = Resolver(self.graph, self.context)
        if self.rule_parser is not None:
            found = self.rule_parser(text, raw, self.graph, resolver)
            if found is not None:
                return found
        parser = CommandParser(resolver)
        try:
            return parser.parse(text)
        except ParseError as exc:
            corrected = self._correction(text, parser) \
                if exc.code is ErrorCode.NOT_UNDERSTOOD else None
            if corrected is None:
                raise
            return corrected

    def _correction(self, text: str, parser: CommandParser) -> GoalIntent | None:
        """A noun phrase that takes back the last goal's object ("actually, the other one",
        "no, the blue one"): the same goal for that object. A bare "the blue one" is not one:
        a misheard command must not redo the last."""
        words = other_object_words(text)
        taken_back = words != text or re.search(r"\bother\b", words) is not None
        if self.last_goal is None or not taken_back or not words or \
                starts_command(words.split()) or len(words.split()) > 6 or \
                words.split()[0] in _NEW_SENTENCE:
            return None
        try:
            name = parser.one(words)
        except ParseError:
            return None
        log.info("%r takes back %s for %s", text, self.last_goal.to_json(), name)
        return with_object(self.last_goal, name)

    def _approval(self, text: str, raw: str) -> ApprovalIntent:
        text = re.sub(r"^(?:oh |well |um |uh |hmm |okay so |so )+", "", text)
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
        words = text.split()
        if len(words) > 7 or starts_command(words) or words[0] in _NEW_SENTENCE:
            return None  # a new command, not an answer
        t = _CHOICE_LEAD.sub("", text).removeprefix("the ").strip()
        t = re.sub(r" (?:one|please|thanks|instead)$", "", t)
        if t in candidates:
            return t
        if not any(c in self.graph.objects() for c in candidates):
            return _choose_place(Resolver(self.graph).places(t), t, candidates)
        phrase = parse_phrase(t, self.graph)
        resolver = Resolver(self.graph, Context())
        fits = [c for c in resolver.candidates(phrase, self.graph.object(candidates[0]).kind)
                if c in candidates]
        if len(fits) == 1 and (phrase.size or phrase.colors or phrase.extremes or phrase.name):
            return fits[0]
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
    def _error(self, out: Interpretation, exc: ParseError, text: str = "",
               raw: str = "") -> Interpretation:
        if exc.code is ErrorCode.AMBIGUOUS_REFERENCE and exc.candidates:
            resolver = Resolver(self.graph, self.context)
            places = not any(c in self.graph.objects() for c in exc.candidates)
            options = [f"the {c}" if not c.startswith("zone") else c for c in exc.candidates] \
                if places else resolver.describe_choice(exc.candidates)
            question = f"Which {exc.what}: {_or_list(options)}?"
            self.pending = _Pending(text, exc.words or exc.what, list(exc.candidates))
            self.context.last_set = list(exc.candidates)
            out.intent = ClarifyIntent(question, tuple(exc.candidates), exc.words)
            out.reply = question
            out.error = Failure(exc.code, exc.what)
            return out
        what = exc.what if exc.fixed else _said(exc.what, raw or out.text, self.graph)
        if exc.code is ErrorCode.NOT_UNDERSTOOD:
            quoted = " ".join(raw.split()).strip(" ,.!?")
            what = f"'{quoted}'" if quoted else "that"
        elif what is None:
            what = default_what(exc.code)
        out.error = Failure(exc.code, what)
        out.reply = sentence(exc.code, what)
        return out

    def _remember_goal(self, intent: GoalIntent) -> None:
        objects = [lit.args[0] for lit in intent.goal.literals if lit.args]
        if objects and objects[-1] in self.graph.objects():
            Resolver(self.graph, self.context).remember(objects[0])


def _plain(raw: str) -> str:
    """Lower case, punctuation dropped, nothing else changed (for yes / no answers)."""
    return " ".join(re.sub(r"[^a-z0-9' ]+", " ", raw.lower().replace("’", "'")).split())


def _words(text: str) -> set[str]:
    return set(re.sub(r"[^a-z0-9 ]+", " ", text.lower().replace("'", " ")).split())


def _said(what: str, raw: str, graph: SceneGraph) -> str | None:
    """The error's words if the person said them (or they name a thing in the scene); None
    when they are the parser's own leftovers, which a reply must never echo."""
    names = {w for n in [*graph.objects(), *graph.regions, *graph.zones] for w in n.split()}
    extra = _words(what) - _words(raw) - names - {"the", "a", "an"}
    return None if extra else what


def _choose_place(named: list[str], text: str, candidates: list[str]) -> str | None:
    """ "the right one", "top", "zone 2": the one candidate among the places the words name
    (read as any place phrase is), or the middle of three."""
    hits = [c for c in named if c in candidates]
    if len(hits) == 1:
        return hits[0]
    if "middle" in text.split() and len(candidates) == 3:
        return sorted(candidates)[1]
    return None


def _replace_phrase(text: str, words: str, name: str) -> str:
    w = " ".join(words.lower().split())
    if w and w in text:
        return text.replace(w, f"the {name}", 1) if not w.startswith("the ") else \
            text.replace(w, name, 1)
    return text


def _or_list(items: list[str]) -> str:
    return items[0] if len(items) == 1 else ", ".join(items[:-1]) + " or " + items[-1]
