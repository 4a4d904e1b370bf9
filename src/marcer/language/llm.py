"""The LLM backend: every command through MARCER's three stages on an OpenAI-compatible server.

Stage (a) classifies the trigger (`none` for a command to run now), stage (b) writes the
rule program, stage (c) the sentence the person approves. Each stage asks for JSON in the
most structured form the server takes (a llama.cpp GBNF grammar over the scene's names
when configured, else OpenAI `response_format` json_schema, else llama.cpp's json_object
with a schema, else plain text parsed tolerantly), samples n answers (one call each: many
local servers ignore n) and keeps a valid one: the highest mean token log-probability
where the server gives log-probabilities (as MARCER did), else the most common valid
answer. A program is valid when the sandbox accepts it, every name it uses resolves in the
scene and a run over the scene now breaks no precondition. A program with no trigger runs
at once (an `ActionsIntent`); any other is a rule draft for approval.

Stop and questions stay with the grammar (they must not wait on a server). When the
server is unreachable or answers nothing valid, the grammar reads the command instead and
the person is told once, in one fixed sentence, until the server works again.
"""

from __future__ import annotations

import ast
import json
import logging
import math
import os
import re
import time
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from enum import StrEnum
from typing import Any

from marcer.actions import OBJECT, PLACE, Action, ArgKind
from marcer.errors import ErrorCode, sentence
from marcer.language.failures import ParseError
from marcer.language.intents import (
    ActionsIntent,
    GoalIntent,
    Intent,
    QueryIntent,
    RuleDraftIntent,
    StopIntent,
)
from marcer.language.parser import CommandParser
from marcer.language.reference import Resolver
from marcer.language.rulegen import draft_rule
from marcer.language.rulegen.gbnf import description_grammar, program_grammar, trigger_grammar
from marcer.language.rulegen.prompts import (
    DESCRIPTION_SCHEMA,
    PROGRAM_SCHEMA,
    TRIGGER_SCHEMA,
    ContextBuilder,
    PromptBuilder,
)
from marcer.rules import NoTrigger, Program, Rule, UnsafeRuleError, run, trigger_from_json, validate
from marcer.rules.model import Trigger
from marcer.rules.program import RULE_ACTIONS
from marcer.scene.graph import SceneGraph

log = logging.getLogger("marcer.language")
UNAVAILABLE = sentence(ErrorCode.LLM_UNAVAILABLE, "the built-in grammar")
"""The one sentence the person hears when the grammar stands in for the server."""


class LlmUnavailable(RuntimeError):
    """The server did not give a usable answer after the retries."""


class Structured(StrEnum):
    """How a stage asks for its JSON, from the most constrained form down."""

    GRAMMAR = "grammar"
    """llama.cpp's `grammar` (GBNF over the scene's names): only valid shapes and names."""
    JSON_SCHEMA = "json_schema"
    """OpenAI's `response_format` {"type": "json_schema"} (OpenAI, vLLM, Ollama)."""
    JSON_OBJECT = "json_object"
    """llama.cpp / llama-cpp-python's {"type": "json_object", "schema": ...}."""
    NONE = "none"
    """No constraint: the answer is parsed tolerantly."""
    AUTO = "auto"
    """Start at json_schema and step down each time the server refuses the form."""


_LOWER = {Structured.GRAMMAR: Structured.JSON_SCHEMA, Structured.JSON_SCHEMA:
          Structured.JSON_OBJECT, Structured.JSON_OBJECT: Structured.NONE}
"""The next form to try when a server answers a request's form with an HTTP error."""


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
    """After the server failed, commands go straight to the grammar for this long (wall s),
    so a hung server costs the person its time-outs once, not on every command."""
    structured: Structured = Structured.AUTO
    fallback: bool = True
    """Whether the grammar reads a command the server could not (off to score a model)."""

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


@dataclass(frozen=True)
class StageTrace:
    """How one stage went: samples asked for, how many were valid, how one was chosen."""

    stage: str
    """trigger | program | description"""
    samples: int
    valid: int
    ranked_by: str
    """logprob (the highest mean token log-probability) or consistency (the most common)."""
    form: str
    """The Structured form of the last request."""


