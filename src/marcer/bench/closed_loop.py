"""Closed-loop perception: whole tasks run through the System with each perception mode.

Open-loop scores (one frame against the truth) miss what matters when the robot acts on
its belief: a stacked block measured 1.6 cm off gets a block placed beside it, a knocked
block stays in the belief, re-planning then finds nothing. Here each task runs end to end
(language left out: goals and action lists given in code) with `mocap` and with `rgbd`,
success judged in physics, and after every executed action the belief's position error of
every object is taken against the truth (objects resting on another object reported apart).

The scene distribution, frozen before any tuning (change it only with a new name):

- One table (centre 0.55, 0; 0.6 x 0.9 m), the robot at the origin, the person at (1.2, 0).
- Blocks: edge uniform 4.5-5.5 cm, yaw uniform -45..45 deg, distinct saturated colours
  (red, green, blue, yellow, orange, purple, pink, cyan), on the table at least 11 cm apart
  (centres) in x 0.35-0.72, y -0.32..0.32 and within 0.75 m of the robot.
- `pick-place`: 3-6 blocks; one at random is picked and placed at a free spot of the table
  (at least 11 cm from the others). Success: no error, the block rests on the table within
  2 cm of the spot, nothing held.
- `stack-3` / `stack-4`: 3-6 (4-6) blocks; the goal stacks 3 (4) of them, chosen at random,
  into one tower. Success: no error and every on(...) of the goal holds in physics.
- `unstack-rebuild`: 4-6 blocks, the first standing on the second; the goal puts the
  second on the first and a third on the second (the first must be moved away first).
- `pour-into-glass`: the kitchen's water bottle (blue, 5.5 x 18 cm) and its glass (pale blue, 6.5 x
  10 cm) at random free spots; pick the bottle, pour into the glass, put it back on the
  table. Success: no error, the three actions executed, bottle and glass upright on the
  table once at rest (up to 5 s after the last action), nothing held.
- `wipe-table`: the kitchen's sponge (yellow, 7 x 5 x 3 cm) at a random spot and 1-3 blocks;
  pick the sponge, wipe the table, put it down. Success: no error, the three actions done,
  nothing held.
"""

from __future__ import annotations

import logging
import math
import random
import statistics
from dataclasses import dataclass, field
from typing import Any

from marcer.actions import Action
from marcer.bench.registry import BenchSettingError, Metric, Progress
from marcer.bench.stats import percentile
from marcer.config import Settings
from marcer.planning.goals import Goal, Literal
from marcer.scene.relations import is_settled
from marcer.scene.spec import SceneSpec, parse_scene

log = logging.getLogger("marcer.bench")

TASKS = ("pick-place", "stack-3", "stack-4", "unstack-rebuild", "pour-into-glass",
         "wipe-table")
"""Bench task names (not action types: each task runs several actions)."""
MODES = ("mocap", "rgbd")
SCENES = 30
COLORS = ("red", "green", "blue", "yellow", "orange", "purple", "pink", "cyan")
TABLE: dict[str, Any] = {"name": "table", "kind": "table", "center": [0.55, 0.0],
                         "size": [0.6, 0.9]}
SPACING_M = 0.11
PLACE_TOLERANCE_M = 0.02
TIMEOUT_S = 240.0
"""Simulated seconds a task may take (a 4-high tower with re-planning takes about 60)."""
SETTLE_STEP_S = 0.5
SETTLE_MAX_S = 5.0
"""Simulated seconds given to what was set down to come to rest before the judging."""
STACKED_TARGET_MM = 5.0


@dataclass
class Trial:
    """One task on one scene: what to submit and how to judge it in physics."""

    task: str
    spec: SceneSpec
    goal: Goal | None = None
    actions: list[Action] = field(default_factory=list)
    spot: tuple[float, float] | None = None
    """pick-place: where the block must end up."""
    moved: str | None = None


def _spot(rng: random.Random, taken: list[tuple[float, float]]) -> tuple[float, float]:
    for _ in range(500):
        x, y = rng.uniform(0.35, 0.72), rng.uniform(-0.32, 0.32)
        if math.hypot(x, y) < 0.75 and all(math.dist((x, y), t) > SPACING_M for t in taken):
            taken.append((x, y))
            return (round(x, 3), round(y, 3))
    raise RuntimeError("no free spot (the distribution asks for too many objects)")


