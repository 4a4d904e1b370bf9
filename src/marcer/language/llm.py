"""The LLM backend: MARCER's three rule-generation stages on any OpenAI-compatible server.

Each stage asks for JSON (schema-constrained where the server supports it, parsed
tolerantly where not), samples n answers (one call each: many local servers ignore n),
and keeps the valid one with the highest mean token log-probability, as MARCER did.
Timeouts and malformed answers are retried; when the server stays unusable the grammar
backend drafts the rule instead and the person is told (LLM_UNAVAILABLE).
"""

from __future__ import annotations

import json
import logging
import math
import os
import re
import time
from dataclasses import dataclass
from typing import Any

from marcer.errors import ErrorCode, sentence
from marcer.language.failures import ParseError
from marcer.language.intents import RuleDraftIntent
from marcer.language.reference import Resolver
from marcer.language.rulegen import draft_rule
from marcer.language.rulegen.prompts import (
    DESCRIPTION_SCHEMA,
    PROGRAM_SCHEMA,
    TRIGGER_SCHEMA,
    ContextBuilder,
    PromptBuilder,
)
from marcer.rules import Rule, UnsafeRuleError, run, trigger_from_json, validate
from marcer.scene.graph import SceneGraph

log = logging.getLogger("marcer.language")
RULE_START = re.compile(r"^(?:when|whenever|if|once|every|each|in \w+|after|at \d|at noon|"
                        r"on (?:mon|tue|wed|thu|fri|sat|sun)|right now|as soon as)\b")


class LlmUnavailable(RuntimeError):
    """The server did not give a usable answer after the retries."""


@dataclass(frozen=True)
class LlmConfig:
    """Where the server is and how to sample; the key comes only from the environment."""

    base_url: str
    model: str = "local"
    samples: int = 5
    """MARCER's n: answers per stage, the most confident valid one is kept."""
    temperature: float = 0.7
    timeout_s: float = 30.0
    retries: int = 2
    max_tokens: int = 256
    retry_after_s: float = 60.0
    """After the server failed, rules go straight to the grammar for this long (wall s), so
    a hung server costs the person its time-outs once, not on every rule."""

    @property
    def api_key(self) -> str:
        """MARCER_LLM_API_KEY or OPENAI_API_KEY; a placeholder for local servers."""
        return os.environ.get("MARCER_LLM_API_KEY") or os.environ.get("OPENAI_API_KEY") or \
            "not-needed"


@dataclass(frozen=True)
class Sample:
    """One answer: its JSON, and its mean token log-probability (-inf when not given)."""

    data: dict[str, Any] | None
    text: str
    mean_logprob: float


def parse_json(text: str) -> dict[str, Any] | None:
    """The first JSON object in a text (fenced or not), or None."""
    cleaned = re.sub(r"^```(?:json)?|```$", "", text.strip(), flags=re.MULTILINE).strip()
    start = cleaned.find("{")
    while start >= 0:
        depth = 0
        for i in range(start, len(cleaned)):
            depth += {"{": 1, "}": -1}.get(cleaned[i], 0)
            if depth == 0:
                try:
                    value = json.loads(cleaned[start:i + 1])
                except json.JSONDecodeError:
                    break
                return value if isinstance(value, dict) else None
        start = cleaned.find("{", start + 1)
    return None


class LlmClient:
    """Chat completions with JSON answers, n samples and log-probability selection."""

    def __init__(self, config: LlmConfig):
        from openai import OpenAI

        self.config = config
        self.client = OpenAI(base_url=config.base_url, api_key=config.api_key,
                             timeout=config.timeout_s, max_retries=0)
        self.calls = 0
        self.failed_calls = 0
        """Calls that raised (timeouts, HTTP errors); each is retried."""
        self._schema_ok = True

    def _call(self, messages: list[dict[str, str]], schema: dict[str, Any]) -> Sample:
        self.calls += 1
        fmt: dict[str, Any] = {"type": "json_object"}
        if self._schema_ok:
            fmt["schema"] = schema
        create: Any = self.client.chat.completions.create
        try:
            resp = create(model=self.config.model, messages=messages,
                          temperature=self.config.temperature, max_tokens=self.config.max_tokens,
                          logprobs=True, top_logprobs=1, response_format=fmt)
        except Exception as exc:  # noqa: BLE001 - any client or server error is retried
            if self._schema_ok and "400" in str(exc):
                self._schema_ok = False  # a server that refuses schemas: ask for plain JSON
                return self._call(messages, schema)
            raise LlmUnavailable(f"{type(exc).__name__}: {exc}") from exc
        choice = resp.choices[0]
        text = choice.message.content or ""
        tokens = (choice.logprobs.content or []) if choice.logprobs else []
        values = [float(t.logprob) for t in tokens if t.logprob is not None]
        mean = sum(values) / len(values) if values else -math.inf
        return Sample(parse_json(text), text, mean)

    def best(self, messages: list[dict[str, str]], schema: dict[str, Any],
             accept: Any) -> tuple[Any, list[Sample]]:
        """Sample n answers; the accepted value of the most confident valid one."""
        samples: list[Sample] = []
        errors = 0
        while len(samples) < self.config.samples:
            try:
                samples.append(self._call(messages, schema))
            except LlmUnavailable:
                errors += 1
                self.failed_calls += 1
                if errors > self.config.retries:
                    raise
        valid = []
        for s in samples:
            try:
                valid.append((s.mean_logprob, accept(s.data)))
            except UnsafeRuleError as exc:
                # The model wrote a program the sandbox refuses: the other samples may pass.
                log.warning("llm: a sample's rule program refused by the sandbox (%s): %s",
                            ErrorCode.UNSAFE_RULE.value, exc,
                            extra={"code": ErrorCode.UNSAFE_RULE})
            except (ValueError, TypeError, KeyError, ParseError) as exc:
                log.info("llm: a sample was not usable (%s: %s)", type(exc).__name__, exc)
        if not valid:
            raise LlmUnavailable(f"no valid answer among {len(samples)} samples")
        return max(valid, key=lambda v: v[0])[1], samples