@dataclass(frozen=True)
class Choice:
    """What a stage kept, and its trace."""

    value: Any
    trace: StageTrace
    samples: list[Sample] = field(default_factory=list)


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
                    # strict=False: raw newlines inside strings, as small models write
                    # a program's lines, are read as the escapes they mean.
                    value = json.loads(cleaned[start:i + 1], strict=False)
                except json.JSONDecodeError:
                    break
                return value if isinstance(value, dict) else None
        start = cleaned.find("{", start + 1)
    return None


def _json_key(value: Any) -> str:
    return json.dumps(value, sort_keys=True, default=str)


class LlmClient:
    """Chat completions with JSON answers, n samples and the choice among them."""

    def __init__(self, config: LlmConfig):
        from openai import OpenAI

        self.config = config
        self.client = OpenAI(base_url=config.base_url, api_key=config.api_key,
                             timeout=config.timeout_s, max_retries=0)
        self.calls = 0
        self.failed_calls = 0
        """Calls that raised (timeouts, HTTP errors); each is retried."""
        self.form: Structured = Structured.JSON_SCHEMA \
            if config.structured is Structured.AUTO \
            else config.structured
        """The form requests take now; lowered for good when the server refuses one."""
        self._logprobs = True

    def _format(self, schema: dict[str, Any], grammar: str | None) -> dict[str, Any]:
        if self.form is Structured.GRAMMAR and grammar is not None:
            return {"extra_body": {"grammar": grammar}}
        if self.form is Structured.JSON_SCHEMA:
            return {"response_format": {"type": "json_schema", "json_schema": {
                "name": "answer", "schema": schema}}}
        if self.form in (Structured.JSON_OBJECT, Structured.GRAMMAR):
            return {"response_format": {"type": "json_object", "schema": schema}}
        return {}

    def _call(self, messages: list[dict[str, str]], schema: dict[str, Any],
              grammar: str | None) -> Sample:
        from openai import APIStatusError

        self.calls += 1
        extra: dict[str, Any] = {"logprobs": True, "top_logprobs": 1} if self._logprobs else {}
        create: Any = self.client.chat.completions.create
        try:
            resp = create(model=self.config.model, messages=messages,
                          temperature=self.config.temperature, max_tokens=self.config.max_tokens,
                          **extra, **self._format(schema, grammar))
        except APIStatusError as exc:
            # A server that does not take this form of request (OpenAI refuses `grammar`,
            # llama-cpp-python answers json_schema with HTTP 500): ask in a plainer form.
            if exc.status_code in (400, 422, 500) and self.form in _LOWER:
                log.info("llm: the server refused %s (HTTP %d); trying %s", self.form.value,
                         exc.status_code, _LOWER[self.form].value)
                self.form = _LOWER[self.form]
                return self._call(messages, schema, grammar)
            if exc.status_code in (400, 422) and self._logprobs:
                self._logprobs = False
                return self._call(messages, schema, grammar)
            raise LlmUnavailable(f"HTTP {exc.status_code}: {exc.message}") from exc
        except Exception as exc:  # noqa: BLE001 - connection errors, time-outs: retried
            raise LlmUnavailable(f"{type(exc).__name__}: {exc}") from exc
        if not getattr(resp, "choices", None):
            return Sample(None, "", -math.inf)
        choice = resp.choices[0]
        text = (choice.message.content if choice.message else None) or ""
        tokens = (choice.logprobs.content or []) if choice.logprobs else []
        values = [float(t.logprob) for t in tokens if t.logprob is not None]
        mean = sum(values) / len(values) if values else -math.inf
        return Sample(parse_json(text), text, mean)

    def best(self, messages: list[dict[str, str]], schema: dict[str, Any],
             accept: Callable[[Any], Any], *, grammar: str | None = None, stage: str = "",
             key: Callable[[Any], str] = _json_key) -> Choice:
        """Sample n answers and keep a valid one (log-probability, else the most common)."""
        samples: list[Sample] = []
        errors = 0
        while len(samples) < self.config.samples:
            try:
                samples.append(self._call(messages, schema, grammar))
            except LlmUnavailable:
                errors += 1
                self.failed_calls += 1
                if errors > self.config.retries:
                    raise
        valid: list[tuple[Sample, Any]] = []
        for s in samples:
            try:
                valid.append((s, accept(s.data)))
            except UnsafeRuleError as exc:
                # The model wrote a program the sandbox refuses: the other samples may pass.
                log.warning("llm: a sample's rule program refused by the sandbox (%s): %s",
                            ErrorCode.UNSAFE_RULE.value, exc,
                            extra={"code": ErrorCode.UNSAFE_RULE})
            except (ValueError, TypeError, KeyError, ParseError) as exc:
                log.info("llm: a %s sample was not usable (%s: %s)", stage,
                         type(exc).__name__, exc)
        if not valid:
            raise LlmUnavailable(f"no valid {stage} answer among {len(samples)} samples")
        value, ranked_by = rank(valid, key)
        return Choice(value, StageTrace(stage, len(samples), len(valid), ranked_by,
                                        self.form.value), samples)