def _blocks(rng: random.Random, n: int, taken: list[tuple[float, float]],
            stack_first: bool = False) -> list[dict[str, Any]]:
    colors = rng.sample(COLORS, n)
    out: list[dict[str, Any]] = []
    for i, color in enumerate(colors):
        obj: dict[str, Any] = {"name": f"{color} block", "kind": "block", "color": color,
                               "size": round(rng.uniform(0.045, 0.055), 3),
                               "yaw": round(rng.uniform(-45.0, 45.0), 1)}
        if stack_first and i == 0:
            obj["size"] = 0.045  # the upper block of the stack is never the wider one
        out.append(obj)
    for i, obj in enumerate(out):
        if stack_first and i == 0:
            continue
        obj["on"], obj["at"] = "table", list(_spot(rng, taken))
    if stack_first:
        out[0]["on"] = out[1]["name"]
        out[1]["size"] = max(out[1]["size"], 0.05)
    return out


def _scene(name: str, objects: list[dict[str, Any]]) -> SceneSpec:
    raw = {"name": name, "robot": "panda", "user": {"position": [1.2, 0.0]},
           "surfaces": [TABLE], "objects": objects}
    return parse_scene(raw, file=f"<{name}>")


def _tower(names: list[str]) -> Goal:
    return Goal(tuple(Literal("on", (a, b)) for a, b in zip(names, names[1:], strict=False)))


def parse_tasks(text: str | None) -> list[str]:
    """A comma-separated task list (None: all); a BenchSettingError names an unknown one."""
    if not text:
        return list(TASKS)
    tasks = [t.strip() for t in text.split(",") if t.strip()]
    unknown = [t for t in tasks if t not in TASKS]
    if unknown:
        raise BenchSettingError(f"unknown closed-loop task(s) {', '.join(unknown)} "
                                f"(known: {', '.join(TASKS)})")
    return tasks


def make_trial(task: str, seed: int) -> Trial:
    """The seeded scene and request of one task (the frozen distribution above)."""
    rng = random.Random(f"{task}:{seed}")
    taken: list[tuple[float, float]] = []
    name = f"{task}-{seed}"
    if task == "pick-place":
        objs = _blocks(rng, rng.randint(3, 6), taken)
        obj = rng.choice(objs)["name"]
        spot = _spot(rng, taken)
        return Trial(task, _scene(name, objs), actions=[Action("pick", obj),
                                                         Action("place", "table", xy=spot)],
                     spot=spot, moved=obj)
    if task in ("stack-3", "stack-4"):
        height = int(task[-1])
        objs = _blocks(rng, rng.randint(height, 6), taken)
        names = rng.sample([o["name"] for o in objs], height)
        return Trial(task, _scene(name, objs), goal=_tower(names))
    if task == "unstack-rebuild":
        objs = _blocks(rng, rng.randint(4, 6), taken, stack_first=True)
        a, b, c = (o["name"] for o in objs[:3])
        return Trial(task, _scene(name, objs), goal=_tower([c, b, a]))
    if task == "pour-into-glass":
        objs = [{"name": "bottle", "kind": "bottle", "color": "blue", "size": [0.055, 0.18],
                 "on": "table", "at": list(_spot(rng, taken)), "contains": "water"},
                {"name": "glass", "kind": "cup", "color": [0.7, 0.85, 0.95],
                 "size": [0.065, 0.10], "on": "table", "at": list(_spot(rng, taken))}]
        return Trial(task, _scene(name, objs), actions=[
            Action("pick", "bottle"), Action("pour", "glass"), Action("place", "table")])
    if task == "wipe-table":
        objs = [{"name": "sponge", "kind": "sponge", "color": "yellow",
                 "size": [0.07, 0.05, 0.03], "on": "table", "at": list(_spot(rng, taken)),
                 "yaw": round(rng.uniform(-45.0, 45.0), 1)}]
        blocks = _blocks(rng, rng.randint(1, 3), taken)
        objs += [b for b in blocks if b["color"] != "yellow"]
        return Trial(task, _scene(name, objs), actions=[
            Action("pick", "sponge"), Action("wipe", "table"), Action("place", "table")])
    raise KeyError(f"unknown closed-loop task {task!r} (known: {', '.join(TASKS)})")


@dataclass
class Outcome:
    """How one trial went: success in physics, and the belief's errors after each action."""

    ok: bool
    detail: str
    errors_mm: list[float] = field(default_factory=list)
    stacked_errors_mm: list[float] = field(default_factory=list)


