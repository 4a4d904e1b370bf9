"""Benchmark suite `perception`: the RGB-D pipeline on seeded random scenes, and the tracker.

Scenes: one table, 3-10 blocks and boxes at random yaw, some stacked, always a pair of
identical twins. Each scene is rendered once and the pipeline run on that frame with 0,
1 and 2 mm of depth noise; detections are matched to the true poses (Hungarian, 3 cm
gate). Then a 200-frame sequence moves objects across the table (twins included) while
the tracker follows them, and every change of the id matched to an object is a switch.
At scale (not in --quick): scenes of 16 and 64 objects on a wide table, scored the same
way without noise, and the tracker and the scene graph timed on their detections.
"""

from __future__ import annotations

import math
import statistics
import time
from dataclasses import dataclass, field, replace

import numpy as np

from marcer.bench.perception_scenes import (
    HARD_OBJECTS,
    WITHIN,
    hard_scene,
    match,
    random_scene,
    random_xy,
)
from marcer.bench.registry import BenchOptions, Metric, Progress, suite
from marcer.bench.stats import percentile
from marcer.perception.rgbd import RgbdConfig, RgbdPerception, RgbdPipeline
from marcer.perception.segment import canonical_yaw
from marcer.perception.tracker import Tracker
from marcer.scene.detection import Detection
from marcer.scene.graph import SceneGraph
from marcer.scene.layout import Layout
from marcer.scene.placement import Footprint, free_spot
from marcer.scene.state import ObjectState
from marcer.sim.camera import CameraImage
from marcer.sim.world import World

SCALE_SIZES = [16, 64]
"""Objects in the scale scenes."""
SCALE_SCENES = 5
"""Scenes per size."""
SCALE_FRAMES = 10
"""Frames of tracking and scene-graph updates timed per scale scene."""
SCALE_RATE_HZ = 5.0
"""The rgbd mode's default rate: the frames' spacing in time."""


def _true_yaw(o: ObjectState) -> float:
    x, y, z, w = o.orientation
    return math.degrees(math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z)))


def _yaw_error(yaw_det: float, dims_det: tuple[float, float], yaw_true: float,
               dims_true: tuple[float, float]) -> float:
    """Yaw difference modulo the true footprint's symmetry (90 deg square, 180 deg rectangle)."""
    tx, ty = dims_true
    if abs(tx - ty) <= 0.15 * max(tx, ty):
        period, yd, yt = 90.0, yaw_det, yaw_true
    else:  # compare the long axes
        period = 180.0
        yd = canonical_yaw(yaw_det, dims_det, square_tol=0.0)[0]
        yt = canonical_yaw(yaw_true, dims_true, square_tol=0.0)[0]
    d = abs(yd - yt) % period
    return min(d, period - d)