def rank(valid: list[tuple[Sample, Any]], key: Callable[[Any], str]) -> tuple[Any, str]:
    """The valid answer to keep, and how it was chosen: the highest mean token
    log-probability where the server gave them, else the most common (the first on a tie)."""
    scored = [(s.mean_logprob, v) for s, v in valid if math.isfinite(s.mean_logprob)]
    if scored:
        return max(scored, key=lambda p: p[0])[1], "logprob"
    counts = Counter(key(v) for _, v in valid)
    top = max(counts.values())
    return next(v for _, v in valid if counts[key(v)] == top), "consistency"


class LlmBackend:
    """The `llm` backend's parser for the Interpreter: every command through the server,
    with the grammar as the fallback."""

    def __init__(self, config: LlmConfig):
        self.config = config
        self.client = LlmClient(config)
        self.last_error: str | None = None
        self.trace: list[StageTrace] = []
        """The stages of the last command the server answered (or tried to)."""
        self._down_until = -math.inf
        """Until when (time.monotonic) the server is left alone after it failed."""
        self._told = False
        """Whether the person has heard that the server is unavailable in this outage."""

    def __call__(self, text: str, raw: str, graph: SceneGraph,
                 resolver: Resolver) -> Intent | None:
        """The command's intent from the server, or from the grammar (told once) if it fails."""
        kept = _grammar_only(text, resolver)
        if kept is not None:
            return kept
        if time.monotonic() >= self._down_until:
            try:
                intent = self.generate(raw, graph)
            except LlmUnavailable as exc:
                self.last_error = str(exc)
                self._down_until = time.monotonic() + self.config.retry_after_s
                log.warning("llm: unavailable (%s); the grammar reads commands for %g s",
                            exc, self.config.retry_after_s, extra={"code":
                                                                    ErrorCode.LLM_UNAVAILABLE})
            else:
                self._told = False
                return intent
        if not self.config.fallback:
            raise ParseError(ErrorCode.NOT_UNDERSTOOD, "that")
        found: Intent = draft_rule(text, raw, graph, resolver) or \
            CommandParser(resolver).parse(text)
        if self._told or not isinstance(found, RuleDraftIntent | GoalIntent | ActionsIntent):
            return found
        self._told = True
        return replace(found, note=UNAVAILABLE)

    def generate(self, utterance: str, graph: SceneGraph) -> RuleDraftIntent | ActionsIntent:
        """Stages (a), (b), (c) on the server; the program passes the sandbox and the scene."""
        self.trace = []
        prompts = PromptBuilder(ContextBuilder(graph).build())
        trig_json = self._stage("trigger", prompts.trigger(utterance), TRIGGER_SCHEMA,
                                lambda d: _trigger(d, graph), trigger_grammar(graph))
        trigger = trigger_from_json(trig_json)
        source, program = self._stage(
            "program", prompts.program(utterance, trig_json), PROGRAM_SCHEMA,
            lambda d: _program(d, graph, trigger), program_grammar(graph, trigger.cls),
            key=lambda v: ast.dump(ast.Module(body=list(v[1].body), type_ignores=[])))
        description = self._stage("description", prompts.description(utterance, source),
                                  DESCRIPTION_SCHEMA, _description, description_grammar())
        if isinstance(trigger, NoTrigger):
            # MARCER's `none`: the program runs now, and what it does is the command.
            return ActionsIntent(run(program, graph, trigger).actions)
        preview = program_actions(program, graph)
        rule = Rule(program.name, trigger, source=source, actions=preview, utterance=utterance,
                    description=description, extra={"backend": "llm",
                                                     "action_text": trig_json["actions_text"]})
        return RuleDraftIntent(trigger.to_json(), preview, source, description, program.name,
                               utterance, rule)

    def _stage(self, stage: str, messages: list[dict[str, str]], schema: dict[str, Any],
               accept: Callable[[Any], Any], grammar: str,
               key: Callable[[Any], str] = _json_key) -> Any:
        choice = self.client.best(messages, schema, accept, grammar=grammar, stage=stage,
                                  key=key)
        self.trace.append(choice.trace)
        return choice.value


