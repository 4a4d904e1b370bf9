"""Planner engines by name: Fast Downward (subprocess) and pyperplan (pure Python fallback).

Engines run as separate processes with a time limit, so a crash or a hang in a planner
becomes a clear error, never a stuck robot. Fast Downward is GPL-3 and stays a subprocess.
"""

from __future__ import annotations

import contextlib
import importlib.util
import logging
import os
import shlex
import signal
import subprocess
import sys
import tempfile
import time
from abc import ABC, abstractmethod
from dataclasses import dataclass
from enum import StrEnum
from pathlib import Path

from marcer.planning.size import ProblemSize, problem_size
from marcer.registry import Registry

PlanActions = list[tuple[str, ...]]
log = logging.getLogger("marcer.planning")


@dataclass(frozen=True)
class EngineResult:
    """What an engine returned: a plan, a proof of unsolvability, or an error."""

    engine: str
    plan: PlanActions | None
    seconds: float
    unsolvable: bool = False
    error: str | None = None
    config: str = ""
    """The search that ran: a Fast Downward alias, or pyperplan's search and heuristic."""
    choice: str = ""
    """Why this engine and search were used (the size policy's reason), when chosen."""
    size: ProblemSize | None = None
    """The problem's size, when a policy read it."""

    def choice_json(self) -> dict[str, object]:
        """Which search ran and why: the fields `marcer plan --json` adds to its object."""
        size = None if self.size is None else {"objects": self.size.objects,
                                                "facts": self.size.facts}
        return {"config": self.config, "choice": self.choice or None, "size": size}


NO_CHOICE: dict[str, object] = {"config": None, "choice": None, "size": None}
"""The choice fields of `marcer plan --json` when no engine returned (it failed to run)."""


class EngineFault(StrEnum):
    """Why an engine gave no answer."""

    MISSING = "MISSING"
    """Not installed, or its program could not be started."""
    CRASHED = "CRASHED"
    """It exited with an error of its own."""
    KILLED = "KILLED"
    """A signal ended it (another process, or the system out of memory)."""
    OUT_OF_TIME = "OUT_OF_TIME"
    """Its time limit ran out before a plan or a proof of unsolvability."""


class EngineError(RuntimeError):
    """An engine that could not run: missing, crashed, killed, or out of time."""

    def __init__(self, message: str, fault: EngineFault = EngineFault.CRASHED):
        super().__init__(message)
        self.fault = fault


class Engine(ABC):
    """A classical planner: domain and problem text in, a sequential plan out."""

    name: str = ""

    @abstractmethod
    def solve(self, domain: str, problem: str, timeout_s: float) -> EngineResult:
        """Plan, or report unsolvable; raise EngineError when the engine itself fails."""


ENGINES: Registry[Engine] = Registry("planner engine")
DEFAULT_ENGINE = "fd-auto"
# Optimal search (seq-opt-lmcut) time by problem size, measured on this 2-core machine
# under load with scripts/planning_crossover.py (CPU seconds; wall was up to 2x more):
#   IPC-2000 blocks, 12 problems a size: 8 objects: all under 0.47 s | 9: all under 0.89 s
#   | 10: 4 of 12 past 1 s (one past 10 s) | 11: 7 of 12 past 1 s (4 past 10 s) | 12 to
#   14: most past 1 s. lama-first: 0.11-0.19 s at all these sizes.
#   Tabletop domain, 3 random worlds a size: up to 11 objects under 0.75 s | 12: 3.5 s.
# Facts do not predict it across domains (12-16 in IPC vs 200-233 in tabletop at 10).
OPTIMAL_MAX_OBJECTS = 8
"""The most objects for which the default engine tries optimal search first: every measured
problem of this size finished in under half a second, one more and some need seconds."""


def register(engine: Engine) -> Engine:
    """Add an engine under its name (once)."""
    return ENGINES.add(engine.name, engine)


def get_engine(name: str) -> Engine:
    """The engine registered under a name, or a KeyError naming the known ones."""
    return ENGINES.get(name)