@dataclass
class _Scores:
    truth: int = 0
    detected: int = 0
    matched: int = 0
    right_color: int = 0
    pos_mm: list[float] = field(default_factory=list)
    yaw_deg: list[float] = field(default_factory=list)
    size_mm: list[float] = field(default_factory=list)
    pipeline_ms: list[float] = field(default_factory=list)
    pipeline_cpu_ms: list[float] = field(default_factory=list)
    render_ms: list[float] = field(default_factory=list)

    def add(self, world: World, truth: dict[str, ObjectState], dets: list[Detection]) -> None:
        """Score one frame's detections against the true objects."""
        self.truth += len(truth)
        self.detected += len(dets)
        for name, j in match(truth, dets):
            d, o = dets[j], truth[name]
            self.matched += 1
            self.right_color += d.color == world.layout.objects[name].color_name
            self.pos_mm.append(1000 * float(np.linalg.norm(np.subtract(d.position, o.position))))
            self.yaw_deg.append(_yaw_error(d.yaw_deg, d.size_m[:2], _true_yaw(o), o.dims[:2]))
            key_d = [*sorted(d.size_m[:2]), d.size_m[2]]
            key_o = [*sorted(o.dims[:2]), o.dims[2]]
            self.size_mm.append(1000 * float(np.mean(np.abs(np.subtract(key_d, key_o)))))

    def metrics(self, noise_mm: float) -> list[Metric]:
        """The suite's rows for one noise level."""
        p = {"noise_mm": noise_mm}

        def mean(v: list[float]) -> float:
            """Mean rounded to 3 places (NaN when empty)."""
            return round(statistics.fmean(v), 3) if v else float("nan")

        return [
            Metric("recall", round(self.matched / max(self.truth, 1), 4), "ratio", p),
            Metric("precision", round(self.matched / max(self.detected, 1), 4), "ratio", p),
            Metric("color_accuracy", round(self.right_color / max(self.matched, 1), 4), "ratio", p),
            Metric("position_error_mm_mean", mean(self.pos_mm), "mm", p),
            Metric("position_error_mm_max", round(max(self.pos_mm, default=math.nan), 3), "mm", p),
            Metric("yaw_error_deg_mean", mean(self.yaw_deg), "deg", p),
            Metric("size_error_mm_mean", mean(self.size_mm), "mm", p),
            Metric("pipeline_ms_median", round(statistics.median(self.pipeline_ms), 2), "ms", p),
            Metric("render_ms_median", round(statistics.median(self.render_ms), 2), "ms", p),
            # CPU time as well: on a shared machine, wall time also counts the others' work.
            Metric("pipeline_cpu_ms_median", round(statistics.median(self.pipeline_cpu_ms), 2),
                   "ms", p),
        ]


def _scene_scores(seeds: list[int], noises_mm: list[float], progress: Progress) -> list[Metric]:
    scores = {n: _Scores() for n in noises_mm}
    for seed in seeds:
        spec = random_scene(seed)
        with World(spec) as world:
            image: CameraImage | None = None
            truth = world.state().objects
            for noise in noises_mm:
                pipe = RgbdPipeline(world.layout, RgbdConfig(depth_noise_m=noise / 1000, seed=seed))
                image = image or world.render(pipe.camera, hide_zones=True)
                t0, c0 = time.perf_counter(), time.process_time()
                dets = pipe.run(image)
                scores[noise].pipeline_ms.append((time.perf_counter() - t0) * 1000)
                scores[noise].pipeline_cpu_ms.append((time.process_time() - c0) * 1000)
                scores[noise].render_ms.append(image.render_ms)
                scores[noise].add(world, truth, dets)
        progress.advance()
    return [m for n in noises_mm for m in scores[n].metrics(n)]


@dataclass
class _Move:
    name: str
    start: np.ndarray
    goal: np.ndarray
    yaw0: float
    dyaw: float
    frames: int
    done: int = 0


def _path_clear(a: np.ndarray, b: np.ndarray, half: float, others: list[tuple[np.ndarray, float]]
                ) -> bool:
    """Whether a disc of radius `half` slides from a to b without coming near the others."""
    ab = b - a
    for c, r in others:
        t = float(np.clip(np.dot(c - a, ab) / max(float(ab @ ab), 1e-12), 0.0, 1.0))
        if float(np.linalg.norm(a + t * ab - c)) < half + r + 0.02:
            return False
    return True


