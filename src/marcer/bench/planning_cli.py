"""`marcer plan` as a user runs it against Fast Downward's own driver, on IPC-2000 blocks.

Each instance is planned both ways in the same run, in alternating order so that a busy
machine slows both alike: by the `marcer plan --domain --problem --json` command (a fresh
process: start-up, size policy, engine) and by `fast-downward.py --alias lama-first`. Each
way is timed `repeats` times and the fastest kept (as timeit does): on a shared machine the
slower runs measure the neighbours, not the planner.
"""

from __future__ import annotations

import json
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

from marcer.bench import ipc_blocks
from marcer.bench.registry import Metric, Progress
from marcer.planning.engines import fast_downward_script, read_plan

TIMEOUT_S = 300.0
QUICK_SIZES = (4, 17, 30)


@dataclass(frozen=True)
class Run:
    """One instance planned by `marcer plan` and by the raw driver."""

    blocks: int
    instance: str
    cli_s: float
    """Wall seconds of the whole `marcer plan` process."""
    cli_planning_s: float
    """The planning time that `marcer plan` reports itself (the rest is start-up)."""
    cli_length: int | None
    config: str
    """The search `marcer plan` chose."""
    driver_s: float
    driver_length: int | None


def marcer_command() -> list[str]:
    """The `marcer` console script next to this Python, as installed for users."""
    script = Path(sys.executable).with_name("marcer")
    return [str(script)] if script.is_file() else [sys.executable, "-m", "marcer.cli"]


def _cli(domain: Path, problem: Path) -> tuple[float, float, int | None, str]:
    t0 = time.perf_counter()
    proc = subprocess.run([*marcer_command(), "plan", "--domain", str(domain), "--problem",
                           str(problem), "--json"], capture_output=True, text=True,
                          timeout=TIMEOUT_S)
    seconds = time.perf_counter() - t0
    try:
        out = json.loads(proc.stdout)
    except json.JSONDecodeError:
        return seconds, seconds, None, ""
    length = out["length"] if out["error"] is None else None
    return seconds, float(out["seconds"]), length, str(out.get("config", ""))


def _driver(domain: Path, problem: Path) -> tuple[float, int | None]:
    with tempfile.TemporaryDirectory(prefix="marcer-fd-raw-") as tmp:
        cmd = [sys.executable, str(fast_downward_script()), "--plan-file", "plan",
               "--alias", "lama-first", str(domain), str(problem)]
        t0 = time.perf_counter()
        proc = subprocess.run(cmd, cwd=tmp, capture_output=True, text=True, timeout=TIMEOUT_S)
        seconds = time.perf_counter() - t0
        plan = Path(tmp) / "plan"
        solved = proc.returncode == 0 and plan.is_file()
        return seconds, len(read_plan(plan.read_text())) if solved else None


def measure(quick: bool, progress: Progress, repeats: int = 1) -> list[Run]:
    """Plan every kept instance (a few sizes when quick) both ways, best of `repeats`."""
    chosen = [(n, p) for n, p in ipc_blocks.instances()
              if not quick or (n in QUICK_SIZES and p.stem.endswith("-0"))]
    domain = ipc_blocks.data_dir() / "domain.pddl"
    progress.start("planning: marcer plan vs fast-downward.py", len(chosen) * repeats)
    runs = []
    for k, (n, problem) in enumerate(chosen):
        clis, drivers = [], []
        for r in range(repeats):
            if (k + r) % 2:
                drivers.append(_driver(domain, problem))
                clis.append(_cli(domain, problem))
            else:
                clis.append(_cli(domain, problem))
                drivers.append(_driver(domain, problem))
            progress.advance()
        cli, driver = min(clis, key=lambda c: c[0]), min(drivers, key=lambda d: d[0])
        runs.append(Run(n, problem.stem, cli[0], cli[1], cli[2], cli[3], *driver))
    return runs


def metrics(runs: list[Run]) -> list[Metric]:
    """Per instance times and lengths; medians, ratios, solved rates and the length excess."""
    out: list[Metric] = []
    for r in runs:
        params = {"instance": r.instance, "blocks": r.blocks}
        out.append(Metric("ipc_cli_seconds", round(r.cli_s, 3), "s",
                          {**params, "config": r.config}))
        out.append(Metric("ipc_driver_seconds", round(r.driver_s, 3), "s", params))
        for tool, length in (("marcer plan", r.cli_length), ("fd lama-first", r.driver_length)):
            if length is not None:
                out.append(Metric("ipc_plan_length", length, "actions", {**params, "tool": tool}))
    excess = [r.cli_length - r.driver_length for r in runs
              if r.cli_length is not None and r.driver_length is not None]
    median = statistics.median
    out += [
        Metric("ipc_cli_seconds_median", round(median(r.cli_s for r in runs), 3), "s"),
        Metric("ipc_driver_seconds_median", round(median(r.driver_s for r in runs), 3), "s"),
        Metric("ipc_cli_to_driver_ratio_median",
               round(median(r.cli_s / r.driver_s for r in runs), 3), "ratio"),
        # What is left once the CLI's start-up (its wall time less the planning time it
        # reports) is taken away: the policy and engine against the driver alone.
        Metric("ipc_cli_startup_seconds_median",
               round(median(r.cli_s - r.cli_planning_s for r in runs), 3), "s"),
        Metric("ipc_planning_to_driver_ratio_median",
               round(median(r.cli_planning_s / r.driver_s for r in runs), 3), "ratio"),
        Metric("ipc_solved_rate", sum(r.cli_length is not None for r in runs) / len(runs),
               "ratio", {"tool": "marcer plan", "max_blocks": max(r.blocks for r in runs)}),
        Metric("ipc_solved_rate", sum(r.driver_length is not None for r in runs) / len(runs),
               "ratio", {"tool": "fd lama-first", "max_blocks": max(r.blocks for r in runs)}),
    ]
    if excess:
        out.append(Metric("ipc_plan_length_excess_max", max(excess), "actions",
                          {"over": "fd lama-first"}))
    return out
