"""Planner engines by name: Fast Downward (subprocess) and pyperplan (pure Python fallback).

Engines run as separate processes with a time limit, so a crash or a hang in a planner
becomes a clear error, never a stuck robot. Fast Downward is GPL-3 and stays a subprocess.
"""

from __future__ import annotations

import importlib.util
import subprocess
import sys
import tempfile
import time
from abc import ABC, abstractmethod
from dataclasses import dataclass
from pathlib import Path

from marcer.registry import Registry

PlanActions = list[tuple[str, ...]]


@dataclass(frozen=True)
class EngineResult:
    """What an engine returned: a plan, a proof of unsolvability, or an error."""

    engine: str
    plan: PlanActions | None
    seconds: float
    unsolvable: bool = False
    error: str | None = None


class EngineError(RuntimeError):
    """An engine that could not run: missing, crashed, or out of time."""


class Engine(ABC):
    """A classical planner: domain and problem text in, a sequential plan out."""

    name: str = ""

    @abstractmethod
    def solve(self, domain: str, problem: str, timeout_s: float) -> EngineResult:
        """Plan, or report unsolvable; raise EngineError when the engine itself fails."""


ENGINES: Registry[Engine] = Registry("planner engine")
DEFAULT_ENGINE = "fd-auto"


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
    try:
        return subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=timeout_s)
    except subprocess.TimeoutExpired:
        raise EngineError(f"{engine}: no plan within {timeout_s:g} s (time limit)") from None
    except OSError as exc:
        raise EngineError(f"{engine}: cannot start: {exc}") from None


def fast_downward_script() -> Path:
    """The fast-downward.py driver inside the up-fast-downward wheel (found, not imported)."""
    spec = importlib.util.find_spec("up_fast_downward")
    if spec is None or not spec.submodule_search_locations:
        raise EngineError("Fast Downward is not installed (pip package up-fast-downward)")
    script = Path(list(spec.submodule_search_locations)[0]) / "downward" / "fast-downward.py"
    if not script.is_file():
        raise EngineError(f"Fast Downward driver missing at {script}")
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
                return EngineResult(self.name, read_plan(plans[-1].read_text()), seconds)
            if proc.returncode in _FD_UNSOLVABLE:
                return EngineResult(self.name, None, seconds, unsolvable=True)
            if proc.returncode in _FD_OUT_OF_TIME:
                raise EngineError(f"{self.name}: out of time")
            tail = (proc.stderr or proc.stdout).strip().splitlines()[-3:]
            raise EngineError(f"{self.name} failed (exit {proc.returncode}): {' | '.join(tail)}")


class Fallback(Engine):
    """Try a first engine within a limit; on timeout (or failure) use a second one."""

    def __init__(self, name: str, first: Engine, second: Engine, first_limit_s: float,
                 use_first: int | None = None):
        self.name, self.first, self.second = name, first, second
        self.first_limit_s = first_limit_s
        self.use_first = use_first
        """Only try the first engine when the problem has at most this many objects."""

    def solve(self, domain: str, problem: str, timeout_s: float) -> EngineResult:
        """The first engine's plan if it finishes in time, else the second's."""
        t0 = time.perf_counter()
        if self.use_first is None or _count_objects(problem) <= self.use_first:
            try:
                res = self.first.solve(domain, problem, min(timeout_s, self.first_limit_s + 1.0))
                return EngineResult(res.engine, res.plan, time.perf_counter() - t0,
                                    res.unsolvable, res.error)
            except EngineError:
                pass
        left = max(1.0, timeout_s - (time.perf_counter() - t0))
        res = self.second.solve(domain, problem, left)
        return EngineResult(res.engine, res.plan, time.perf_counter() - t0, res.unsolvable,
                            res.error)


def _count_objects(problem: str) -> int:
    """How many PDDL objects, other than our slots, a problem declares."""
    start, end = problem.find("(:objects"), problem.find("(:init")
    if start < 0 or end < start:
        return 0
    tokens = problem[start + len("(:objects"):end].replace(")", " ").split()
    count, skip = 0, False
    for tok in tokens:
        if skip:
            skip = False
        elif tok == "-":
            skip = True  # the next token is a type name
        elif not tok.startswith("slot-"):
            count += 1
    return count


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
            if proc.returncode == 0 and soln.is_file():
                return EngineResult(self.name, read_plan(soln.read_text()), seconds)
            if proc.returncode == 0:
                return EngineResult(self.name, None, seconds, unsolvable=True)
            tail = (proc.stderr or proc.stdout).strip().splitlines()[-2:]
            raise EngineError(f"pyperplan failed (exit {proc.returncode}): {' | '.join(tail)}")


FD_LAMA = register(FastDownward("fd-lama", "lama-first"))
FD_LMCUT = FastDownward("fd-lmcut", "seq-opt-lmcut", search_limit_s=20.0)
register(FD_LMCUT)
register(Fallback("fd-opt", FastDownward("fd-lmcut", "seq-opt-lmcut", 2.0), FD_LAMA, 2.0))
# The default: optimal plans for small problems (where A*+lmcut finishes in well under a
# second), lama-first straight away for large ones.
register(Fallback(DEFAULT_ENGINE, FastDownward("fd-lmcut", "seq-opt-lmcut", 1.0), FD_LAMA,
                  1.0, use_first=12))
register(Pyperplan())