class LlmRuleGenerator:
    """The LLM backend's rule_parser for the Interpreter, with the grammar as fallback."""

    def __init__(self, config: LlmConfig):
        self.config = config
        self.client = LlmClient(config)
        self.last_error: str | None = None
        self._down_until = -math.inf
        """Until when (time.monotonic) the server is left alone after it failed."""
        self._told = False
        """Whether the person has heard that the server is unavailable in this outage."""

    def __call__(self, text: str, raw: str, graph: SceneGraph,
                 resolver: Resolver) -> RuleDraftIntent | None:
        """A rule draft from the LLM, or from the grammar (told once per outage) if it fails."""
        if not RULE_START.match(text):
            return None
        if time.monotonic() >= self._down_until:
            try:
                intent = self.generate(raw, graph, resolver)
            except LlmUnavailable as exc:
                self.last_error = str(exc)
                self._down_until = time.monotonic() + self.config.retry_after_s
                log.warning("llm: unavailable (%s); the grammar drafts rules for %g s",
                            exc, self.config.retry_after_s)
            else:
                self._told = False
                return intent
        draft = draft_rule(text, raw, graph, resolver)
        if draft is None:
            return None
        note = "" if self._told else sentence(ErrorCode.LLM_UNAVAILABLE, "the built-in grammar")
        self._told = True
        return RuleDraftIntent(draft.trigger, draft.actions, draft.source, draft.description,
                               draft.name, draft.utterance, draft.rule, note=note)

    def generate(self, utterance: str, graph: SceneGraph, resolver: Resolver) -> RuleDraftIntent:
        """Stages (a), (b), (c) on the server; every program passes the sandbox."""
        prompts = PromptBuilder(ContextBuilder(graph).build())
        trig_json, _ = self.client.best(prompts.trigger(utterance), TRIGGER_SCHEMA,
                                        lambda d: _trigger(d, graph))
        trigger = trigger_from_json(trig_json)

        def accept_program(d: dict[str, Any]) -> tuple[str, Any]:
            source = str(d["source"])
            program = validate(source)
            result = run(program, graph, trigger)
            if result.refusal is not None:
                raise ValueError(result.refusal.detail)
            return source, program

        (source, program), _ = self.client.best(prompts.program(utterance, trig_json),
                                                PROGRAM_SCHEMA, accept_program)
        description, _ = self.client.best(prompts.description(utterance, source),
                                          DESCRIPTION_SCHEMA, _description)
        name = program.name
        preview = tuple(run(program, graph, trigger).actions)
        rule = Rule(name, trigger, source=source, actions=preview, utterance=utterance,
                    description=description, extra={"backend": "llm",
                                                     "action_text": trig_json["actions_text"]})
        return RuleDraftIntent(trigger.to_json(), preview, source, description, name, utterance,
                               rule)


def _trigger(d: dict[str, Any] | None, graph: SceneGraph) -> dict[str, Any]:
    """Accept a stage (a) answer only if it is a valid trigger over known places."""
    if not isinstance(d, dict) or not isinstance(d.get("actions_text"), str):
        raise ValueError("not a trigger")
    clean = {k: v for k, v in d.items() if v is not None}
    trigger_from_json(clean)
    where = clean.get("where")
    if where is not None and graph.resolve(str(where)) is None:
        raise ValueError(f"unknown place {where!r}")
    return clean


def _description(d: dict[str, Any] | None) -> str:
    text = str((d or {})["description"]).strip()
    if not text or len(text) > 300:
        raise ValueError("not a sentence")
    return text if text.endswith(".") else text + "."