def _plan_move(world: World, rng: np.random.Generator, movable: list[str], active: list[_Move],
               speed_m_per_frame: float) -> _Move | None:
    """Pick a free object and a free goal it can slide to in a straight line.

    Objects must not touch (two of one colour would merge into one cluster), so the
    goal and the path keep clear of every other object and of the paths still being run.
    """
    state = world.state().objects
    layout: Layout = world.layout
    region = layout.regions["table"]
    busy = {m.name for m in active}
    for _ in range(20):
        name = str(rng.choice(movable))
        if name in busy:
            continue
        o = state[name]
        half = 0.5 * math.hypot(o.dims[0], o.dims[1])
        others = [(np.asarray(s.position[:2]), 0.5 * math.hypot(s.dims[0], s.dims[1]))
                  for n, s in state.items() if n != name]
        for m in active:
            r = 0.5 * math.hypot(*layout.placements[m.name].dims[:2])
            others += [(m.start + (m.goal - m.start) * f, r) for f in np.linspace(0, 1, 12)]
        feet = [Footprint((float(c[0]), float(c[1])), (r, r)) for c, r in others]
        spot = free_spot(region, (2 * half, 2 * half, o.dims[2]), 0.0, feet, near=random_xy(rng),
                         clearance_m=0.03, within=WITHIN)
        if spot is None:
            continue
        a, b = np.asarray(o.position[:2]), np.asarray(spot)
        dist = float(np.linalg.norm(b - a))
        if dist < 0.08 or not _path_clear(a, b, half, others):
            continue
        return _Move(name, a, b, _true_yaw(o), float(rng.uniform(-30, 30)),
                     max(2, int(math.ceil(dist / speed_m_per_frame))))
    return None


def id_switches(seed: int, frames: int, progress: Progress, *, dt_s: float = 0.2,
                speed_m_s: float = 0.1) -> int:
    """Frames of rgbd + tracking while objects slide about; count the ids that change hands."""
    spec = random_scene(seed, n_objects=6)
    with World(spec) as world:
        graph = SceneGraph(spec, world.layout)
        tracker = Tracker()
        tracker.seed(graph.detections())
        pipe = RgbdPipeline(world.layout, RgbdConfig(seed=seed))
        rng = np.random.default_rng(seed)
        base = {n for n in world.layout.objects if world.layout.placements[n].support == "table"}
        movable = sorted(n for n in base if not any(
            p.support == n for p in world.layout.placements.values()))
        moves: list[_Move] = []
        last: dict[str, str] = {}
        switches = 0
        for frame in range(frames):
            while len(moves) < 2 and len(movable) > len(moves):
                mv = _plan_move(world, rng, movable, moves, speed_m_s * dt_s)
                if mv is None:
                    break
                moves.append(mv)
            for mv in moves:
                mv.done += 1
                t = mv.done / mv.frames
                xy = mv.start + (mv.goal - mv.start) * t
                z = world.layout.placements[mv.name].dims[2] / 2
                world.teleport(mv.name, (float(xy[0]), float(xy[1]), z), mv.yaw0 + mv.dyaw * t)
            moves = [m for m in moves if m.done < m.frames]
            time_s = frame * dt_s
            tracks = tracker.update(pipe.run(world.render(pipe.camera), time_s), time_s)
            for name, j in match(world.state().objects, tracks):
                if name in last and last[name] != tracks[j].id:
                    switches += 1
                last[name] = tracks[j].id
            progress.advance()
    return switches


def scale_metrics(sizes: list[int], seeds: list[int], progress: Progress, *,
                  frames: int = SCALE_FRAMES) -> list[Metric]:
    """Per size: the noiseless scores on wide-table scenes, and the milliseconds per frame of
    the tracker and of the scene graph's update on those detections."""
    out = []
    for n in sizes:
        scores = _Scores()
        tracker_ms: list[float] = []
        graph_ms: list[float] = []
        for seed in seeds:
            spec = random_scene(seed, n_objects=n, wide=True)
            with World(spec) as world:
                pipe = RgbdPipeline(world.layout, RgbdConfig(seed=seed))
                image = world.render(pipe.camera, hide_zones=True)
                t0, c0 = time.perf_counter(), time.process_time()
                dets = pipe.run(image)
                scores.pipeline_ms.append((time.perf_counter() - t0) * 1000)
                scores.pipeline_cpu_ms.append((time.process_time() - c0) * 1000)
                scores.render_ms.append(image.render_ms)
                scores.add(world, world.state().objects, dets)
                graph = SceneGraph(spec, world.layout)
            tracker = Tracker()
            tracker.seed(graph.detections())
            for frame in range(frames):
                time_s = frame / SCALE_RATE_HZ
                t0 = time.perf_counter()
                tracks = tracker.update(dets, time_s)
                t1 = time.perf_counter()
                graph.update(tracks, time_s)
                tracker_ms.append((t1 - t0) * 1000)
                graph_ms.append((time.perf_counter() - t1) * 1000)
            progress.advance()
        out += [replace(m, params={**m.params, "objects": n}) for m in scores.metrics(0.0)]
        out += [Metric("tracker_ms_median", round(statistics.median(tracker_ms), 3), "ms",
                       {"objects": n}),
                Metric("scene_graph_ms_median", round(statistics.median(graph_ms), 3), "ms",
                       {"objects": n})]
    return out


