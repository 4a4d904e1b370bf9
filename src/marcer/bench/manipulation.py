"""The `manipulation` suite: pick-and-place and stacking on seeded random block scenes.

Each scene has 3-8 blocks on one table, some stacked, with random yaw. In each scene the
robot moves one clear block to a free spot on the table, then stacks another clear
block on a third. Success is judged in physics (Relations after settling), never by a
planner's return value.
"""

from __future__ import annotations

import math
import random
import statistics
from typing import Any

from marcer import robots
from marcer.bench.registry import BenchOptions, Metric, Progress, suite
from marcer.bench.stats import percentile
from marcer.manipulation import Manipulator, Solution, TaskRequest, TaskRun
from marcer.manipulation.verify import planned_penetration_mm
from marcer.scene.relations import Relations
from marcer.scene.spec import NAMED_COLORS, SceneSpec, parse_scene
from marcer.sim.world import World

SCENES = 50
QUICK_SCENES = 3
MAX_SPOT_M = 0.75
"""Farthest a block stands from the base (m), for a robot that reaches farther."""
REACH_MARGIN_M = 0.05
"""How far inside the robot's reach blocks stand: stacking needs room to turn the hand."""
TABLE = {"name": "table", "kind": "table", "center": [0.55, 0.0], "size": [0.6, 0.9]}


def random_block_scene(rng: random.Random, index: int, robot: str = "panda") -> SceneSpec:
    """A table with 3-8 blocks at random spots and yaws, some of them stacked, within the
    robot's reach."""
    reach = min(MAX_SPOT_M, robots.get(robot).reach_m - REACH_MARGIN_M)
    n = rng.randint(3, 8)
    colors = list(NAMED_COLORS)
    objects: list[dict[str, Any]] = []
    spots: list[tuple[float, float]] = []
    clear_tops: list[str] = []
    for i in range(n):
        name = f"block {i + 1}"
        size = round(rng.uniform(0.045, 0.055), 3)
        obj: dict[str, Any] = {"name": name, "kind": "block", "color": colors[i % len(colors)],
                               "size": size, "yaw": round(rng.uniform(-45, 45), 1)}
        if clear_tops and rng.random() < 0.3:
            base = rng.choice(clear_tops)
            clear_tops.remove(base)
            obj["on"] = base
        else:
            xy = _spot(rng, spots, reach)
            if xy is None:
                break
            spots.append(xy)
            obj["on"], obj["at"] = "table", [round(xy[0], 3), round(xy[1], 3)]
        clear_tops.append(name)
        objects.append(obj)
    raw = {"name": f"blocks-{index}", "robot": robot, "surfaces": [TABLE], "objects": objects}
    return parse_scene(raw, file=f"<random scene {index}>")


def _spot(rng: random.Random, taken: list[tuple[float, float]],
          reach_m: float) -> tuple[float, float] | None:
    for _ in range(200):
        x, y = rng.uniform(0.35, 0.72), rng.uniform(-0.32, 0.32)
        if math.hypot(x, y) < reach_m and all(math.dist((x, y), t) > 0.11 for t in taken):
            return (x, y)
    return None


def _clear_blocks(world: World) -> list[str]:
    rel = Relations(world.layout, world.state())
    return sorted(n for n in world.objects if rel.clear(n))


class _Tally:
    """Outcomes and costs collected over the scenes."""

    def __init__(self) -> None:
        self.pick_place: list[bool] = []
        self.stack: list[bool] = []
        self.free_moves: list[float] = []
        self.rrt_moves: list[float] = []
        self.task_plans: list[float] = []
        self.checks: list[int] = []
        self.robot_s: list[float] = []
        self.penetration_mm = 0.0
        self.planned_penetration_mm = 0.0
        self.failures: list[str] = []

    def add(self, r: TaskRun) -> None:
        if isinstance(r.plan, Solution):
            self.free_moves.extend(r.plan.free_move_seconds)
            self.rrt_moves.extend(t for t, rrt in zip(r.plan.free_move_seconds,
                                                      r.plan.free_move_rrt, strict=True) if rrt)
            self.task_plans.append(r.plan.planning_seconds)
            self.checks.append(r.plan.collision_checks)
        if r.report is not None:
            self.penetration_mm = max(self.penetration_mm, r.report.max_penetration_mm)
        if not r.ok and r.failure is not None:
            self.failures.append(f"{r.failure.code.value}: {r.failure.detail}")


def _run_checked(m: Manipulator, world: World, request: TaskRequest,
                 tally: _Tally) -> TaskRun:
    """Run a request, and re-check the executed plan densely in the planning copy."""
    state, width, held = world.state(), world.robot.gripper_width(), m.memory.held
    result = m.run(world, request)
    if isinstance(result.plan, Solution) and result.ok:
        depth = planned_penetration_mm(m.scene, result.plan, dict(state.objects), width, held)
        tally.planned_penetration_mm = max(tally.planned_penetration_mm, depth)
    return result


def _move(m: Manipulator, world: World, obj: str, target: str, tally: _Tally) -> bool:
    """Pick obj and place it on target; True if physics then shows obj on target."""
    results = [_run_checked(m, world, TaskRequest("pick", object=obj), tally)]
    if results[0].ok:
        results.append(_run_checked(m, world, TaskRequest("place", target=target), tally))
    for r in results:
        tally.add(r)
    m.reset()
    if not all(r.ok for r in results) or len(results) < 2:
        return False
    tally.robot_s.append(sum(r.report.robot_seconds for r in results if r.report))
    world.settle()
    rel = Relations(world.layout, world.state())
    return rel.on(obj, target) and (target in world.objects or rel.support_of(obj) == target)