def _judge(trial: Trial, system: Any) -> tuple[bool, str]:
    """Success in physics (and no error reported)."""
    rel = system.relations()
    if system.outcome.error is not None:
        return False, f"error {system.outcome.error.value}"
    if rel.holding() is not None:
        return False, f"still holding {rel.holding()}"
    if trial.goal is not None:
        unmet = [lit for lit in trial.goal.literals if not rel.on(*lit.args)]
        return not unmet, "; ".join(f"{lit} does not hold" for lit in unmet)
    done = [a.op for a in system.dispatcher.log]
    if done != [a.op for a in trial.actions]:
        return False, f"executed {done}"
    if trial.spot is not None and trial.moved is not None:
        pos = system.world.state().objects[trial.moved].position
        off = math.dist(pos[:2], trial.spot)
        if not rel.on(trial.moved, "table") or off > PLACE_TOLERANCE_M:
            return False, f"{trial.moved} {off * 100:.1f} cm from the spot"
    for name in trial.spec.objects:
        if name.kind in ("bottle", "cup") and not rel.on(name.name, "table"):
            return False, f"{name.name} is not standing on the table"
    return True, "ok"


def _belief_errors(system: Any, out: Outcome) -> None:
    """Every believed object's position error against the truth, now (mm)."""
    truth = system.world.state().objects
    rel = system.relations()
    held = rel.holding()
    for name in system.graph.objects():
        if name not in truth or name == held:
            continue
        err = 1000.0 * math.dist(system.graph.object(name).position, truth[name].position)
        support = rel.support_of(name)
        (out.stacked_errors_mm if support in truth else out.errors_mm).append(err)


def _settle(system: Any) -> None:
    """Let what was set down come to rest before judging: a tall bottle let go a degree off
    upright rocks on its rim for a second or two (at most SETTLE_MAX_S, then judge as is)."""
    waited = 0.0
    while waited < SETTLE_MAX_S:
        system.advance(SETTLE_STEP_S)
        waited += SETTLE_STEP_S
        if all(is_settled(o) for o in system.world.state().objects.values()):
            return


def run_trial(trial: Trial, mode: str, seed: int) -> Outcome:
    """Run one trial headless with one perception mode."""
    from marcer.system import System  # the simulator, only when a trial runs

    system = System(trial.spec, Settings().merged(perception=mode, seed=seed))
    out = Outcome(False, "")
    try:
        if trial.goal is not None:
            system.achieve(trial.goal, source="bench")
        else:
            system.do(list(trial.actions), source="bench")
        done, end = 0, system.clock.sim_s + TIMEOUT_S
        system.tick()
        while system.dispatcher.busy and system.clock.sim_s < end:
            system.tick()
            if len(system.dispatcher.log) > done:
                done = len(system.dispatcher.log)
                _belief_errors(system, out)
        if system.dispatcher.busy:
            out.detail = f"still busy after {TIMEOUT_S:g} s"
            return out
        _settle(system)
        out.ok, out.detail = _judge(trial, system)
        return out
    finally:
        system.close()


def closed_loop_metrics(tasks: list[str], modes: list[str], seeds: list[int],
                        progress: Progress) -> list[Metric]:
    """closed_loop_success_rate per mode x task over the seeds (its params name each failed
    seed and why; a trial that raises counts as failed, its exception named and logged), and
    the belief's position errors after each action (all objects; objects resting on another
    object apart)."""
    out: list[Metric] = []
    progress.start("closed loop", len(tasks) * len(modes) * len(seeds))
    for mode in modes:
        for task in tasks:
            oks: list[bool] = []
            failures: dict[str, str] = {}
            free: list[float] = []
            stacked: list[float] = []
            for seed in seeds:
                try:
                    result = run_trial(make_trial(task, seed), mode, seed)
                except Exception as exc:  # noqa: BLE001 - one trial's bug must not lose the run
                    log.exception("closed loop %s %s seed %d crashed", task, mode, seed)
                    result = Outcome(False, f"crashed: {type(exc).__name__}: {exc}")
                oks.append(result.ok)
                free += result.errors_mm
                stacked += result.stacked_errors_mm
                if not result.ok:
                    failures[str(seed)] = result.detail
                progress.advance()
            params: dict[str, Any] = {"mode": mode, "task": task, "scenes": len(seeds)}
            out.append(Metric("closed_loop_success_rate", round(sum(oks) / len(oks), 3),
                              "ratio", {**params, "failures": failures}))
            for label, xs in (("closed_loop_position_error_mm", free + stacked),
                              ("closed_loop_stacked_error_mm", stacked)):
                if xs:
                    out.append(Metric(f"{label}_median", round(statistics.median(xs), 2), "mm",
                                      params))
                    out.append(Metric(f"{label}_p95", round(percentile(xs, 0.95), 2), "mm", params))
    return out