def read_plan(text: str) -> PlanActions:
    """Parse a plan file: one "(action arg ...)" per line, ";" comments ignored."""
    plan = []
    for line in text.splitlines():
        line = line.strip()
        if line.startswith("(") and line.endswith(")"):
            plan.append(tuple(line[1:-1].lower().split()))
    return plan


def _run(cmd: list[str], cwd: Path, timeout_s: float,
         engine: str) -> subprocess.CompletedProcess[str]:
    """Run a planner in its own process group, so a time-out also ends its children."""
    log.info("%s: %s", engine, shlex.join(cmd))
    t0 = time.perf_counter()
    try:
        proc = subprocess.Popen(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                text=True, start_new_session=True)
    except OSError as exc:
        raise EngineError(f"{engine}: cannot start: {exc}", EngineFault.MISSING) from None
    try:
        out, err = proc.communicate(timeout=timeout_s)
    except BaseException as exc:
        # The driver starts the translator and the search as children: killing only the
        # driver would leave a search running on the robot's cores.
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGKILL)
        proc.communicate()
        log.info("%s: killed after %.2f s", engine, time.perf_counter() - t0)
        if isinstance(exc, subprocess.TimeoutExpired):
            raise EngineError(f"{engine}: no plan within {timeout_s:g} s (time limit)",
                              EngineFault.OUT_OF_TIME) from None
        raise
    log.info("%s: exit %d after %.2f s", engine, proc.returncode, time.perf_counter() - t0)
    if proc.returncode < 0:
        raise EngineError(f"{engine}: killed by signal {-proc.returncode}", EngineFault.KILLED)
    return subprocess.CompletedProcess(cmd, proc.returncode, out, err)


def fast_downward_script() -> Path:
    """The fast-downward.py driver inside the up-fast-downward wheel (found, not imported)."""
    spec = importlib.util.find_spec("up_fast_downward")
    if spec is None or not spec.submodule_search_locations:
        raise EngineError("Fast Downward is not installed (pip package up-fast-downward)",
                          EngineFault.MISSING)
    script = Path(list(spec.submodule_search_locations)[0]) / "downward" / "fast-downward.py"
    if not script.is_file():
        raise EngineError(f"Fast Downward driver missing at {script}", EngineFault.MISSING)
    return script


# Fast Downward's exit codes (driver/returncodes.py).
_FD_UNSOLVABLE = {10, 11}
_FD_OUT_OF_TIME = {21, 23, 24}


class FastDownward(Engine):
    """Fast Downward with a search alias (lama-first, seq-opt-lmcut, ...)."""

    def __init__(self, name: str, alias: str, search_limit_s: float | None = None):
        self.name, self.alias, self.search_limit_s = name, alias, search_limit_s

    def solve(self, domain: str, problem: str, timeout_s: float) -> EngineResult:
        """Run the driver in a scratch folder and read its plan file."""
        t0 = time.perf_counter()
        with tempfile.TemporaryDirectory(prefix="marcer-fd-") as tmp:
            d = Path(tmp)
            (d / "domain.pddl").write_text(domain)
            (d / "problem.pddl").write_text(problem)
            cmd = [sys.executable, str(fast_downward_script()), "--plan-file", "plan"]
            if self.search_limit_s is not None:
                cmd += ["--search-time-limit", f"{max(1, round(self.search_limit_s))}s"]
            cmd += ["--alias", self.alias, "domain.pddl", "problem.pddl"]
            proc = _run(cmd, d, timeout_s, self.name)
            seconds = time.perf_counter() - t0
            plans = sorted(d.glob("plan*"))
            if proc.returncode in (0, 1, 2, 3) and plans:
                return EngineResult(self.name, read_plan(plans[-1].read_text()), seconds,
                                    config=self.alias)
            if proc.returncode in _FD_UNSOLVABLE:
                return EngineResult(self.name, None, seconds, unsolvable=True, config=self.alias)
            if proc.returncode in _FD_OUT_OF_TIME:
                raise EngineError(f"{self.name}: out of time", EngineFault.OUT_OF_TIME)
            tail = (proc.stderr or proc.stdout).strip().splitlines()[-3:]
            raise EngineError(f"{self.name} failed (exit {proc.returncode}): {' | '.join(tail)}")


