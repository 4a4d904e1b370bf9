"""Benchmark suite `sim`: scene build time and real-time factor of the tick loop."""

from __future__ import annotations

import time

from marcer.bench.registry import BenchOptions, Metric, Progress, suite
from marcer.bench.scenes import random_block_scene
from marcer.scene.spec import checked_layout
from marcer.system import System

WARM_UP_STEP_S = 0.5


def _warm_up(system: System, max_s: float) -> float:
    """Tick until every object sleeps (its speed reads exactly 0) or max_s passes; the seconds."""
    start = system.clock.sim_s
    while system.clock.sim_s - start < max_s:
        system.advance(WARM_UP_STEP_S)
        if system.world.max_object_speed() == 0.0:
            break
    return system.clock.sim_s - start


@suite("sim")
def run(opts: BenchOptions, progress: Progress) -> list[Metric]:
    """Build scenes of 4, 16, 64 and 200 objects and tick each at rest for a few simulated seconds.

    The real-time factor is measured once resting bodies sleep, as they do in a running
    system: stacks of many blocks take longer to come to rest (about 5 s for 64, 13 s for
    200), so the warm-up ticks until they do. The build time includes the initial settling.
    Wall-clock factors also count other work on a shared machine; the CPU-time factors
    count only this process.
    """
    sizes = [4, 16] if opts.quick else [4, 16, 64, 200]
    sim_s = 1.0 if opts.quick else 5.0
    max_warm_up_s = 4.0 if opts.quick else 30.0
    progress.start("sim", len(sizes))
    metrics = []
    for n in sizes:
        spec = random_block_scene(n, seed=opts.seed + n, stack_prob=0.4)
        layout = checked_layout(spec, file=spec.name)
        t0 = time.perf_counter()
        system = System(spec, layout=layout)
        build_s = time.perf_counter() - t0
        settle_s = _warm_up(system, max_warm_up_s)
        t0, c0 = time.perf_counter(), time.process_time()
        system.advance(sim_s)
        wall, cpu = time.perf_counter() - t0, time.process_time() - c0
        # The same span of physics alone, without perception, rules and dispatch.
        t0, c0 = time.perf_counter(), time.process_time()
        system.world.step(round(sim_s * 240))
        physics, physics_cpu = time.perf_counter() - t0, time.process_time() - c0
        system.close()
        metrics.append(Metric("scene_build_seconds", round(build_s, 4), "s", {"objects": n}))
        metrics.append(Metric("settle_seconds", round(settle_s, 2), "s", {"objects": n}))
        for loop, w, c in (("system tick", wall, cpu), ("physics only", physics, physics_cpu)):
            params = {"objects": n, "loop": loop}
            metrics.append(Metric("realtime_factor", round(sim_s / w, 1), "x", params))
            metrics.append(Metric("realtime_factor_cpu", round(sim_s / max(c, 1e-9), 1), "x",
                                  params))
        progress.advance()
    return metrics
