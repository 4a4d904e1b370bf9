"""The robot_driver part: plans like the sim node, executes through a real arm's interfaces.

It serves the dispatcher's motion port (/robot_driver/plan, /start, /preempt and
/robot_driver/state, the same kinds as the sim node's) and runs each Solution segment by
segment: an arm segment as a control_msgs/FollowJointTrajectory goal, re-timed within the
robot's velocity and acceleration limits times the speed scale, a gripper segment as a
control_msgs/GripperCommand goal. The arm's state comes from /joint_states only.

Safety on this path (names and numbers from the robot model's `ros` block): a goal whose
first point is farther than the start tolerance from /joint_states is not sent; silent
/joint_states (0.5 s) or a controller that aborts, refuses or drops a goal cancels the
motion and fails it as ROBOT_FAULT; a preempt ("stop") cancels the goal, and the
controller holds the arm where it is.
"""

from __future__ import annotations

import queue
import threading
import time
from dataclasses import dataclass, field
from typing import Any

from marcer import robots
from marcer.config import Settings
from marcer.errors import ErrorCode, Failure
from marcer.manipulation.manipulator import Manipulator
from marcer.manipulation.reasons import FailureKind, Reason, task_failure
from marcer.manipulation.sim_motion import task_request
from marcer.manipulation.solution import Segment, Solution, time_parameterize
from marcer.ros import control_msgs, names
from marcer.ros.codec import action_from_wire, failure_to_wire, state_from_wire
from marcer.ros.env import actionlib, actionlib_msgs, rospy, sensor_msgs, trajectory_msgs
from marcer.ros.mirror import zone_changes
from marcer.ros.node import Part
from marcer.ros.parts.plan_book import PlanBook
from marcer.ros.wire import Awaited, JsonPublisher, serve, subscribe
from marcer.scene.layout import Layout
from marcer.scene.spec import SceneSpec

RAMP_WITHOUT_LIMITS = 1.5
"""Path-parameter acceleration (1/s^2) for a robot whose acceleration limits are not known:
the planner's own ramp."""
RESULT_GRACE_S = 5.0
"""A goal with no result this long after its planned end: the controller is gone."""
SLIP_M = 0.01
"""A held object's gap closing by more than this: it slipped out."""
STATE_PERIOD_S = 0.05
Status = actionlib_msgs.GoalStatus


def retime(path: list[list[float]], model: robots.RobotModel, scale: float) -> list[float]:
    """Waypoint times within the velocity and acceleration limits times scale.

    The path parameter's ramp is chosen so that no joint accelerates faster than its limit
    (|dq/ds| is at most the joint's velocity limit): scale * min(a_j / v_j).
    """
    if model.acceleration_limits:
        ramp = scale * min(a / v for a, v in zip(model.acceleration_limits,
                                                  model.velocity_limits, strict=True))
    else:
        ramp = scale * RAMP_WITHOUT_LIMITS
    return time_parameterize(path, model.velocity_limits, speed_fraction=scale, accel=ramp)


def _distinct(points: list[list[float]]) -> list[list[float]]:
    out = [points[0]]
    for q in points[1:]:
        if max(abs(a - b) for a, b in zip(q, out[-1], strict=True)) > 1e-6:
            out.append(q)
    return out


@dataclass
class _Run:
    """One Solution being executed."""

    plan: int
    solution: Solution
    durations: list[float]
    times: list[list[float] | None]
    """Per segment: the re-timed waypoint times (None: a gripper segment or no motion)."""
    points: list[list[list[float]]]
    segment: int = 0
    sent_at: float | None = None
    """time.monotonic() when the current segment's goal went out (None: not sent yet)."""
    fresh_after: float = 0.0
    """The next goal waits for a /joint_states newer than this (the last goal's end)."""
    canceled: bool = False
    hold_width: float = 0.0
    done: queue.Queue[tuple[int, Any]] = field(default_factory=queue.Queue)
    """(state, result) of the current goal, from actionlib's thread."""


