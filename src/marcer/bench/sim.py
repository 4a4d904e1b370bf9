"""Benchmark suite `sim`: scene build time and real-time factor of the tick loop."""

from __future__ import annotations

import time

from marcer.bench.registry import BenchOptions, Metric, Progress, suite
from marcer.bench.scenes import random_block_scene
from marcer.scene.checks import check_scene
from marcer.system import System


@suite("sim")
def run(opts: BenchOptions, progress: Progress) -> list[Metric]:
    """Build scenes of 4, 16 and 64 objects and tick each at rest for a few simulated seconds.

    The real-time factor is measured after a 3 s warm-up, once resting bodies sleep as they
    do in a running system; the build time includes the initial settling.
    """
    sizes = [4, 16] if opts.quick else [4, 16, 64]
    sim_s = 1.0 if opts.quick else 5.0
    progress.start("sim", len(sizes))
    metrics = []
    for n in sizes:
        spec = random_block_scene(n, seed=opts.seed + n, stack_prob=0.4)
        layout = check_scene(spec, file=spec.name)
        t0 = time.perf_counter()
        system = System(spec, layout=layout)
        build_s = time.perf_counter() - t0
        system.advance(3.0)
        t0 = time.perf_counter()
        system.advance(sim_s)
        wall = time.perf_counter() - t0
        # The same span of physics alone, without perception, rules and dispatch.
        t0 = time.perf_counter()
        system.world.step(round(sim_s * 240))
        physics = time.perf_counter() - t0
        system.close()
        metrics.append(Metric("scene_build_seconds", round(build_s, 4), "s", {"objects": n}))
        metrics.append(Metric("realtime_factor", round(sim_s / wall, 1), "x",
                              {"objects": n, "loop": "system tick"}))
        metrics.append(Metric("realtime_factor", round(sim_s / physics, 1), "x",
                              {"objects": n, "loop": "physics only"}))
        progress.advance()
    return metrics
