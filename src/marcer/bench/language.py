"""Benchmark suite `language`: the corpora, scored per category, and interpretation time.

With `--base-url URL --model NAME` it scores that OpenAI-compatible model instead, every
command through the LLM backend's three stages with no grammar fallback, on the commands
the LLM backend reads (goals, actions and rules: stop, questions, rule edits and answers
stay with the grammar in that backend, so they would score the grammar). Per corpus:

- `exact_rate`: the intent is right (a goal's literals hold after the program's actions;
  the actions, or the rule's trigger and actions, are the expected ones);
- `valid_program_rate`: the model gave a program the sandbox and the scene accept;
- `seconds_per_command` (stat: mean, median): wall time of the three stages;
- over the rule commands, `rule_valid_rate`, `rule_trigger_rate` (the expected trigger),
  `rule_actions_rate` (the expected actions in order), `rule_objects_rate` (the expected
  objects and places in any order).

The same commands are scored with the grammar (`backend: grammar`) for comparison.
`--limit N` takes N commands spread over each corpus; `--report FILE` writes every
command's answer and score as JSON.
"""

from __future__ import annotations

import json
import statistics
import time
from collections import defaultdict
from dataclasses import asdict
from pathlib import Path
from typing import Any

from marcer.bench.registry import BenchOptions, Metric, Progress, suite
from marcer.bench.stats import percentile
from marcer.language.corpus import (
    CORPORA,
    HELDOUT,
    CorpusRunner,
    Entry,
    heldout_half,
    load_corpus,
    matches,
)
from marcer.scene.graph import SceneGraph

LLM_TYPES = ("goal", "actions", "rule_draft")
"""The expected intents the LLM backend produces (the rest stay with the grammar)."""


@suite("language")
def run(opts: BenchOptions, progress: Progress) -> list[Metric]:
    """Exact-intent rate per corpus (`templates`, `unseen`, `heldout`, `heldout2`, and each
    held-out set's half never tuned on as `<name>-untuned`), per category and overall; median
    and p95 time per utterance. With `--base-url`, a model's scores (see the module)."""
    if opts.extra.get("base_url"):
        return score_model(opts, progress)
    metrics: list[Metric] = []
    corpora = [(name, load_corpus(name)) for name in CORPORA]
    corpora += [(f"{name}-untuned", heldout_half(dict(corpora)[name], tuned=False))
                for name in HELDOUT]
    for name, entries in corpora:
        if opts.quick:
            entries = entries[::10]
        metrics += _score(CorpusRunner(), entries, "grammar", progress, name)
    return metrics


def _score(runner: CorpusRunner, corpus: list[Entry], backend: str,
           progress: Progress, name: str) -> list[Metric]:
    progress.start(f"language corpus {name} ({backend})", len(corpus))
    by_cat: dict[str, list[bool]] = defaultdict(list)
    times = []
    for entry in corpus:
        out = runner.run(entry)
        by_cat[entry.category].append(out.exact)
        times.append(out.ms)
        progress.advance()
    metrics = [Metric("exact_rate", round(sum(v) / len(v), 4), "ratio",
                      {"corpus": name, "category": c, "backend": backend})
               for c, v in sorted(by_cat.items())]
    every = [x for v in by_cat.values() for x in v]
    metrics.append(Metric("exact_rate", round(sum(every) / len(every), 4), "ratio",
                          {"corpus": name, "category": "overall", "backend": backend,
                           "commands": len(every)}))
    times.sort()
    metrics.append(Metric("interpret_ms_median", round(statistics.median(times), 3), "ms",
                          {"corpus": name, "backend": backend}))
    metrics.append(Metric("interpret_ms_p95", round(percentile(times, 0.95), 3), "ms",
                          {"corpus": name, "backend": backend}))
    return metrics


