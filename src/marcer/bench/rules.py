"""Benchmark suite `rules`: Rule Monitor tick cost for 10 / 1000 / 10 000 enabled rules of
mixed triggers (zone, zone_time, periodic, delay, time of day) on a 30-object scene where a
person moves blocks, the time to load them from the store, sandbox validation time per
program, and the latency from a trigger becoming true to its action list reaching the
dispatcher. The runner adds the suite's peak RSS."""

from __future__ import annotations

import random
import statistics
import tempfile
import time
from dataclasses import replace
from datetime import datetime, timedelta
from pathlib import Path

from marcer.bench.registry import BenchOptions, Metric, Progress, suite
from marcer.bench.scenes import random_block_scene
from marcer.bench.stats import percentile
from marcer.rules import (
    Rule,
    RuleMonitor,
    RuleStore,
    TimeTrigger,
    Trigger,
    ZoneTimeTrigger,
    ZoneTrigger,
    validate,
)
from marcer.scene.graph import SceneGraph

TICK_S = 1.0 / 240.0
START = datetime(2026, 12, 14, 8, 0)
ZONES = {"zone 1": (0.40, -0.20), "zone 2": (0.55, 0.10), "zone 3": (0.66, 0.28)}
ROBOT_BUSY_TICKS = 240
"""How long the stand-in dispatcher takes per firing (1 s of robot time)."""

PROGRAMS = [
    "def r{i}(self):\n    for obj in self.objects_in('{zone}'):\n        self.pick(obj)\n"
    "        self.place('table')\n",
    "def r{i}(self):\n    if self.check_condition():\n        self.pick('{obj}')\n"
    "        self.place('{zone}')\n        self.done()\n",
    "def r{i}(self):\n    \"\"\"Tidy one colour.\"\"\"\n"
    "    for obj in self.objects(color='{color}'):\n"
    "        if not self.is_on(obj, 'table') or self.holding():\n            continue\n"
    "        self.stack(obj, '{obj}')\n        break\n",
    "def r{i}(self):\n    if self.is_category('{obj}', '{color}') and not self.holding():\n"
    "        self.pick('{obj}')\n        self.place('table', xy=[0.5, 0.0])\n"
    "    elif self.check_condition('anything', '{zone}'):\n        self.wave()\n"
    "    else:\n        self.ready()\n",
]


def bench_scene(seed: int) -> SceneGraph:
    """30 blocks on one table (some stacked) with three zones on it."""
    graph = SceneGraph(random_block_scene(30, seed))
    for name, center in ZONES.items():
        graph.set_zone(name, center, (0.12, 0.12, 0.25), on="table")
    return graph


def mixed_rules(n: int, graph: SceneGraph, seed: int) -> list[Rule]:
    """n rules cycling through every trigger class and the program templates."""
    rng = random.Random(seed)
    objects = graph.objects()
    colors = sorted({graph.object(o).color for o in objects})
    out = []
    for i in range(n):
        zone = rng.choice(list(ZONES))
        obj = rng.choice(objects)
        trig: Trigger
        kind = i % 6
        if kind == 0:
            trig = ZoneTrigger(zone, what=obj)
        elif kind == 1:
            trig = ZoneTrigger(zone, category=rng.choice(colors))
        elif kind == 2:
            trig = ZoneTimeTrigger(rng.choice([zone, "table"]), seconds=rng.uniform(2, 30))
        elif kind == 3:
            trig = TimeTrigger(every_s=rng.uniform(5, 120))
        elif kind == 4:
            trig = TimeTrigger(at=f"08:{rng.randrange(60):02d}")
        else:
            trig = TimeTrigger(after_s=rng.uniform(1, 60))
        src = PROGRAMS[i % len(PROGRAMS)].format(i=i, zone=zone, obj=obj,
                                                 color=rng.choice(colors))
        out.append(Rule(f"r{i}", trig, source=src))
    return out


def _move(graph: SceneGraph, name: str, xy: tuple[float, float]) -> None:
    dets = [replace(d, position=(xy[0], xy[1], d.size_m[2] / 2)) if d.id == name else d
            for d in graph.detections()]
    graph.update(dets)


def _stored_monitor(store: RuleStore, rules: list[Rule]) -> RuleMonitor:
    """A monitor started on a store that already holds the rules (as after a restart)."""
    # One transaction for all: adding 10 000 rules one by one waits for 10 000 fsyncs.
    store.write(rules=[r.with_(order=i) for i, r in enumerate(rules)])
    return RuleMonitor(store)


def _tick_costs(monitor: RuleMonitor, graph: SceneGraph, ticks: int,
                seed: int) -> tuple[list[float], list[float]]:
    """Wall and CPU seconds of each monitor tick while objects move in and out of zones."""
    rng = random.Random(seed)
    objects = graph.objects()
    home = {o: graph.object(o).position[:2] for o in objects}
    costs: list[float] = []
    cpu: list[float] = []
    busy_until, running = -1, None
    for k in range(ticks):
        if k % 60 == 30:  # a person moves a block every quarter second (not timed)
            o = rng.choice(objects)
            target = rng.choice([*ZONES.values(), home[o]])
            _move(graph, o, (target[0], target[1]))
        if running is not None and k >= busy_until:
            monitor.finished(running)
            running = None
        now_s = k * TICK_S
        t0, c0 = time.perf_counter(), time.process_time()
        out = monitor.tick(now_s, START + timedelta(seconds=now_s), graph,
                           busy=running is not None)
        costs.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
        if out:
            running, busy_until = out[0].id, k + ROBOT_BUSY_TICKS
    return costs, cpu