def _grammar_only(text: str, resolver: Resolver) -> Intent | None:
    """Stop and questions, read by the grammar: they must not wait on a server."""
    try:
        intent = CommandParser(resolver).parse(text)
    except ParseError:
        return None
    return intent if isinstance(intent, StopIntent | QueryIntent) else None


def _trigger(d: dict[str, Any] | None, graph: SceneGraph) -> dict[str, Any]:
    """Accept a stage (a) answer only if it is a valid trigger over known places."""
    if not isinstance(d, dict) or not isinstance(d.get("actions_text"), str):
        raise ValueError("not a trigger")
    clean = {k: v for k, v in d.items() if v is not None}
    trigger_from_json(clean)
    for field_ in ("where", "what"):
        name = clean.get(field_)
        if name is not None and graph.resolve(str(name)) is None:
            raise ValueError(f"unknown {field_} {name!r}")
    return clean


def _program(d: dict[str, Any] | None, graph: SceneGraph, trigger: Trigger) -> tuple[str, Program]:
    """Accept a stage (b) answer: sandbox-valid, every name in the scene, and a run over the
    scene now breaks no precondition (a command with no trigger must also do something)."""
    source = str((d or {})["source"])
    program = validate(source)
    unknown = unresolved_names(program, graph)
    if unknown:
        raise ValueError(f"names not in the scene: {', '.join(unknown)}")
    result = run(program, graph, trigger)
    if result.failure is not None:
        raise ValueError(result.failure.detail or result.failure.what)
    if isinstance(trigger, NoTrigger) and not result.actions:
        raise ValueError("the program does nothing")
    return source, program


def _calls(program: Program) -> list[ast.Call]:
    """The program's rule API calls, in source order."""
    found = [n for s in program.body for n in ast.walk(s) if isinstance(n, ast.Call)
             and isinstance(n.func, ast.Attribute)]
    return sorted(found, key=lambda c: (c.lineno, c.col_offset))


_QUERY_KINDS: dict[str, list[ArgKind | None]] = {
    "objects_in": [PLACE], "check_condition": [None, PLACE], "stack": [OBJECT, PLACE]}
"""The arguments of the program calls that are not action types and must name a place or
object (check_condition's first may be a category or "anything")."""


def unresolved_names(program: Program, graph: SceneGraph) -> list[str]:
    """Names written in the program's calls that resolve to nothing in the scene (also in
    branches that do not run now)."""
    out = []
    for call in _calls(program):
        assert isinstance(call.func, ast.Attribute)
        op = call.func.attr
        spec = RULE_ACTIONS.get(op)
        kinds = [spec.target.kind] if spec is not None and spec.target is not None else \
            _QUERY_KINDS.get(op, [])
        for kind, arg in zip(kinds, call.args, strict=False):
            if kind is None or kind.words_ok or not isinstance(arg, ast.Constant):
                continue
            if isinstance(arg.value, str) and graph.resolve(arg.value) is None:
                out.append(arg.value)
    return out


def program_actions(program: Program, graph: SceneGraph) -> tuple[Action, ...]:
    """The actions the program's calls name, in order, "it" for a loop variable: what the
    rule does when it fires (a run now may skip them, its condition not holding yet)."""
    out: list[Action] = []
    for call in _calls(program):
        assert isinstance(call.func, ast.Attribute)
        names = [graph.resolve(a.value) or a.value if isinstance(a, ast.Constant)
                 and isinstance(a.value, str) else "it" for a in call.args]
        if call.func.attr == "stack" and len(names) == 2:
            out += [Action("pick", names[0]), Action("place", names[1])]
        spec = RULE_ACTIONS.get(call.func.attr)
        if spec is not None:
            target = names[0] if spec.target is not None and names else None
            out.append(Action(spec.name, target))
    return tuple(out)


def _description(d: dict[str, Any] | None) -> str:
    text = str((d or {})["description"]).strip()
    if not text or len(text) > 300:
        raise ValueError("not a sentence")
    return text if text.endswith(".") else text + "."
