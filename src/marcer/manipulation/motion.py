"""Motion generation on the planning copy: IK, straight Cartesian moves, OMPL free moves.

Settings follow RECIPES.md: damped IK with 200 iterations, RRTConnect with an edge
resolution of 0.005 and a 5 mm margin, and a dense re-check of every accepted path at
0.01 rad (max joint step) before it is used.
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import pybullet as p
from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

from marcer.manipulation.geometry import Transform, angle_between, slerp
from marcer.manipulation.reasons import FailureKind, Reason
from marcer.manipulation.scene import MARGIN_M, PlanningScene

IK_POS_TOL_M = 0.002
IK_ROT_TOL_RAD = 0.02
DENSE_STEP_RAD = 0.01
WAYPOINT_STEP_RAD = 0.03
MAX_CARTESIAN_JUMP_RAD = 0.2
_LIMIT_PAD_RAD = 0.01
UPRIGHT_TOL_DEG = 30.0
"""How far a held upright object may tilt during a free move."""
RRT_ITERATIONS = 5000
"""RRTConnect's budget per try, counted in its termination checks (one per extension, about
5000 a second on the 2-core machine in the kitchen) rather than in seconds, so that a query
plans the same path, or fails the same way, however loaded the machine is."""
CARRY_SIMPLIFY_ITERATIONS = 400
"""The budget of OMPL's whole path simplification on a move that carries an object (it
finished by itself within 24-94 checks in the examples, about 0.1-0.3 s)."""
WALL_CAP_S = 10.0
"""A try stops after this long whatever its budget: only a stalled machine gets there."""
ou.setLogLevel(ou.LogLevel.LOG_WARN)
log = logging.getLogger("marcer.manipulation")


def budget(checks: int, cap_s: float) -> ob.PlannerTerminationCondition:
    """OMPL's termination condition: true after `checks` checks, or after cap_s seconds."""
    t0 = time.perf_counter()
    spent = 0

    def done() -> bool:
        nonlocal spent
        spent += 1
        if spent > checks:
            return True
        if time.perf_counter() - t0 > cap_s:
            log.warning("OMPL stopped at its wall-clock cap (%.1f s) after %d of %d checks: "
                        "this search depended on the machine's speed", cap_s, spent, checks)
            spent = checks  # spent: OMPL may ask again before it stops, and is told once
            return True
        return False

    return ob.PlannerTerminationCondition(done)


def reseed_ompl(seed: int) -> None:
    """Restart OMPL's seed generator, so that the next plan draws the same numbers for the
    same query whatever ran before it in this process (OMPL seeds each new RNG from one
    process-wide generator; reseeding it later works, only OMPL logs an error about it)."""
    ou.setLogLevel(ou.LogLevel.LOG_NONE)
    try:
        ou.RNG.setSeed(seed + 1)  # OMPL refuses 0
    finally:
        ou.setLogLevel(ou.LogLevel.LOG_WARN)


@dataclass
class MotionStats:
    """What planning cost: free-move times, collision checks, how many moves."""

    free_move_seconds: list[float] = field(default_factory=list)
    free_move_rrt: list[bool] = field(default_factory=list)
    """Per free move: whether it needed RRTConnect (else the straight joint line was free)."""
    collision_checks: int = 0


@dataclass(frozen=True)
class PathResult:
    """A planner call's answer: a joint path, or what failed (a kind, what it touches, where)."""

    path: list[list[float]] = field(default_factory=list)
    failure: FailureKind | None = None
    touches: tuple[str, ...] = ()
    """For a collision: what the arm or the held object would touch."""
    detail: str = ""
    seconds: float = 0.0
    """Planning time."""

    def reason(self, stage: str, obj: str) -> Reason:
        """This failure as a stage's reason."""
        assert self.failure is not None, "a path that was found has no reason"
        return Reason(self.failure, stage, obj, self.touches, self.detail)