class Fallback(Engine):
    """Try a first engine within a limit; on timeout (or failure) use a second one.

    With `first_max_objects`, the first engine is only tried on problems of at most that
    many objects: past it, the second engine runs straight away.
    """

    def __init__(self, name: str, first: Engine, second: Engine, first_limit_s: float,
                 first_max_objects: int | None = None):
        self.name, self.first, self.second = name, first, second
        self.first_limit_s = first_limit_s
        self.first_max_objects = first_max_objects

    def solve(self, domain: str, problem: str, timeout_s: float) -> EngineResult:
        """The first engine's plan if it may run and finishes in time, else the second's."""
        t0 = time.perf_counter()
        size = problem_size(problem)
        limit = self.first_max_objects
        if limit is not None and size.objects > limit:
            choice = f"{size.objects} objects > {limit}: {self.first.name} would not be quick"
        else:
            within = "" if limit is None else f"{size.objects} objects <= {limit}: "
            try:
                res = self.first.solve(domain, problem, min(timeout_s, self.first_limit_s + 1.0))
                return self._chosen(res, t0, size, f"{within}{self.first.name} tried first")
            except EngineError as exc:
                choice = f"{within}{self.first.name} tried first and gave up ({exc})"
        left = max(1.0, timeout_s - (time.perf_counter() - t0))
        return self._chosen(self.second.solve(domain, problem, left), t0, size, choice)

    def _chosen(self, res: EngineResult, t0: float, size: ProblemSize,
                choice: str) -> EngineResult:
        """The result under this engine's clock, saying which engine gave it and why."""
        choice = f"{choice}; plan from {res.engine}"
        log.info("%s: %s", self.name, choice)
        return EngineResult(res.engine, res.plan, time.perf_counter() - t0, res.unsolvable,
                            res.error, res.config, choice, size)


class Pyperplan(Engine):
    """pyperplan (greedy best-first with h_FF) in a subprocess: slow, pure Python."""

    name = "pyperplan"

    def __init__(self, search: str = "gbf", heuristic: str = "hff"):
        self.search, self.heuristic = search, heuristic

    def solve(self, domain: str, problem: str, timeout_s: float) -> EngineResult:
        """Run pyperplan on files in a scratch folder and read its .soln file."""
        goal = problem[problem.find("(:goal"):]
        if "(not " in goal:
            raise EngineError("pyperplan cannot plan negated goals; use a Fast Downward engine")
        t0 = time.perf_counter()
        with tempfile.TemporaryDirectory(prefix="marcer-pp-") as tmp:
            d = Path(tmp)
            (d / "domain.pddl").write_text(domain)
            (d / "problem.pddl").write_text(problem)
            cmd = [sys.executable, "-m", "pyperplan", "-l", "error", "-s", self.search, "-H",
                   self.heuristic, "domain.pddl", "problem.pddl"]
            proc = _run(cmd, d, timeout_s, self.name)
            seconds = time.perf_counter() - t0
            soln = d / "problem.pddl.soln"
            config = f"{self.search} {self.heuristic}"
            if proc.returncode == 0 and soln.is_file():
                return EngineResult(self.name, read_plan(soln.read_text()), seconds,
                                    config=config)
            if proc.returncode == 0:
                return EngineResult(self.name, None, seconds, unsolvable=True, config=config)
            tail = (proc.stderr or proc.stdout).strip().splitlines()[-2:]
            raise EngineError(f"pyperplan failed (exit {proc.returncode}): {' | '.join(tail)}")


FD_LAMA = register(FastDownward("fd-lama", "lama-first"))
FD_LMCUT = FastDownward("fd-lmcut", "seq-opt-lmcut", search_limit_s=20.0)
register(FD_LMCUT)
register(Fallback("fd-opt", FastDownward("fd-lmcut", "seq-opt-lmcut", 2.0), FD_LAMA, 2.0))
# The default: optimal plans where A*+lmcut is known to finish quickly, lama-first
# straight away past that size (measured by scripts/planning_crossover.py).
register(Fallback(DEFAULT_ENGINE, FastDownward("fd-lmcut", "seq-opt-lmcut", 1.0), FD_LAMA,
                  1.0, first_max_objects=OPTIMAL_MAX_OBJECTS))
register(Pyperplan())
