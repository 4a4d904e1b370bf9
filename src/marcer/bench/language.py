"""Benchmark suite `language`: the corpus, scored per category, and interpretation time."""

from __future__ import annotations

import statistics
from collections import defaultdict

from marcer.bench.registry import BenchOptions, Metric, Progress, suite
from marcer.language.corpus import CORPORA, CorpusRunner, Entry, load_corpus


@suite("language")
def run(opts: BenchOptions, progress: Progress) -> list[Metric]:
    """Exact-intent rate per corpus (`templates`, `unseen`), per category and overall; median
    and p95 time per utterance.

    With `--set base_url=... --set model=...` the template corpus also runs with the LLM
    backend (it drafts the rules; commands stay with the grammar).
    """
    metrics: list[Metric] = []
    for name in CORPORA:
        entries = load_corpus(name)
        if opts.quick:
            entries = entries[::10]
        metrics += _score(CorpusRunner(), entries, "grammar", progress, name)
    corpus = load_corpus("templates")
    if opts.quick:
        corpus = corpus[::10]
    base_url = opts.extra.get("base_url")
    if base_url:
        from marcer.language.llm import LlmConfig, LlmRuleGenerator

        gen = LlmRuleGenerator(LlmConfig(str(base_url), str(opts.extra.get("model", "local")),
                                         samples=int(opts.extra.get("samples", 5))))
        rules = [e for e in corpus if e.category.startswith("rule_")]
        metrics += _score(CorpusRunner(gen), rules, "llm", progress, "templates")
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
    metrics.append(Metric("interpret_ms_p95", round(times[int(0.95 * (len(times) - 1))], 3), "ms",
                          {"corpus": name, "backend": backend}))
    return metrics