def run_scene(spec: SceneSpec, rng: random.Random, tally: _Tally, seed: int) -> None:
    """One pick-and-place onto the table and one stacking in a fresh world."""
    with World(spec) as world:
        m = Manipulator(spec, seed=seed)
        try:
            clear = _clear_blocks(world)
            a = rng.choice(clear)
            tally.pick_place.append(_move(m, world, a, "table", tally))
            m.run(world, TaskRequest("ready"))
            clear = [c for c in _clear_blocks(world) if c != a] or _clear_blocks(world)
            top, base = rng.sample(clear, 2) if len(clear) >= 2 else (clear[0], a)
            tally.stack.append(_move(m, world, top, base, tally))
        finally:
            m.close()


def rate(xs: list[bool]) -> float:
    """The fraction of True values (0 when there are none)."""
    return sum(xs) / len(xs) if xs else 0.0


def med(xs: list[float]) -> float:
    """The median (0 when there are none)."""
    return float(statistics.median(xs)) if xs else 0.0


def p95(xs: list[float]) -> float:
    """The 95th percentile (0 when there are none)."""
    return percentile(xs, 0.95, empty=0.0)


CLUTTER = {
    "name": "clutter",
    "surfaces": [
        {"name": "left table", "kind": "table", "center": [0.5, -0.3], "size": [0.4, 0.36]},
        {"name": "right table", "kind": "table", "center": [0.5, 0.3], "size": [0.4, 0.36]},
        {"name": "shelf", "kind": "shelf", "center": [0.1, 0.6], "size": [0.36, 0.36],
         "levels": [{"name": "bottom shelf", "top": 0.02},
                    {"name": "top shelf", "top": 0.3, "depth": 0.14}]}],
    "objects": [
        {"name": f"box {i}", "kind": "box", "color": "gray", "size": [0.06, 0.06, 0.25],
         "on": table, "at": at}
        for i, (table, at) in enumerate([("left table", [0.45, -0.3]),
                                         ("right table", [0.45, 0.3]),
                                         ("right table", [0.6, 0.2])])],
}


def clutter_free_moves(seed: int, n: int, robot: str = "panda",
                       ) -> tuple[list[float], list[bool]]:
    """Plan free moves between random collision-free arm poses among tall boxes and a shelf.

    Block scenes are open enough that most free moves are a checked straight joint
    line; these problems make RRTConnect do the work. Returns the planning times of the
    moves that needed it, and whether each such move found a path.
    """
    spec = parse_scene({**CLUTTER, "robot": robot}, file="<clutter>")
    m = Manipulator(spec, seed=seed)
    rng = random.Random(seed)
    scene, motion = m.scene, m.motion
    lo, hi = motion.limits.lower, motion.limits.upper
    times: list[float] = []
    solved: list[bool] = []
    try:
        scene.set_q(list(scene.robot.model.home), scene.robot.model.gripper_opening_m)
        while len(times) < n:
            qs: list[list[float]] = []
            while len(qs) < 2:
                q = [rng.uniform(a, b) for a, b in zip(lo, hi, strict=True)]
                if scene.valid(q) and scene.ee_pose().position[2] > 0.05:
                    qs.append(q)
            result = motion.connect(qs[0], qs[1])
            if motion.stats.free_move_rrt[-1]:
                times.append(motion.stats.free_move_seconds[-1])
                solved.append(result.failure is None)
    finally:
        m.close()
    return times, solved


@suite("manipulation")
def run(opts: BenchOptions, progress: Progress) -> list[Metric]:
    """Run the suite; metric names as in spec/cli-json.md."""
    n = QUICK_SCENES if opts.quick else int(opts.extra.get("scenes", SCENES))
    robot = str(opts.extra.get("robot", "panda"))
    tally = _Tally()
    progress.start("manipulation scenes", n)
    for i in range(n):
        rng = random.Random(opts.seed * 1000 + i)
        run_scene(random_block_scene(rng, i, robot), rng, tally, opts.seed)
        progress.advance()
    n_moves = 5 if opts.quick else int(opts.extra.get("clutter_moves", 40))
    clutter_s, clutter_ok = clutter_free_moves(opts.seed, n_moves, robot)
    params = {"scenes": n, "blocks": "3-8", "seed": opts.seed, "robot": robot}
    moves = {**params, "per": "free move", "moves": len(tally.free_moves),
             "needing_rrt": len(tally.rrt_moves)}
    hard = {"scene": "clutter", "per": "free move needing RRTConnect", "moves": n_moves,
            "solved": sum(clutter_ok), "seed": opts.seed, "robot": robot}
    return [
        Metric("pick_place_success_rate", rate(tally.pick_place), "ratio", params),
        Metric("stack_success_rate", rate(tally.stack), "ratio", params),
        Metric("motion_plan_seconds_median", med(tally.free_moves), "s", moves),
        Metric("motion_plan_seconds_p95", p95(tally.free_moves), "s", moves),
        Metric("motion_plan_seconds_median", med(clutter_s), "s", hard),
        Metric("motion_plan_seconds_p95", p95(clutter_s), "s", hard),
        Metric("motion_plan_seconds_median", med(tally.task_plans), "s",
               {**params, "per": "task"}),
        Metric("motion_plan_seconds_p95", p95(tally.task_plans), "s", {**params, "per": "task"}),
        Metric("robot_seconds_per_pick_place_median", med(tally.robot_s), "s", params),
        Metric("max_penetration_mm", tally.penetration_mm, "mm",
               {**params, "checked": "in physics, every 1/240 s tick"}),
        Metric("max_penetration_mm", tally.planned_penetration_mm, "mm",
               {**params, "checked": "planned trajectories replayed at 0.01 rad"}),
        Metric("collision_checks_per_plan_median", med([float(c) for c in tally.checks]),
               "checks", params),
    ]