def hard_metrics(seeds: list[int], progress: Progress) -> list[Metric]:
    """Recall, kind and colour accuracy and position error on the hard objects' scenes, as
    the rgbd mode sees them (the default cameras, fused)."""
    truth_n = matched = right_kind = right_color = 0
    pos_mm: list[float] = []
    for seed in seeds:
        with World(hard_scene(seed)) as world:
            world.settle()
            truth = world.state().objects
            dets = RgbdPerception(world, config=RgbdConfig(seed=seed)).detect()
            truth_n += len(truth)
            for name, j in match(truth, dets):
                obj = world.layout.objects[name]
                matched += 1
                right_kind += dets[j].kind == obj.kind
                right_color += dets[j].color == obj.color_name
                pos_mm.append(1000 * math.dist(dets[j].position, truth[name].position))
        progress.advance()
    p = {"scenes": len(seeds), "objects": len(HARD_OBJECTS)}
    return [Metric("hard_recall", round(matched / max(truth_n, 1), 4), "ratio", p),
            Metric("hard_kind_accuracy", round(right_kind / max(matched, 1), 4), "ratio", p),
            Metric("hard_color_accuracy", round(right_color / max(matched, 1), 4), "ratio", p),
            Metric("hard_position_error_mm_mean",
                   round(statistics.fmean(pos_mm), 3) if pos_mm else math.nan, "mm", p)]


TICK_OBJECTS = 16
"""Objects on the table in the real-time check (issue 16: two cameras, 16 objects, 5 Hz)."""
TICK_TARGET_MS = 100.0


def tick_metrics(seeds: list[int], progress: Progress, *, frames: int = 5) -> list[Metric]:
    """Milliseconds per perception tick as the rgbd mode runs one: every fixed camera of the
    default set-up rendered, each frame's pipeline, the cameras' fusion, the tracker and the
    scene graph's update, on wide-table scenes of TICK_OBJECTS objects; the median and the
    95th percentile of the whole, and the median of each part (render, pipeline, tracking)."""
    total, cpu, render, perceive, pipeline, tracking, cams = [], [], [], [], [], [], 0
    for seed in seeds:
        spec = random_scene(seed, n_objects=TICK_OBJECTS, wide=True)
        with World(spec) as world:
            mode = RgbdPerception(world, config=RgbdConfig(seed=seed))
            cams = len(mode.cameras)
            graph = SceneGraph(spec, world.layout)
            tracker = Tracker()
            tracker.seed(graph.detections())
            for frame in range(frames):
                time_s = frame / SCALE_RATE_HZ
                t0, c0 = time.perf_counter(), time.process_time()
                dets = mode.detect()
                t1 = time.perf_counter()
                graph.update(tracker.update(dets, time_s), time_s)
                t2 = time.perf_counter()
                ms = (t2 - t0) * 1000
                total.append(ms)
                cpu.append((time.process_time() - c0) * 1000)
                render.append(mode.last_render_ms)
                perceive.append(ms - mode.last_render_ms)
                pipeline.append(mode.last_pipeline_ms)
                tracking.append((t2 - t1) * 1000)
        progress.advance()
    p = {"objects": TICK_OBJECTS, "cameras": cams, "rate_hz": SCALE_RATE_HZ,
         "target_ms": TICK_TARGET_MS}

    def med(v: list[float]) -> float:
        """Median rounded to 2 places."""
        return round(statistics.median(v), 2)

    def p95(v: list[float]) -> float:
        """95th percentile rounded to 2 places."""
        return round(percentile(v, 0.95), 2)

    return [Metric("tick_ms_median", med(total), "ms", p),
            Metric("tick_ms_p95", p95(total), "ms", p),
            Metric("tick_cpu_ms_median", med(cpu), "ms", p),
            Metric("tick_cpu_ms_p95", p95(cpu), "ms", p),
            Metric("tick_render_ms_median", med(render), "ms", p),
            # What a real camera's frames would cost: everything but the simulated render.
            Metric("tick_without_render_ms_median", med(perceive), "ms", p),
            Metric("tick_pipeline_ms_median", med(pipeline), "ms", p),
            Metric("tick_tracking_ms_median", med(tracking), "ms", p)]


