"""Runs a Solution in physics, one tick at a time, watching for what can go wrong.

`Executor.step()` issues this tick's commands; the caller then steps physics once (the
System interleaves perception, rules and other work between ticks). Joints are position
controlled along the timed waypoints; the gripper closes with a bounded force, so a
grasp holds by friction only. The executor reads the robot's own senses (joint angles,
finger width, finger and link contacts) to detect: a grasp closed on nothing, a held
object that slipped or dropped, contact with anything not allowed, joint tracking error.
Each is a TaskFailure with its kind, the segment and the object, logged at INFO.
"""

from __future__ import annotations

import bisect
from dataclasses import dataclass, field

import pybullet as p

from marcer.errors import Failure
from marcer.execution import ExecStatus
from marcer.manipulation.reasons import FailureKind, Reason, log_failure, task_failure
from marcer.manipulation.solution import Segment, Solution
from marcer.sim.world import TIME_STEP_S, World

TRACKING_TOL_RAD = 0.12
TRACKING_TICKS = 36
SETTLE_TOL_RAD = 0.01
SETTLE_MAX_S = 0.6
LOST_TICKS = 24
CONTACT_DEPTH_M = 0.0005
"""Overlap below which a reported contact point is only proximity."""


@dataclass
class ExecReport:
    """What happened: status, failure, robot time and the deepest unintended overlap."""

    status: ExecStatus = ExecStatus.RUNNING
    failure: Failure | None = None
    ticks: int = 0
    max_penetration_mm: float = 0.0
    """Deepest overlap of the robot or held object with anything it should not touch."""
    segment: int = 0
    holding: str | None = None
    log: list[str] = field(default_factory=list)

    @property
    def robot_seconds(self) -> float:
        """Simulated time the execution took."""
        return self.ticks * TIME_STEP_S


