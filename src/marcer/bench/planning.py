"""Benchmark suite `planning`: random blocks worlds of 4 to 60 blocks, per engine setting,
and `marcer plan` against Fast Downward's own driver on IPC-2000 blocks (4 to 30 blocks).

`--set parts=ipc` (or `random`, `motion`, comma-separated) runs only those parts;
`--set repeats=N` times each IPC instance N times both ways (default 3, 1 with --quick).
"""

from __future__ import annotations

import random
import statistics
import time

from marcer.bench import planning_cli
from marcer.bench.registry import BenchOptions, BenchSettingError, Metric, Progress, suite
from marcer.planning.goals import Goal, Literal
from marcer.planning.planner import TaskPlan, plan_goal
from marcer.planning.problem import PlanningInput, Thing
from marcer.scene.layout import Region

EDGE_M = 0.05
SIZES = [4, 6, 8, 12, 20, 40, 60]
# Which engines run on which sizes: the optimal one and pyperplan only where they can finish.
ENGINE_MAX_BLOCKS = {"fd-auto": 60, "fd-lama": 60, "fd-lmcut": 12, "pyperplan": 8}
PARTS = ("random", "ipc", "motion")


def _towers(names: list[str], rng: random.Random) -> list[list[str]]:
    order = names[:]
    rng.shuffle(order)
    towers: list[list[str]] = []
    for n in order:
        if towers and rng.random() < 0.6:
            rng.choice(towers).append(n)
        else:
            towers.append([n])
    return towers


def random_problem(n: int, seed: int) -> tuple[PlanningInput, Goal]:
    """Random initial towers on a large table and random goal towers."""
    rng = random.Random(seed)
    names = [f"b{i + 1}" for i in range(n)]
    side = 0.12 * (int(n ** 0.5) + 3)
    table = Region("table", "table", (0.0, 0.0), (side * 2, side * 2), 0.0)
    things: dict[str, Thing] = {}
    for k, tower in enumerate(_towers(names, rng)):
        x, y = -side + 0.1 + 0.12 * (k % 10), -side + 0.1 + 0.12 * (k // 10)
        for level, name in enumerate(tower):
            support = "table" if level == 0 else tower[level - 1]
            things[name] = Thing(name, "block", (x, y, EDGE_M * (level + 0.5)), 0.0,
                                 (EDGE_M, EDGE_M, EDGE_M), support)
    literals = []
    for tower in _towers(names, rng):
        literals.append(Literal("on", (tower[0], "table")))
        literals += [Literal("on", (a, b)) for b, a in zip(tower, tower[1:], strict=False)]
    return PlanningInput(things, None, {"table": table}), Goal(tuple(literals))


def _solve(n: int, seed: int, engine: str) -> TaskPlan:
    state, goal = random_problem(n, seed)
    return plan_goal(state, goal, engine=engine, timeout_s=120.0, reachable=lambda r, xy: True)


def goal_to_first_motion_s(runs: int, seed: int) -> list[float]:
    """Wall seconds from a Goal to the first robot motion (task plan + first motion plan)."""
    from marcer.bench.scenes import random_block_scene
    from marcer.dispatch import State
    from marcer.planning.goals import Goal, Literal
    from marcer.system import System

    out = []
    for k in range(runs):
        spec = random_block_scene(5, seed=seed * 100 + k, stack_prob=0.5)
        supports = {o.on for o in spec.objects}
        a, b = [o.name for o in spec.objects if o.name not in supports][:2]
        system = System(spec)
        try:
            system.achieve(Goal((Literal("on", (a, b)),)))
            t0 = time.perf_counter()
            while system.dispatcher.state is not State.EXECUTING:
                if not system.dispatcher.busy:
                    raise RuntimeError(f"goal on({a}, {b}) did not start: {system.outcome}")
                system.tick()
            out.append(time.perf_counter() - t0)
        finally:
            system.close()
    return out


@suite("planning")
def run(opts: BenchOptions, progress: Progress) -> list[Metric]:
    """Random worlds per engine, IPC-2000 blocks by the CLI and the driver, goal to motion."""
    parts = str(opts.extra.get("parts", ",".join(PARTS))).split(",")
    unknown = set(parts) - set(PARTS)
    if unknown:
        raise BenchSettingError(f"unknown parts {sorted(unknown)} (known: {', '.join(PARTS)})")
    metrics: list[Metric] = []
    if "random" in parts:
        metrics += _random_worlds(opts, progress)
    if "ipc" in parts:
        repeats = int(opts.extra.get("repeats", 1 if opts.quick else 3))
        metrics += planning_cli.metrics(planning_cli.measure(opts.quick, progress, repeats))
    if "motion" in parts:
        e2e = goal_to_first_motion_s(3 if opts.quick else 20, opts.seed)
        metrics.append(Metric("goal_to_first_motion_seconds_median",
                              round(statistics.median(e2e), 3), "s",
                              {"runs": len(e2e), "scene": "blocks"}))
    return metrics


def _random_worlds(opts: BenchOptions, progress: Progress) -> list[Metric]:
    """Solve time, plan length, solved rate and optimality ratio per size and engine."""
    sizes = [4, 8] if opts.quick else SIZES
    per_size = 2 if opts.quick else 5
    jobs = [(n, e) for n in sizes for e, cap in ENGINE_MAX_BLOCKS.items() if n <= cap]
    progress.start("planning", len(jobs) * per_size)
    metrics: list[Metric] = []
    lengths: dict[tuple[int, str], list[int | None]] = {}
    for n, engine in jobs:
        times, lens = [], []
        for k in range(per_size):
            plan = _solve(n, opts.seed * 1000 + n * 10 + k, engine)
            times.append(plan.seconds)
            lens.append(len(plan.steps) if plan.failure is None else None)
            progress.advance()
        lengths[(n, engine)] = lens
        solved = [x for x in lens if x is not None]
        params = {"blocks": n, "engine": engine}
        metrics.append(Metric("solve_seconds_median", round(statistics.median(times), 3), "s",
                              params))
        metrics.append(Metric("solved_rate", len(solved) / per_size, "ratio", params))
        if solved:
            metrics.append(Metric("plan_length", statistics.mean(solved), "actions", params))
    for n in sizes:
        optimal, default = lengths.get((n, "fd-lmcut")), lengths.get((n, "fd-auto"))
        if not optimal or not default:
            continue
        ratios = [d / o for d, o in zip(default, optimal, strict=True) if d and o]
        if ratios:
            metrics.append(Metric("plan_length_ratio_to_optimal", round(max(ratios), 3), "ratio",
                                  {"blocks": n, "engine": "fd-auto"}))
    return metrics
