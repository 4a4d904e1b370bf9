"""`marcer bench`: run suites with a progress bar; print JSON or a markdown table."""

from __future__ import annotations

import json
import os
import platform
import sys
from datetime import datetime
from typing import Any

from rich.console import Console
from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

from marcer.bench.registry import SUITES, BenchOptions
from marcer.bench.registry import Progress as SuiteProgress


def _markdown(report: dict[str, Any]) -> str:
    lines = ["| suite | metric | value | unit | params |", "|---|---|---|---|---|"]
    for name, body in report["suites"].items():
        for m in body["metrics"]:
            params = ", ".join(f"{k}={v}" for k, v in m["params"].items())
            lines.append(f"| {name} | {m['name']} | {m['value']:g} | {m['unit']} | {params} |")
    return "\n".join(lines)


def run_bench(names: list[str], *, as_json: bool, quick: bool = False, seed: int = 0,
              extra: dict[str, Any] | None = None) -> int:
    """Run the named suites (all when none); exit 2 for an unknown suite name."""
    unknown = [n for n in names if n not in SUITES]
    if unknown:
        print(f"marcer bench: unknown suite {unknown[0]!r} (known: {', '.join(sorted(SUITES))})",
              file=sys.stderr)
        return 2
    chosen = names or sorted(SUITES)
    opts = BenchOptions(quick=quick, seed=seed, extra=extra or {})
    report: dict[str, Any] = {
        "machine": {"cpus": os.cpu_count(), "python": platform.python_version()},
        "started": datetime.now().astimezone().isoformat(timespec="seconds"),
        "suites": {},
    }
    console = Console(stderr=True)
    with Progress(TextColumn("{task.description}"), BarColumn(), TextColumn("{task.completed}/"
                  "{task.total}"), TimeElapsedColumn(), console=console, transient=as_json) as bar:
        for name in chosen:
            task = bar.add_task(name, total=None)

            def update(label: str, done: int, total: int, task: Any = task, name: str = name
                       ) -> None:
                bar.update(task, description=f"{name}: {label}", completed=done, total=total)

            metrics = SUITES[name](opts, SuiteProgress(update))
            report["suites"][name] = {"metrics": [m.to_json() for m in metrics]}
    if as_json:
        sys.stdout.write(json.dumps(report) + "\n")
    else:
        print(_markdown(report))
    return 0
