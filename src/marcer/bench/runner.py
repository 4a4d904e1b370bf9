"""`marcer bench`: run suites with a progress bar; print JSON or a markdown table.

Each suite runs in its own fresh Python process (`python -c`, which imports only that
suite's module), so no suite's memory leaks into the next one's figure. The runner adds two
rows per suite: `peak_rss_mb`, that process's peak resident set (interpreter and imports
included), and `import_rss_mb`, its peak once the suite's module was imported and before
the suite ran; the difference is what the suite's own work took. Both read VmHWM from
/proc/self/status, not getrusage: ru_maxrss carries the parent's peak across fork + exec.
"""

from __future__ import annotations

import json
import os
import platform
import resource
import subprocess
import sys
import traceback
from collections.abc import Callable
from datetime import datetime
from pathlib import Path
from typing import Any

from rich.console import Console
from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

from marcer.bench.registry import SUITES, BenchOptions, BenchSettingError, Metric
from marcer.bench.registry import Progress as SuiteProgress

Update = Callable[[str, int, int], None]
RSS_PARAMS = {"process": "one per suite"}
"""What the memory rows depend on: each suite's own process, not the runner's."""
_CHILD = "import sys; from marcer.bench.runner import suite_process; suite_process(sys.argv[1])"


def _peak_rss_mb() -> float:
    """This process's peak resident set so far (MB = 10^6 bytes)."""
    try:
        status = Path("/proc/self/status").read_text()
    except OSError:  # not Linux: getrusage counts bytes (macOS), and its own process only
        return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1e6
    kib = next(line.split()[1] for line in status.splitlines() if line.startswith("VmHWM:"))
    return int(kib) * 1024 / 1e6


def suite_process(request: str) -> None:
    """In a suite's own process: run it, writing progress, then its rows or the error."""
    req = json.loads(request)
    with os.fdopen(req["fd"], "w") as out:
        def send(kind: str, body: Any) -> None:
            out.write(json.dumps([kind, body]) + "\n")
            out.flush()

        try:
            fn = SUITES[req["suite"]]  # imports the suite's module, here and only here
            imported_mb = _peak_rss_mb()
            opts = BenchOptions(quick=req["quick"], seed=req["seed"], extra=req["extra"])
            metrics = fn(opts, SuiteProgress(lambda *args: send("progress", args)))
            metrics += [Metric("import_rss_mb", round(imported_mb, 1), "MB", RSS_PARAMS),
                        Metric("peak_rss_mb", round(_peak_rss_mb(), 1), "MB", RSS_PARAMS)]
            send("done", [m.to_json() for m in metrics])
        except BenchSettingError as exc:
            send("setting", str(exc))
        except BaseException:  # the runner reports it; this process ends either way
            send("error", traceback.format_exc())


def _run_isolated(name: str, opts: BenchOptions, update: Update) -> list[Metric]:
    """Run one suite in a fresh process; its metric rows, with its memory rows added."""
    read_fd, write_fd = os.pipe()
    request = json.dumps({"suite": name, "quick": opts.quick, "seed": opts.seed,
                          "extra": opts.extra, "fd": write_fd})
    # The suite's prints go to stderr (fd 2), so that `--json` stays one object on stdout.
    proc = subprocess.Popen([sys.executable, "-c", _CHILD, request], pass_fds=(write_fd,),
                            stdout=2)
    os.close(write_fd)  # so that the reader sees the end if the process dies
    try:
        with os.fdopen(read_fd) as messages:
            for line in messages:
                kind, body = json.loads(line)
                if kind == "progress":
                    update(*body)
                elif kind == "setting":
                    raise BenchSettingError(body)
                elif kind == "error":
                    raise RuntimeError(f"benchmark suite {name!r} failed:\n{body}")
                else:
                    return [Metric(**row) for row in body]
        raise RuntimeError(f"benchmark suite {name!r} died (exit code {proc.wait()})")
    finally:
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:  # interrupted: do not leave it running
            proc.kill()
            proc.wait()


def _markdown(report: dict[str, Any]) -> str:
    lines = ["| suite | metric | value | unit | params |", "|---|---|---|---|---|"]
    for name, body in report["suites"].items():
        for m in body["metrics"]:
            params = ", ".join(f"{k}={v}" for k, v in m["params"].items())
            lines.append(f"| {name} | {m['name']} | {m['value']:g} | {m['unit']} | {params} |")
    return "\n".join(lines)


def run_bench(names: list[str], *, as_json: bool, quick: bool = False, seed: int = 0,
              extra: dict[str, Any] | None = None) -> int:
    """Run the named suites (all when none), each in its own process; 2 for an unknown name
    or a setting a suite cannot use."""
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
    unusable = ""
    with Progress(TextColumn("{task.description}"), BarColumn(), TextColumn("{task.completed}/"
                  "{task.total}"), TimeElapsedColumn(), console=console, transient=as_json) as bar:
        for name in chosen:
            task = bar.add_task(name, total=None)

            def update(label: str, done: int, total: int, task: Any = task, name: str = name
                       ) -> None:
                bar.update(task, description=f"{name}: {label}", completed=done, total=total)

            try:
                metrics = _run_isolated(name, opts, update)
            except BenchSettingError as exc:
                unusable = f"marcer bench {name}: {exc}"
                break
            report["suites"][name] = {"metrics": [m.to_json() for m in metrics]}
    if unusable:
        print(unusable, file=sys.stderr)
        return 2
    if as_json:
        sys.stdout.write(json.dumps(report) + "\n")
    else:
        print(_markdown(report))
    return 0
