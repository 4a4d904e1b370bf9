"""`marcer bench language --base-url ...` end to end on the test server (llama.cpp with
SmolLM2-135M): every metric is reported for both corpora, and the report file holds each
command's answer. The numbers themselves are the model's, not checked here."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

from tests.language.test_llm import server

__all__ = ["server"]  # the module's llama.cpp server fixture, shared

METRICS = {"exact_rate", "valid_program_rate", "seconds_per_command", "rule_valid_rate",
           "rule_trigger_rate", "rule_actions_rate", "rule_objects_rate"}


def test_bench_scores_a_model_on_every_metric(server: str, tmp_path: Path) -> None:
    report = tmp_path / "report.json"
    env = {**os.environ, "PYTHONPATH": str(Path(__file__).resolve().parents[2] / "src")}
    out = subprocess.run([sys.executable, "-m", "marcer.cli", "bench", "language",
                          "--base-url", server, "--model", "smollm2", "--limit", "2",
                          "--set", "samples=1", "--set", "temperature=0",
                          "--set", "structured=grammar", "--json", "--report", str(report)],
                         capture_output=True, text=True, env=env, timeout=900, check=False)
    assert out.returncode == 0, out.stderr[-3000:]
    rows = json.loads(out.stdout)["suites"]["language"]["metrics"]
    for corpus in ("unseen", "templates"):
        llm = {r["name"] for r in rows if r["params"].get("corpus") == corpus
               and r["params"].get("backend") == "llm"}
        assert llm >= METRICS, (corpus, METRICS - llm)
        assert any(r["params"].get("backend") == "grammar" and r["params"]["corpus"] == corpus
                   for r in rows)
    # Two commands spread over `unseen` reach one of its rules.
    assert next(r for r in rows if r["name"] == "rule_trigger_rate"
                and r["params"]["corpus"] == "unseen")["params"]["commands"] == 1
    for r in rows:
        if r["unit"] == "ratio":
            assert 0.0 <= r["value"] <= 1.0, r
    stats = {r["params"].get("stat") for r in rows if r["name"] == "seconds_per_command"}
    assert stats == {"mean", "median"}
    written = json.loads(report.read_text())
    assert written["model"] == "smollm2"
    for corpus in ("unseen", "templates"):
        commands = written["corpora"][corpus]["commands"]
        assert len(commands) == 2
        for c in commands:
            assert {"text", "expect", "got", "valid", "exact", "seconds", "stages"} <= set(c)
            assert c["seconds"] > 0