class Executor:
    """Executes one Solution on a World's robot across calls to step()."""

    def __init__(self, world: World, solution: Solution, *, held: str | None = None):
        self.world, self.solution = world, solution
        self.robot = world.robot
        detaches = [e for e in solution.events if e.kind == "detach"]
        attaches = [e for e in solution.events if e.kind == "attach"]
        if held is None and detaches and (not attaches or
                                          detaches[0].after_segment < attaches[0].after_segment):
            held = detaches[0].object
        self.report = ExecReport(holding=held)
        self._t = 0
        self._settle = 0
        self._bad_tracking = 0
        self._lost = 0
        self._started = False
        self._hold_width = self.robot.gripper_width() if held else 0.0

    # -- public -----------------------------------------------------------------------
    @property
    def status(self) -> ExecStatus:
        """Running, succeeded, failed or preempted."""
        return self.report.status

    @property
    def progress(self) -> float:
        """Fraction of the planned time done (0..1)."""
        total = self.solution.duration_s
        segs = self.solution.segments
        i = self.report.segment
        done = sum(s.duration_s for s in segs[:i])
        if i < len(segs):
            done += min(self._t * TIME_STEP_S, segs[i].duration_s)
        return 1.0 if total <= 0 else min(1.0, done / total)

    def preempt(self) -> None:
        """Stop where the arm is, keep the gripper's grip, and report PREEMPTED."""
        if self.report.status is ExecStatus.RUNNING:
            self.robot.command_arm(self.robot.joint_positions(), [0.0] * len(self.robot.arm))
            self.report.status = ExecStatus.PREEMPTED
            self.report.failure = task_failure(
                Reason(FailureKind.STOPPED, self._label(), self.report.holding or ""),
                self.solution.target, self.solution.failure_code)
            log_failure(self.solution.task, self.report.failure, "execution")

    def step(self) -> ExecStatus:
        """Check the last tick's outcome, then command this tick; the caller steps physics."""
        r = self.report
        if r.status is not ExecStatus.RUNNING:
            return r.status
        if self._started:
            self._monitor()
            if r.status is not ExecStatus.RUNNING:
                return r.status
        self._started = True
        if r.segment >= len(self.solution.segments):
            r.status = ExecStatus.SUCCEEDED
            return r.status
        seg = self.solution.segments[r.segment]
        if seg.kind == "gripper":
            self._gripper_tick(seg)
        else:
            self._arm_tick(seg)
        r.ticks += 1
        return r.status

    # -- commanding -------------------------------------------------------------------
    def _arm_tick(self, seg: Segment) -> None:
        t = self._t * TIME_STEP_S
        if t < seg.duration_s:
            q, v = _sample(seg, t)
            self.robot.command_arm(q, v)
            self._t += 1
            return
        q_end = seg.positions[-1]
        self.robot.command_arm(list(q_end), [0.0] * len(q_end))
        err = _max_err(self.robot.joint_positions(), q_end)
        self._settle += 1
        if err < SETTLE_TOL_RAD or self._settle * TIME_STEP_S >= SETTLE_MAX_S:
            if err > 5 * SETTLE_TOL_RAD:
                self._fail(FailureKind.END_NOT_REACHED, seg, detail=f"off by {err:.3f} rad")
                return
            self._next()

    def _gripper_tick(self, seg: Segment) -> None:
        if self._t == 0 and seg.gripper_width_m is not None:
            self.robot.command_gripper(seg.gripper_width_m, seg.gripper_force_n)
            self.robot.command_arm(list(seg.positions[0]), [0.0] * len(seg.positions[0]))
        self._t += 1
        if self._t * TIME_STEP_S < seg.duration_s:
            return
        if seg.grasp is not None:
            width = self.robot.gripper_width()
            both = self._finger_contacts()
            if width < seg.min_width_m or seg.grasp not in both:
                what = "closed on nothing" if width < seg.min_width_m else "not between the fingers"
                self._fail(FailureKind.GRASP_MISSED, seg, obj=seg.grasp,
                           detail=f"{what}, width {width * 1000:.1f} mm")
                return
            self.report.holding = seg.grasp
            self._hold_width = width
        self._next()

    def _next(self) -> None:
        r = self.report
        for e in self.solution.events:
            if e.after_segment == r.segment and e.kind == "detach":
                r.holding = None
        r.segment += 1
        self._t = 0
        self._settle = 0
        if r.segment >= len(self.solution.segments):
            r.status = ExecStatus.SUCCEEDED

    # -- monitoring -------------------------------------------------------------------
    def _monitor(self) -> None:
        seg = self.solution.segments[min(self.report.segment, len(self.solution.segments) - 1)]
        self._check_contacts(seg)
        if self.report.status is ExecStatus.RUNNING:
            self._check_holding(seg)
        if self.report.status is ExecStatus.RUNNING and seg.kind != "gripper":
            t = min(self._t * TIME_STEP_S, seg.duration_s)
            err = _max_err(self.robot.joint_positions(), _sample(seg, t)[0])
            self._bad_tracking = self._bad_tracking + 1 if err > TRACKING_TOL_RAD else 0
            if self._bad_tracking >= TRACKING_TICKS:
                self._fail(FailureKind.TRACKING_ERROR, seg, detail=f"{err:.2f} rad")

    def _finger_contacts(self) -> frozenset[str]:
        left = self.world.touching(self.robot.finger_links[0])
        right = self.world.touching(self.robot.finger_links[1])
        return left & right

    def _check_contacts(self, seg: Segment) -> None:
        labels, cid = self.world.labels, self.world.client
        held = self.report.holding
        # The hand may touch the objects it handles, never a table, board or tray.
        allowed_robot = {n for n in seg.allowed_contacts if n in self.world.objects}
        allowed_robot |= {held} if held else set()
        worst, worst_name = 0.0, ""
        for c in p.getContactPoints(bodyA=self.robot.body, physicsClientId=cid):
            name = labels.get(c[2], "?")
            if name not in allowed_robot and name != "robot" and -c[8] > worst:
                worst, worst_name = -c[8], name
        if held is not None:
            body = self.world.objects[held]
            for c in p.getContactPoints(bodyA=body, physicsClientId=cid):
                name = labels.get(c[2], "?")
                if name not in seg.allowed_contacts and name != "robot" and -c[8] > worst:
                    worst, worst_name = -c[8], name
        r = self.report
        r.max_penetration_mm = max(r.max_penetration_mm, worst * 1000)
        if worst > CONTACT_DEPTH_M:
            self._fail(FailureKind.UNEXPECTED_CONTACT, seg, touches=(worst_name,),
                       detail=f"{worst * 1000:.1f} mm deep")

    def _check_holding(self, seg: Segment) -> None:
        held = self.report.holding
        if held is None or (seg.kind == "gripper" and seg.gripper_width_m
                            and seg.gripper_width_m > 0):
            self._lost = 0
            return
        width = self.robot.gripper_width()
        touching = (self.world.touching(self.robot.finger_links[0])
                    | self.world.touching(self.robot.finger_links[1]))
        self._lost = 0 if held in touching else self._lost + 1
        if width < self._hold_width - 0.01 or self._lost >= LOST_TICKS:
            # A pick's own code is GRASP_FAILED, a place's PLACE_FAILED.
            self._fail(FailureKind.OBJECT_SLIPPED, seg, obj=held, what=held)

    def _label(self) -> str:
        segs = self.solution.segments
        return segs[min(self.report.segment, len(segs) - 1)].label if segs else ""

    def _fail(self, kind: FailureKind, seg: Segment, *, obj: str | None = None,
              what: str | None = None, touches: tuple[str, ...] = (), detail: str = "") -> None:
        """Stop the arm and report the failure: the object handled, unless named (obj)."""
        r = self.report
        self.robot.command_arm(self.robot.joint_positions(), [0.0] * len(self.robot.arm))
        r.status = ExecStatus.FAILED
        reason = Reason(kind, seg.label, obj if obj is not None else r.holding or "", touches,
                        detail)
        r.failure = task_failure(reason, what or obj or self.solution.target,
                                 self.solution.failure_code)
        r.log.append(str(reason))
        log_failure(self.solution.task, r.failure, "execution")


def _sample(seg: Segment, t: float) -> tuple[list[float], list[float]]:
    """Position and velocity along a timed segment at time t (linear between waypoints)."""
    times = seg.times
    if t >= times[-1]:
        return list(seg.positions[-1]), [0.0] * len(seg.positions[-1])
    i = max(0, bisect.bisect_right(times, t) - 1)
    t0, t1 = times[i], times[i + 1]
    a, b = seg.positions[i], seg.positions[i + 1]
    dt = max(t1 - t0, 1e-9)
    s = (t - t0) / dt
    return ([x + (y - x) * s for x, y in zip(a, b, strict=True)],
            [(y - x) / dt for x, y in zip(a, b, strict=True)])


def _max_err(q: list[float], q_des: list[float]) -> float:
    return max(abs(a - b) for a, b in zip(q, q_des, strict=True))


def execute(world: World, solution: Solution, *, held: str | None = None,
            max_s: float | None = None) -> ExecReport:
    """Run a solution to the end, stepping physics (for tests, benchmarks and scripts)."""
    ex = Executor(world, solution, held=held)
    limit = max_s if max_s is not None else solution.duration_s + 10.0
    while ex.step() is ExecStatus.RUNNING:
        world.step(1)
        if ex.report.ticks * TIME_STEP_S > limit:
            ex.preempt()
    return ex.report