def spread(entries: list[Entry], limit: int | None) -> list[Entry]:
    """`limit` entries spread evenly over the list (all of them without a limit)."""
    if not limit or limit >= len(entries):
        return entries
    return [entries[i * len(entries) // limit] for i in range(limit)]


def llm_entries(name: str, limit: int | None) -> list[Entry]:
    """The corpus's commands that the LLM backend reads, spread to the limit."""
    return spread([e for e in load_corpus(name) if e.expect.get("type") in LLM_TYPES
                   and not e.before], limit)


def score_model(opts: BenchOptions, progress: Progress) -> list[Metric]:
    """Every metric of the module's table for the model at `base_url`, per corpus."""
    from marcer.language.llm import LlmBackend, LlmConfig, Structured

    x = opts.extra
    config = LlmConfig(str(x["base_url"]), str(x.get("model") or "local"),
                       samples=int(x.get("samples", 5)),
                       temperature=float(x.get("temperature", 0.7)),
                       structured=Structured(str(x.get("structured", "auto"))),
                       timeout_s=float(x.get("timeout_s", 60.0)),
                       fallback=False, retry_after_s=0.0)
    limit = int(x["limit"]) if x.get("limit") else (10 if opts.quick else None)
    backend = LlmBackend(config)
    model_runner, grammar_runner = CorpusRunner(backend), CorpusRunner()
    metrics: list[Metric] = []
    report: dict[str, Any] = {"base_url": config.base_url, "model": config.model,
                              "samples": config.samples, "temperature": config.temperature,
                              "corpora": {}}
    for name in CORPORA:
        entries = llm_entries(name, limit)
        progress.start(f"model {config.model} on {name}", len(entries))
        rows = []
        for entry in entries:
            rows.append(_score_entry(model_runner, backend, entry))
            progress.advance()
        params = {"corpus": name, "backend": "llm", "model": config.model,
                  "commands": len(rows)}
        metrics += _model_metrics(rows, params)
        grammar = [grammar_runner.run(e).exact for e in entries]
        metrics.append(Metric("exact_rate", _rate(grammar), "ratio",
                              {"corpus": name, "backend": "grammar", "commands": len(rows)}))
        report["corpora"][name] = {"metrics": [m.to_json() for m in metrics
                                               if m.params.get("corpus") == name],
                                   "commands": rows}
    if x.get("report"):
        Path(str(x["report"])).write_text(json.dumps(report, indent=1) + "\n")
    return metrics


def _score_entry(runner: CorpusRunner, backend: Any, entry: Entry) -> dict[str, Any]:
    """One command through the model: its answer, validity, scores and time."""
    interp = runner.interpreter(entry.scene)
    t0 = time.perf_counter()
    got = interp.interpret(entry.text).to_json()
    seconds = time.perf_counter() - t0
    intent = got.get("intent") or {}
    valid = intent.get("type") in ("actions", "rule_draft")
    row: dict[str, Any] = {"text": entry.text, "scene": entry.scene, "category": entry.category,
                           "expect": entry.expect, "got": intent or got.get("error"),
                           "valid": valid, "seconds": round(seconds, 3),
                           "stages": [asdict(t) for t in backend.trace],
                           "error": backend.last_error if not valid else None}
    row["exact"] = valid and llm_matches(entry.expect, got, interp.graph)
    if entry.expect["type"] == "rule_draft":
        row.update(rule_scores(entry.expect, intent if intent.get("type") == "rule_draft"
                               else None))
    return row


def _rate(values: list[bool]) -> float:
    return round(sum(values) / len(values), 4) if values else 0.0


def _model_metrics(rows: list[dict[str, Any]], params: dict[str, Any]) -> list[Metric]:
    secs = [r["seconds"] for r in rows] or [0.0]
    out = [Metric("exact_rate", _rate([r["exact"] for r in rows]), "ratio",
                  {**params, "category": "overall"}),
           Metric("valid_program_rate", _rate([r["valid"] for r in rows]), "ratio", params),
           Metric("seconds_per_command", round(statistics.mean(secs), 3), "s",
                  {**params, "stat": "mean"}),
           Metric("seconds_per_command", round(statistics.median(secs), 3), "s",
                  {**params, "stat": "median"})]
    rules = [r for r in rows if r["expect"]["type"] == "rule_draft"]
    for what in ("valid", "trigger", "actions", "objects"):
        out.append(Metric(f"rule_{what}_rate", _rate([r[f"rule_{what}"] for r in rules]),
                          "ratio", {**params, "commands": len(rules)}))
    return out


def rule_scores(expect: dict[str, Any], got: dict[str, Any] | None) -> dict[str, bool]:
    """A rule draft against the expected one: valid, right trigger, actions, objects."""
    if got is None:
        return {"rule_valid": False, "rule_trigger": False, "rule_actions": False,
                "rule_objects": False}
    trig = got["trigger"]
    want = expect["actions"]
    return {"rule_valid": True,
            "rule_trigger": all(trig.get(k) == v for k, v in expect["trigger"].items()),
            "rule_actions": got["actions"] == want,
            "rule_objects": {tuple(a[1:]) for a in got["actions"]} ==
                            {tuple(a[1:]) for a in want}}


def llm_matches(expect: dict[str, Any], got: dict[str, Any], graph: SceneGraph) -> bool:
    """Whether the model's intent is the expected one; a goal is met by actions that make
    its literals true (MARCER runs a command as a program of actions, not as a goal)."""
    intent = got.get("intent") or {}
    if expect["type"] == "goal" and intent.get("type") == "actions":
        return achieves(intent["actions"], expect["literals"], graph)
    return matches(expect, got)


def achieves(actions: list[list[Any]], literals: list[list[str]], graph: SceneGraph) -> bool:
    """Whether the goal's literals hold after the pick / place actions, over the scene."""
    moved: dict[str, str] = {}
    hand: str | None = None
    for a in actions:
        if a[0] == "pick" and len(a) > 1:
            hand = str(a[1])
            moved[hand] = "the hand"
        elif a[0] == "place" and hand is not None and len(a) > 1:
            moved[hand], hand = str(a[1]), None

    def on(obj: str, place: str) -> bool:
        if obj in moved:
            return moved[obj] == place
        return graph.support_of(obj) == place or obj in graph.objects_in(place)

    def holds(lit: list[str]) -> bool:
        if lit[0] == "not":
            return not holds(lit[1:])
        if lit[0] in ("on", "in"):
            return on(lit[1], lit[2])
        if lit[0] == "holding":
            return hand == lit[1]
        if lit[0] == "clear":
            return not any(on(o, lit[1]) for o in graph.objects() if o != lit[1])
        return False

    return bool(actions) and all(holds(lit) for lit in literals)