@dataclass(frozen=True)
class Limits:
    """Joint limits of the arm (rad)."""

    lower: tuple[float, ...]
    upper: tuple[float, ...]

    def inside(self, q: list[float] | tuple[float, ...]) -> bool:
        """Whether q is within the limits."""
        return all(lo <= v <= hi for v, lo, hi in zip(q, self.lower, self.upper, strict=True))


class MotionPlanner:
    """IK, Cartesian moves and OMPL connections for one planning scene."""

    def __init__(self, scene: PlanningScene, timeout_s: float = WALL_CAP_S, seed: int = 0,
                 iterations: int = RRT_ITERATIONS):
        self.scene = scene
        self.seed = seed
        """Each RRTConnect try k is seeded with seed + k: the same query plans the same path."""
        model = scene.robot.model
        self.limits = Limits(tuple(lo + _LIMIT_PAD_RAD for lo in model.lower_limits),
                             tuple(hi - _LIMIT_PAD_RAD for hi in model.upper_limits))
        self.home = list(model.home)
        self.timeout_s = timeout_s
        """The wall-clock cap of one RRTConnect try (its budget is `iterations`)."""
        self.iterations = iterations
        self.stats = MotionStats()
        self.ik_seeds = [list(q) for q in model.ik_seeds]
        self.n_arm = len(model.arm_joints)
        movable = [j for j in range(p.getNumJoints(scene.body, physicsClientId=scene.client))
                   if p.getJointInfo(scene.body, j, physicsClientId=scene.client)[2]
                   != p.JOINT_FIXED]
        self._n_dof = len(movable)
        # IK answers one value per movable joint, in joint order: where the arm's are.
        self._arm_in_ik = [movable.index(j) for j in scene.robot.arm]

    # -- IK ---------------------------------------------------------------------------
    def ik(self, pose: Transform, seeds: list[list[float]]) -> list[float] | None:
        """A joint configuration reaching pose within tolerance and limits, near seeds[0]."""
        s = self.scene
        best: list[float] | None = None
        for seed in seeds:
            s.set_q(seed)
            for _ in range(2):
                sol = p.calculateInverseKinematics(
                    s.body, s.robot.ee, pose.position, pose.orientation,
                    jointDamping=[0.01] * self._n_dof, maxNumIterations=200,
                    residualThreshold=1e-6, physicsClientId=s.client)
                q = [sol[k] for k in self._arm_in_ik]
                s.set_q(q)
                if self._reached(pose):
                    break
            if not (self.limits.inside(q) and self._reached(pose)):
                continue
            if best is None or _dist(q, seeds[0]) < _dist(best, seeds[0]):
                best = q
            if _dist(q, seeds[0]) < 1.0:
                break
        return best

    def _reached(self, pose: Transform) -> bool:
        ee = self.scene.ee_pose()
        return (float(np.linalg.norm(np.subtract(ee.position, pose.position))) < IK_POS_TOL_M
                and angle_between(ee.orientation, pose.orientation) < IK_ROT_TOL_RAD)

    def seeds_for(self, pose: Transform, near: list[float]) -> list[list[float]]:
        """Rest poses to start IK from: the given one, then home and the profile's seeds
        turned toward the target (the first joint turns the arm about its base)."""
        base = self.scene.robot.model.base_xyz
        yaw = float(np.clip(math.atan2(pose.position[1] - base[1], pose.position[0] - base[0])
                            - self.scene.robot.model.base_yaw_rad,
                            self.limits.lower[0], self.limits.upper[0]))
        out = [list(near)]
        for rest in (self.home, *self.ik_seeds):
            out.append([yaw, *rest[1:]])
        return out

    def more_seeds(self, pose: Transform) -> list[list[float]]:
        """Extra rest poses with the elbow swung to either side (other IK branches)."""
        out = []
        model = self.scene.robot.model
        base = math.atan2(pose.position[1] - model.base_xyz[1],
                          pose.position[0] - model.base_xyz[0]) - model.base_yaw_rad
        for swing in (0.9, -0.9):
            q = list(self.home)
            q[0] = float(np.clip(base - swing * 0.6, self.limits.lower[0], self.limits.upper[0]))
            q[2] = swing
            out.append(q)
        return out

    def ik_valid(self, pose: Transform, near: list[float],
                 valid: Callable[[list[float]], bool]) -> list[float] | None:
        """A collision-free IK solution: near's branch first, then other rest poses."""
        for seed in [*self.seeds_for(pose, near), *self.more_seeds(pose)]:
            q = self.ik(pose, [seed])
            if q is not None and valid(q):
                return q
        return None

    # -- Cartesian --------------------------------------------------------------------
    def cartesian(self, q_start: list[float], target: Transform, *, step_m: float = 0.01,
                  margin_m: float = MARGIN_M, ignore_robot: set[int] = frozenset(),  # type: ignore[assignment]
                  ignore_held: set[int] = frozenset()) -> PathResult:  # type: ignore[assignment]
        """A straight-line move of the grasp frame from q_start's pose to target, or why not."""
        t0 = time.perf_counter()
        s = self.scene
        s.set_q(q_start)
        start = s.ee_pose()
        dist = float(np.linalg.norm(np.subtract(target.position, start.position)))
        turn = angle_between(start.orientation, target.orientation)
        n = max(1, math.ceil(max(dist / step_m, turn / 0.05)))
        path = [list(q_start)]

        def failed(kind: FailureKind, why: str, touches: tuple[str, ...] = ()) -> PathResult:
            return PathResult(failure=kind, touches=touches, detail=f"{why} at step {i}/{n}",
                              seconds=time.perf_counter() - t0)

        for i in range(1, n + 1):
            pose = slerp(start, target, i / n)
            q = self.ik(pose, [path[-1]])
            if q is None:
                return failed(FailureKind.CARTESIAN_INCOMPLETE, "no IK")
            if max(abs(a - b) for a, b in zip(q, path[-1], strict=True)) > MAX_CARTESIAN_JUMP_RAD:
                return failed(FailureKind.CARTESIAN_INCOMPLETE, "the arm would jump")
            if not s.valid(q, margin_m=margin_m, ignore_robot=ignore_robot,
                           ignore_held=ignore_held):
                hits = s.colliding(q, margin_m=margin_m, ignore_robot=ignore_robot,
                                   ignore_held=ignore_held)
                return failed(FailureKind.CARTESIAN_COLLISION, "collision", tuple(hits))
            path.append(q)
        return PathResult(path, seconds=time.perf_counter() - t0)

    # -- free moves -------------------------------------------------------------------
    def connect(self, q_start: list[float], q_goal: list[float], attempts: int = 3) -> PathResult:
        """A collision-free joint path from q_start to q_goal (OMPL RRTConnect), or why not."""
        t0 = time.perf_counter()
        checks0 = self.scene.checks
        used_rrt = False

        def answer(path: list[list[float]] | None = None, kind: FailureKind | None = None,
                   touches: list[str] | None = None, detail: str = "") -> PathResult:
            return PathResult(path or [], kind, tuple(touches or ()), detail,
                              time.perf_counter() - t0)

        try:
            self._keep_upright(q_start, q_goal)
            margin = MARGIN_M
            if not (self.scene.valid(q_start, margin_m=margin)
                    and self.scene.valid(q_goal, margin_m=margin)):
                # Start or goal sits close to something (a lifted object near its support):
                # plan with a hair of clearance rather than not at all.
                margin = 0.001
                for q, kind in ((q_start, FailureKind.START_IN_COLLISION),
                                (q_goal, FailureKind.GOAL_IN_COLLISION)):
                    if not self.scene.valid(q, margin_m=margin):
                        return answer(kind=kind, touches=self.scene.colliding(q, margin_m=margin))
            # The straight joint line, checked as densely as any RRT path, is the best
            # answer when it is free: RRTConnect would find it too, only slower and bent.
            if self.dense_ok([q_start, q_goal], margin):
                return answer(densify([q_start, q_goal], WAYPOINT_STEP_RAD),
                              detail="straight joint line")
            used_rrt = True
            for attempt in range(attempts):
                reseed_ompl(self.seed + attempt)
                path = self._rrt(q_start, q_goal, margin)
                if path is not None and self.dense_ok(path, margin):
                    return answer(densify(path, WAYPOINT_STEP_RAD), detail="RRTConnect")
            return answer(kind=FailureKind.NO_PATH,
                          detail=f"RRTConnect, {attempts} tries of {self.iterations} checks")
        finally:
            self.scene.upright_cos = None
            self.stats.free_move_seconds.append(time.perf_counter() - t0)
            self.stats.free_move_rrt.append(used_rrt)
            self.stats.collision_checks += self.scene.checks - checks0

    def _keep_upright(self, q_start: list[float], q_goal: list[float]) -> None:
        """Carry an upright held object upright (a path constraint, as MoveIt's for liquids).

        Joint-space paths are free to turn the hand over; a box held by friction then
        shifts in the fingers and stands crooked when set down.
        """
        s = self.scene
        if s.attached is None:
            return
        limit = math.cos(math.radians(UPRIGHT_TOL_DEG))
        s.set_q(q_start)
        tilt_start = s.held_tilt_cos()
        s.set_q(q_goal)
        if tilt_start >= limit and s.held_tilt_cos() >= limit:
            s.upright_cos = limit

    def _rrt(self, q_start: list[float], q_goal: list[float],
             margin: float) -> list[list[float]] | None:
        n = self.n_arm
        space = ob.RealVectorStateSpace(n)
        bounds = ob.RealVectorBounds(n)
        for i in range(n):
            bounds.setLow(i, self.limits.lower[i])
            bounds.setHigh(i, self.limits.upper[i])
        space.setBounds(bounds)
        ss = og.SimpleSetup(space)
        scene = self.scene
        ss.setStateValidityChecker(
            lambda st: scene.valid([st[i] for i in range(n)], margin_m=margin))
        ss.getSpaceInformation().setStateValidityCheckingResolution(0.005)
        start, goal = space.allocState(), space.allocState()
        for i in range(n):
            start[i], goal[i] = q_start[i], q_goal[i]
        ss.setStartAndGoalStates(start, goal)
        ss.setPlanner(og.RRTConnect(ss.getSpaceInformation()))
        if not ss.solve(budget(self.iterations, self.timeout_s)) or \
                not ss.haveExactSolutionPath():
            return None
        if self.scene.attached is not None:
            # Carrying: the whole simplification (CARRY_SIMPLIFY_ITERATIONS). A bent carry path
            # turns the wrist back and forth and the object slips round in the fingers until
            # they cannot open at the release (the kitchen's mustard, timed_rules).
            ss.simplifySolution(budget(CARRY_SIMPLIFY_ITERATIONS, self.timeout_s))
            path = ss.getSolutionPath()
        else:
            # A bounded simplification: SimpleSetup.simplifySolution runs its whole pipeline
            # (often 0.1-0.3 s, far more than the search); shortcutting does most of the good.
            path = ss.getSolutionPath()
            simplifier = ss.getPathSimplifier()
            simplifier.reduceVertices(path)
            simplifier.partialShortcutPath(path)
            simplifier.reduceVertices(path)
        return [[path.getState(k)[i] for i in range(n)] for k in range(path.getStateCount())]

    def dense_ok(self, path: list[list[float]], margin_m: float = MARGIN_M, **ignore: set[int],
                 ) -> bool:
        """Whether every point along the path, at most 0.01 rad apart, is collision-free."""
        return all(self.scene.valid(q, margin_m=margin_m, **ignore)
                   for q in densify(path, DENSE_STEP_RAD)[1:])


def _dist(a: list[float], b: list[float]) -> float:
    return float(np.max(np.abs(np.subtract(a, b))))


def densify(path: list[list[float]], step_rad: float) -> list[list[float]]:
    """The same polyline with points inserted so that no joint moves more than step_rad."""
    out = [list(path[0])]
    for a, b in zip(path, path[1:], strict=False):
        n = max(1, math.ceil(_dist(a, b) / step_rad))
        for i in range(1, n + 1):
            out.append([x + (y - x) * i / n for x, y in zip(a, b, strict=True)])
    return out
