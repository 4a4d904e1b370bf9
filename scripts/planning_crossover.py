"""Measure where optimal search (seq-opt-lmcut) stops being quick: time per problem size.

Usage: .venv/bin/python scripts/planning_crossover.py [--min 3] [--max 14] [--per-size 3]
[--limit 20] [--domains ipc,tabletop]. Prints one line per problem (IPC-2000 typed blocks
and the tabletop domain's random blocks worlds): objects, initial facts, then for
lama-first and for optimal search: wall seconds, CPU seconds and plan length ("-" past the
limit). The results set `OPTIMAL_MAX_OBJECTS` in planning/engines.py.
"""

from __future__ import annotations

import argparse
import os
import resource
import time
from collections.abc import Iterator

from marcer.bench import ipc_blocks
from marcer.bench.planning import random_problem
from marcer.planning.engines import EngineError, FastDownward
from marcer.planning.problem import build_problem, domain_text
from marcer.planning.size import problem_size


def _cpu_s() -> float:
    use = resource.getrusage(resource.RUSAGE_CHILDREN)
    return use.ru_utime + use.ru_stime


def _timed(engine: FastDownward, domain: str, problem: str, limit_s: float) -> tuple[str, ...]:
    """Wall and CPU seconds (CPU is steadier on a shared machine) and plan length."""
    t0, c0 = time.perf_counter(), _cpu_s()
    try:
        res = engine.solve(domain, problem, limit_s + 5.0)
    except EngineError:
        return "-", "-", "-"
    return (f"{time.perf_counter() - t0:.2f}", f"{_cpu_s() - c0:.2f}",
            str(len(res.plan or [])))


def _problems(args: argparse.Namespace) -> Iterator[tuple[str, str, str]]:
    sizes = range(args.min, args.max + 1)
    if "ipc" in args.domains:
        for n in sizes:
            for k in range(args.per_size):  # the first three are the kept set's files
                yield f"ipc BLOCKS-{n}-{k}", ipc_blocks.DOMAIN, ipc_blocks.problem_text(n, k)
    if "tabletop" in args.domains:
        for n in sizes:
            for k in range(args.per_size):
                state, goal = random_problem(n, 1000 + n * 10 + k)
                text = build_problem(state, goal, spare_slots=3,
                                     reachable=lambda r, xy: True).text
                yield f"tabletop {n}-{k}", domain_text(), text


def main() -> None:
    """Print the measurements as a table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--min", type=int, default=3, help="fewest blocks")
    parser.add_argument("--max", type=int, default=14, help="most blocks")
    parser.add_argument("--per-size", type=int, default=3)
    parser.add_argument("--limit", type=float, default=20.0, help="optimal search limit, s")
    parser.add_argument("--domains", default="ipc,tabletop")
    args = parser.parse_args()
    lama = FastDownward("lama", "lama-first")
    optimal = FastDownward("lmcut", "seq-opt-lmcut", search_limit_s=args.limit)
    print(f"# load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    print("problem objects facts lama_s lama_cpu_s lama_len optimal_s optimal_cpu_s optimal_len")
    for label, domain, problem in _problems(args):
        size = problem_size(problem)
        print(label, size.objects, size.facts, *_timed(lama, domain, problem, args.limit),
              *_timed(optimal, domain, problem, args.limit), flush=True)


if __name__ == "__main__":
    main()