class RobotDriverPart(Part):
    """The dispatcher's motion port over FollowJointTrajectory / GripperCommand / joint_states."""

    name = "robot_driver"
    rate_hz = 100.0

    def __init__(self, spec: SceneSpec, settings: Settings | None = None):
        settings = settings or Settings()
        self.layout = Layout(spec)
        self.model = robots.get(spec.robot)
        self.ros = self.model.ros
        self.manipulator = Manipulator(spec, self.layout, seed=settings.seed)
        self.msgs = control_msgs.messages()
        self.lock = threading.Lock()
        self.book = PlanBook(self.model.arm_joints)
        self.q: list[float] | None = None
        self.width = 0.0
        self.heard = 0.0
        """time.monotonic() of the last /joint_states."""
        self.held: str | None = None
        """What the hand holds, by the gripper's results (a gap left open on the object)."""
        self.run: _Run | None = None
        self.execution: dict[str, Any] | None = None
        self._state_at = 0.0
        self.zones: dict[str, Any] = {}
        self.peers = [
            Awaited(f"{self.ros.joint_states} (the robot)", lambda: self.q is not None),
            Awaited(f"the arm controller {self.ros.arm_action}",
                    lambda: self.arm.wait_for_server(rospy.Duration(0.01))),
            Awaited(f"the gripper controller {self.ros.gripper_action}",
                    lambda: self.gripper.wait_for_server(rospy.Duration(0.01)))]

    def start(self) -> None:
        """Action clients, the joint state subscriber, the motion port's services."""
        self.arm = actionlib.SimpleActionClient(self.ros.arm_action,
                                                control_msgs.follow_joint_trajectory())
        self.gripper = actionlib.SimpleActionClient(self.ros.gripper_action,
                                                    control_msgs.gripper_command())
        rospy.Subscriber(self.ros.joint_states, sensor_msgs.JointState, self._on_joints,
                         queue_size=1)
        self.state_pub = JsonPublisher(names.DRIVER_STATE, "driver_state", queue_size=2)
        self.book.start()
        serve(names.DRIVER_PLAN, "plan", self._plan)
        serve(names.DRIVER_START, "start", self._start)
        serve(names.DRIVER_PREEMPT, "preempt", self._preempt)
        subscribe(names.GRAPH_STATE, "graph_state", self._on_graph)

    def _on_joints(self, msg: Any) -> None:
        index = {n: i for i, n in enumerate(msg.name)}
        if not all(j in index for j in self.model.arm_joints):
            return  # another robot's or a partial message
        self.q = [float(msg.position[index[j]]) for j in self.model.arm_joints]
        fingers = [float(msg.position[index[j]]) for j in self.model.gripper_joints if j in index]
        # The profile maps joint positions to an opening (a linkage gripper is not a sum).
        self.width = (self.model.gripper_width(fingers)
                      if len(fingers) == len(self.model.gripper_joints) else 0.0)
        self.heard = time.monotonic()

    def _on_graph(self, d: dict[str, Any]) -> None:
        """The planner avoids the scene graph's zones."""
        with self.lock:
            gone, changed = zone_changes(self.zones, d["zones"])
            for name in gone:
                self.zones.pop(name, None)
                self.manipulator.scene.world.zones.pop(name, None)
            for name, center, size, on in changed:
                self.zones[name] = zone = self.layout.zone_box(name, center, size, on)
                self.manipulator.set_zone(zone)

    # -- the motion port's services -------------------------------------------------------
    def _plan(self, d: dict[str, Any]) -> dict[str, Any]:
        action = action_from_wire(d["action"])
        belief = state_from_wire(d["belief"])
        if self.q is None:
            raise ValueError(f"no {self.ros.joint_states} from the robot yet")
        with self.lock:
            self.manipulator.set_held(self.held)
            result = self.manipulator.plan(task_request(action), belief, list(self.q),
                                           self.width)
        return self.book.offer(action, result)

    def _start(self, d: dict[str, Any]) -> dict[str, Any]:
        plan_id = int(d["plan"])
        solution = self.book.get(plan_id)
        with self.lock:
            if self.run is not None:
                raise ValueError(f"plan {self.run.plan} is still running")
            self.run = self._prepare(plan_id, solution)
            self.execution = {"plan": plan_id, "status": "running", "progress": 0.0,
                              "failure": None}
        rospy.loginfo("plan %d started (%s %s, %.1f s at speed scale %.2f)", plan_id,
                      solution.task, solution.target, sum(self.run.durations),
                      self.ros.speed_scale)
        return {"plan": plan_id}

    def _prepare(self, plan_id: int, solution: Solution) -> _Run:
        times: list[list[float] | None] = []
        points: list[list[list[float]]] = []
        durations = []
        for seg in solution.segments:
            path = _distinct([list(q) for q in seg.positions])
            if seg.kind == "gripper" or len(path) < 2:
                times.append(None)
                points.append(path)
                durations.append(seg.duration_s if seg.kind == "gripper" else 0.0)
                continue
            t = retime(path, self.model, self.ros.speed_scale)
            times.append(t)
            points.append(path)
            durations.append(t[-1])
        return _Run(plan_id, solution, durations, times, points, hold_width=self.width)

    def _preempt(self, d: dict[str, Any]) -> dict[str, Any]:
        """Cancel the running goal: the controller holds the arm; the grip is kept."""
        with self.lock:
            run = self.run
            if run is not None and not run.canceled:
                run.canceled = True
                self.arm.cancel_goal()
                self.manipulator.set_held(self.held)
                rospy.loginfo("plan %d: stop, goal canceled", run.plan)
        return {}

    # -- the loop -------------------------------------------------------------------------
    def step(self, dt: float) -> None:
        """Advance the running plan, publish the driver's state."""
        if all(peer() for peer in self.peers):
            with self.lock:
                if self.run is not None:
                    self._advance(self.run)
        now = time.monotonic()
        if now - self._state_at >= STATE_PERIOD_S:
            self._state_at = now
            self.state_pub.publish({"time_s": rospy.get_time(), "held": self.held,
                                    "joints": self.q, "gripper_width_m": self.width,
                                    "execution": dict(self.execution) if self.execution
                                    else None})

    def _advance(self, run: _Run) -> None:
        now = time.monotonic()
        if run.canceled:
            self._end(run, "preempted", None)
            return
        if now - self.heard > self.ros.joint_states_timeout_s:
            self._cancel(run)
            self._fault(run, f"no joint states for {self.ros.joint_states_timeout_s:g} seconds",
                        f"{self.ros.joint_states} silent")
            return
        seg = run.solution.segments[run.segment]
        if run.sent_at is None:
            if self.heard > run.fresh_after:  # compare the start with the state after the last
                self._send(run, seg)
            return
        if self.held is not None and seg.kind != "gripper" and \
                self.width < run.hold_width - SLIP_M:
            self._cancel(run)
            self._fail(run, task_failure(Reason(FailureKind.OBJECT_SLIPPED, seg.label, self.held),
                                         self.held, run.solution.failure_code))
            return
        try:
            state, result = run.done.get_nowait()
        except queue.Empty:
            self._progress(run, min(now - run.sent_at, run.durations[run.segment]))
            if now - run.sent_at > run.durations[run.segment] + RESULT_GRACE_S:
                self._cancel(run)
                self._fault(run, "the controller did not finish the motion",
                            f"no result {RESULT_GRACE_S:g} s after the planned end")
            return
        if seg.kind == "gripper":
            self._gripper_done(run, seg, state, result)
        else:
            self._arm_done(run, seg, state, result)

    def _send(self, run: _Run, seg: Segment) -> None:
        assert self.q is not None
        start = run.points[run.segment][0]
        err, joint = max((abs(a - b), j) for a, b, j in zip(self.q, start,
                                                             self.model.arm_joints, strict=True))
        if err > self.ros.start_tolerance_rad:
            self._fault(run, "the arm is not where the motion starts",
                        f"{joint} is {err:.3f} rad from the trajectory's first point "
                        f"(tolerance {self.ros.start_tolerance_rad:g})")
            return
        run.sent_at = time.monotonic()
        done = run.done

        def finished(state: int, result: Any) -> None:
            done.put((state, result))

        if seg.kind == "gripper":
            goal = self.msgs.GripperCommandGoal()
            goal.command.position = float(seg.gripper_width_m if seg.gripper_width_m is not None
                                          else self.width)
            goal.command.max_effort = float(seg.gripper_force_n or self.model.finger_force_n)
            self.gripper.send_goal(goal, done_cb=finished)
            return
        times = run.times[run.segment]
        if times is None:  # an arm segment that does not move
            done.put((Status.SUCCEEDED, None))
            return
        goal = self.msgs.FollowJointTrajectoryGoal()
        goal.trajectory.joint_names = list(seg.joint_names)
        goal.trajectory.points = [
            trajectory_msgs.JointTrajectoryPoint(positions=q,
                                                 time_from_start=rospy.Duration.from_sec(t))
            for q, t in zip(run.points[run.segment], times, strict=True)]
        self.arm.send_goal(goal, done_cb=finished)

    def _arm_done(self, run: _Run, seg: Segment, state: int, result: Any) -> None:
        if state == Status.SUCCEEDED and (result is None or result.error_code == 0):
            self._next(run)
            return
        text = f"{result.error_code} {result.error_string}".strip() if result else ""
        if state == Status.REJECTED:
            self._fault(run, "the arm controller refused the motion", text)
        elif state in (Status.PREEMPTED, Status.RECALLED):
            self._fault(run, "the arm controller dropped the motion", text)
        else:
            self._fault(run, "the arm controller aborted the motion", text)

    def _gripper_done(self, run: _Run, seg: Segment, state: int, result: Any) -> None:
        if state != Status.SUCCEEDED or result is None:
            self._fault(run, "the gripper controller failed", f"goal state {state}")
            return
        if seg.grasp is not None:
            if result.position < seg.min_width_m:
                self._fail(run, task_failure(Reason(
                    FailureKind.GRASP_MISSED, seg.label, seg.grasp,
                    detail=f"closed on nothing, gap {result.position * 1000:.1f} mm"),
                    seg.grasp, run.solution.failure_code))
                return
            self.held = seg.grasp
            run.hold_width = float(result.position)
        self._next(run)

    def _next(self, run: _Run) -> None:
        for e in run.solution.events:
            if e.after_segment == run.segment and e.kind == "detach":
                self.held = None
        run.segment += 1
        run.sent_at = None
        run.fresh_after = time.monotonic()
        self._progress(run, 0.0)
        if run.segment >= len(run.solution.segments):
            self.manipulator.commit(run.solution)
            self.held = self.manipulator.memory.held
            self._end(run, "succeeded", None)

    def _progress(self, run: _Run, into_segment_s: float) -> None:
        """0..1 through the plan's re-timed duration, for the dispatcher's feedback."""
        assert self.execution is not None
        total = sum(run.durations)
        done = sum(run.durations[:run.segment]) + into_segment_s
        self.execution["progress"] = round(min(1.0, done / total), 3) if total > 0 else 1.0

    def _cancel(self, run: _Run) -> None:
        if run.sent_at is not None:
            seg = run.solution.segments[run.segment]
            (self.gripper if seg.kind == "gripper" else self.arm).cancel_goal()

    def _fault(self, run: _Run, what: str, detail: str) -> None:
        rospy.logerr("plan %d: %s (%s)", run.plan, what, detail)
        self._fail(run, Failure(ErrorCode.ROBOT_FAULT, what, detail))

    def _fail(self, run: _Run, failure: Failure) -> None:
        self.manipulator.set_held(self.held)
        self._end(run, "failed", failure)

    def _end(self, run: _Run, status: str, failure: Failure | None) -> None:
        assert self.execution is not None
        self.execution.update(status=status, failure=failure_to_wire(failure))
        self.run = None
        rospy.loginfo("plan %d %s", run.plan, status)

    def close(self) -> None:
        """Release the planning copy."""
        self.manipulator.close()