@suite("perception")
def run(opts: BenchOptions, progress: Progress) -> list[Metric]:
    """Recall, precision and pose errors of rgbd at 0, 1, 2 mm depth noise; tracker id switches;
    the hard objects' scores; the whole tick's time with two cameras and 16 objects; the
    scores at 16 and 64 objects, with the tracker's and the scene graph's frame times; then
    closed loop (`bench.closed_loop`): each task run with each mode on `scenes` seeded
    scenes (extra settings: scenes, tasks, modes; open_loop=0 skips the parts before)."""
    metrics = _open_loop(opts, progress) if str(opts.extra.get("open_loop", "1")) != "0" else []
    return metrics + _closed_loop(opts, progress)


def _closed_loop(opts: BenchOptions, progress: Progress) -> list[Metric]:
    from marcer.bench import closed_loop

    n = int(opts.extra.get("scenes") or (1 if opts.quick else closed_loop.SCENES))
    tasks = closed_loop.parse_tasks(opts.extra.get("tasks") or ("pick-place" if opts.quick
                                                                 else None))
    modes = [m.strip() for m in str(opts.extra.get("modes") or ",".join(closed_loop.MODES))
             .split(",") if m.strip()]
    seeds = [opts.seed + 5000 + i for i in range(n)]
    return closed_loop.closed_loop_metrics(tasks, modes, seeds, progress)


def _open_loop(opts: BenchOptions, progress: Progress) -> list[Metric]:
    """Everything before the closed loop: single frames against the truth, and timings."""
    n_scenes = 4 if opts.quick else 50
    noises = [0.0, 2.0] if opts.quick else [0.0, 1.0, 2.0]
    frames = 20 if opts.quick else 200
    progress.start("scenes", n_scenes)
    metrics = _scene_scores([opts.seed + i for i in range(n_scenes)], noises, progress)
    progress.start("tracking", frames)
    switches = id_switches(opts.seed + 1000, frames, progress)
    metrics.append(Metric("id_switches", float(switches), "count", {"frames": frames}))
    hard_seeds = [opts.seed + 4000 + i for i in range(2 if opts.quick else 20)]
    progress.start("hard objects", len(hard_seeds))
    metrics += hard_metrics(hard_seeds, progress)
    tick_seeds = [opts.seed + 3000 + i for i in range(2 if opts.quick else SCALE_SCENES)]
    progress.start("tick", len(tick_seeds))
    metrics += tick_metrics(tick_seeds, progress)
    if not opts.quick:
        seeds = [opts.seed + 2000 + i for i in range(SCALE_SCENES)]
        progress.start("scale", len(SCALE_SIZES) * len(seeds))
        metrics += scale_metrics(SCALE_SIZES, seeds, progress)
    return metrics