def _latency_ticks(n: int, seed: int, trials: int) -> list[int]:
    """Ticks from the first tick that sees a trigger true to the tick that dispatches it."""
    graph = bench_scene(seed)
    monitor = RuleMonitor()
    for r in mixed_rules(n - 1, graph, seed):
        monitor.add(r.with_(enabled=False))
    target = graph.objects()[0]
    monitor.add(Rule("probe", ZoneTrigger("zone 1", what=target),
                     source=PROGRAMS[1].format(i="p", obj=target, zone="zone 3")), position=0)
    home = graph.object(target).position[:2]
    out, k = [], 0
    for _ in range(trials):
        for _ in range(5):
            monitor.tick(k * TICK_S, START, graph)
            k += 1
        _move(graph, target, ZONES["zone 1"])
        waited = 0
        while not (fired := monitor.tick(k * TICK_S, START, graph)):
            waited += 1
            k += 1
        k += 1
        monitor.finished(fired[0].id)
        out.append(waited)
        _move(graph, target, (home[0], home[1]))
    return out


EXTRA_PROGRAMS = [
    "def cheezit_to_top_shelf(self):\n    if self.check_condition('cheezit', 'zone 2'):\n"
    "        self.pick('cheezit')\n        self.place('top shelf')\n        self.done()\n",
    "def water_plants(self):\n    if not self.holding('bottle'):\n        self.pick('bottle')\n"
    "    self.pour('glass')\n    self.place('left table')\n",
    "def clean(self):\n    self.pick('sponge')\n    self.wipe('right table')\n"
    "    self.place('right table')\n    self.ready()\n",
    "def greet(self):\n    for name in ['cheezit', 'pringles']:\n"
    "        if self.is_on(name, 'left table') and name != 'glass':\n            self.wave()\n"
    "            break\n",
]
"""MARCER-style programs as the grammar or an LLM writes them (validated, never run here)."""


def _validate_ms(repeats: int) -> list[float]:
    sources = [p.format(i=i, zone="zone 1", obj="block 1", color="red")
               for i, p in enumerate(PROGRAMS)] + EXTRA_PROGRAMS
    per: list[float] = []
    for src in sources:
        validate(src)
        t0 = time.perf_counter()
        for _ in range(repeats):
            validate(src)
        per.append((time.perf_counter() - t0) / repeats * 1000)
    return per


def _ms(seconds: float) -> float:
    return round(seconds * 1000, 4)


def _tick_metrics(n: int, ticks: int, seed: int, tmp: Path) -> list[Metric]:
    """Load n rules from a store, then time each tick: median, p95, p99 (wall and CPU)."""
    graph = bench_scene(seed)
    rules = mixed_rules(n, graph, seed)
    with RuleStore(tmp / f"bench-{n}.sqlite3") as store:
        t0 = time.perf_counter()
        monitor = _stored_monitor(store, rules)
        load_s = time.perf_counter() - t0
        wall, cpu = (sorted(x) for x in _tick_costs(monitor, graph, ticks, seed))
    params = {"rules": n, "objects": 30, "ticks": ticks, "store": "sqlite"}
    rows = [Metric("load_seconds", round(load_s, 3), "s", {"rules": n, "store": "sqlite"})]
    # CPU time too: on a shared machine the wall-clock tail is mostly other processes.
    for prefix, seconds in (("tick", wall), ("tick_cpu", cpu)):
        rows += [Metric(f"{prefix}_ms", _ms(statistics.median(seconds)), "ms", params),
                 Metric(f"{prefix}_ms_p95", _ms(percentile(seconds, 0.95)), "ms", params),
                 Metric(f"{prefix}_ms_p99", _ms(percentile(seconds, 0.99)), "ms", params)]
    rows.append(Metric("tick_us_per_rule", round(statistics.median(wall) * 1e6 / n, 3), "us",
                       params))
    return rows


@suite("rules")
def run(opts: BenchOptions, progress: Progress) -> list[Metric]:
    """tick_ms / _p95 / _p99 and load_seconds per rule count, validate_ms, dispatch latency."""
    sizes = [10, 100] if opts.quick else [10, 1000, 10_000]
    ticks = 240 if opts.quick else 2400
    progress.start("rules", len(sizes) + 2)
    metrics: list[Metric] = []
    with tempfile.TemporaryDirectory() as tmp:
        for n in sizes:
            metrics += _tick_metrics(n, ticks, opts.seed, Path(tmp))
            progress.advance()
    per = _validate_ms(20 if opts.quick else 200)
    metrics.append(Metric("validate_ms_median", round(statistics.median(per), 4), "ms",
                          {"programs": len(per)}))
    metrics.append(Metric("validate_ms_max", round(max(per), 4), "ms", {"programs": len(per)}))
    progress.advance()
    lat = _latency_ticks(sizes[-1], opts.seed, 5 if opts.quick else 20)
    metrics.append(Metric("trigger_to_dispatch_ticks", max(lat), "ticks",
                          {"rules": sizes[-1], "trials": len(lat)}))
    progress.advance()
    return metrics
