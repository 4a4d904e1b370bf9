"""The robot_sim node: simulated hardware behind the interfaces a real arm speaks.

Like ros_control's fake controllers, but with physics: a control_msgs FollowJointTrajectory
action server plays each trajectory on the PyBullet arm (position control along the timed
points, as a joint_trajectory_controller does), a GripperCommand server closes the fingers
with bounded force (a grasp holds by friction), /joint_states goes out at 100 Hz, and each
object's pose goes out as a motion-capture TransformStamped (/vicon/<subject>/<segment>)
and on /tf. Names come from the robot model's `ros` block. /sim/truth and /sim/move_object
work as on the sim node, so tests read outcomes from physics.

/robot_sim/fault injects what real hardware does wrong, for tests: a controller that
aborts the trajectory it runs, a silent /joint_states, an arm pushed off its trajectory.
"""

from __future__ import annotations

import bisect
import time
from dataclasses import dataclass
from typing import Any

from marcer.robots import RobotModel
from marcer.ros import control_msgs, names, visual
from marcer.ros.env import actionlib, geometry_msgs, rospy
from marcer.ros.mocap import mocap_topics, transform
from marcer.ros.parts.sim import PERIODS_S, WorldPart
from marcer.ros.wire import serve
from marcer.scene.spec import SceneSpec
from marcer.sim.world import Robot, World

GOAL_TOLERANCE_RAD = 0.02
"""Every joint this close to the last point: the trajectory succeeded."""
GOAL_TIME_TOLERANCE_S = 1.0
"""How long after the trajectory's end the joints may take to get there (goal's own if set)."""
GRIPPER_REACHED_M = 0.002
GRIPPER_STALL_S = 0.15
"""Fingers that moved less than 0.3 mm in this long have stalled (closed on something)."""
GRIPPER_TIMEOUT_S = 3.0
FEEDBACK_PERIOD_S = 0.05


@dataclass
class Faults:
    """What robot_sim does wrong on request (tests only; a real arm needs no help)."""

    abort_at_s: float | None = None
    """Sim time from which the controller fails: the trajectory running then (or the next
    one to start) is aborted."""
    silent_until: float = 0.0
    """time.monotonic() until which no /joint_states goes out."""
    nudge_rad: float = 0.0
    """After the next trajectory succeeds, the first joint is pushed this far (a bump)."""


@dataclass
class _Trajectory:
    goal: Any
    times: list[float]
    positions: list[list[float]]
    start_s: float
    last_feedback: float = -1.0


class ArmController:
    """A FollowJointTrajectory action server driving the simulated arm, ticked with physics.

    Polled from the physics loop (no callbacks), so PyBullet is only touched there.
    """

    def __init__(self, world: World, model: RobotModel, faults: Faults):
        self.world, self.robot, self.model, self.faults = world, world.robot, model, faults
        self.msgs = control_msgs.messages()
        self.server = actionlib.SimpleActionServer(
            model.ros.arm_action, control_msgs.follow_joint_trajectory(), auto_start=False)
        self.active: _Trajectory | None = None

    def start(self) -> None:
        """Accept goals."""
        self.server.start()

    def _result(self, code: int, text: str = "") -> Any:
        return self.msgs.FollowJointTrajectoryResult(error_code=code, error_string=text)

    def _begin(self, goal: Any, now_s: float) -> None:
        traj = goal.trajectory
        R = self.msgs.FollowJointTrajectoryResult
        if sorted(traj.joint_names) != sorted(self.model.arm_joints):
            self.server.set_aborted(self._result(R.INVALID_JOINTS, (
                f"expected joints {list(self.model.arm_joints)}, got {list(traj.joint_names)}")))
            return
        order = [list(traj.joint_names).index(j) for j in self.model.arm_joints]
        times = [p.time_from_start.to_sec() for p in traj.points]
        if not traj.points or any(b <= a for a, b in zip(times, times[1:], strict=False)) \
                or any(len(p.positions) != len(order) for p in traj.points):
            self.server.set_aborted(self._result(
                R.INVALID_GOAL, "points must have every joint and strictly increasing times"))
            return
        positions = [[float(p.positions[i]) for i in order] for p in traj.points]
        if times[0] > 0:  # as joint_trajectory_controller: start from where the arm is
            times, positions = [0.0, *times], [self.robot.joint_positions(), *positions]
        self.active = _Trajectory(goal, times, positions, now_s)
        rospy.loginfo("trajectory of %d points, %.2f s", len(times), times[-1])

    def _hold(self) -> None:
        """Hold the arm where it is now, at rest."""
        self.robot.command_arm(self.robot.joint_positions(), [0.0] * len(self.robot.arm))

    def tick(self, now_s: float) -> None:
        """One physics tick: take a new goal or a cancel, then command the arm."""
        srv = self.server
        if srv.is_new_goal_available():
            self._begin(srv.accept_new_goal(), now_s)
        traj = self.active
        if traj is None:
            return
        R = self.msgs.FollowJointTrajectoryResult
        if srv.is_preempt_requested():
            self._hold()
            self.active = None
            srv.set_preempted(self._result(R.SUCCESSFUL, "canceled: holding position"))
            rospy.loginfo("trajectory canceled; holding position")
            return
        t = now_s - traj.start_s
        if self.faults.abort_at_s is not None and now_s >= self.faults.abort_at_s:
            self.faults.abort_at_s = None
            self._hold()
            self.active = None
            srv.set_aborted(self._result(R.PATH_TOLERANCE_VIOLATED,
                                         "injected fault: the controller gave up"))
            rospy.logwarn("trajectory aborted (injected fault)")
            return
        q_des, v_des = _sample(traj.times, traj.positions, t)
        self.robot.command_arm(q_des, v_des)
        if t - traj.last_feedback >= FEEDBACK_PERIOD_S:
            traj.last_feedback = t
            self._feedback(q_des)
        end = traj.times[-1]
        if t < end:
            return
        err = max(abs(a - b) for a, b in zip(self.robot.joint_positions(), q_des, strict=True))
        tol_s = traj.goal.goal_time_tolerance.to_sec() or GOAL_TIME_TOLERANCE_S
        if err < GOAL_TOLERANCE_RAD:
            self.active = None
            srv.set_succeeded(self._result(R.SUCCESSFUL))
            if self.faults.nudge_rad:
                self._nudge()
        elif t > end + tol_s:
            self._hold()
            self.active = None
            srv.set_aborted(self._result(R.GOAL_TOLERANCE_VIOLATED,
                                         f"{err:.3f} rad from the goal {tol_s:.1f} s after it"))

    def _nudge(self) -> None:
        q = self.robot.joint_positions()
        q[0] += self.faults.nudge_rad
        rospy.logwarn("injected fault: the arm is pushed %.2f rad", self.faults.nudge_rad)
        self.faults.nudge_rad = 0.0
        self.robot.reset(q)  # a sudden bump; the controller then holds where it was pushed

    def _feedback(self, q_des: list[float]) -> None:
        fb = self.msgs.FollowJointTrajectoryFeedback()
        fb.header.stamp = rospy.Time.now()
        fb.joint_names = list(self.model.arm_joints)
        q = self.robot.joint_positions()
        fb.desired.positions, fb.actual.positions = q_des, q
        fb.error.positions = [a - b for a, b in zip(q_des, q, strict=True)]
        self.server.publish_feedback(fb)


class GripperController:
    """A GripperCommand action server: fingers to a gap with bounded force, polled with physics.

    The result's position is the gap between the fingers (m); `stalled` says the fingers
    stopped before the commanded gap (closed on something), `reached_goal` that they got there.
    """

    def __init__(self, robot: Robot, model: RobotModel):
        self.robot, self.model = robot, model
        self.msgs = control_msgs.messages()
        self.server = actionlib.SimpleActionServer(
            model.ros.gripper_action, control_msgs.gripper_command(), auto_start=False)
        self.goal: Any = None
        self._start_s = self._still_s = 0.0
        self._width = 0.0

    def start(self) -> None:
        """Accept goals."""
        self.server.start()

    def _state(self, cls: Any) -> Any:
        width = self.robot.gripper_width()
        target = max(0.0, min(self.goal.command.position, self.model.gripper_opening_m))
        reached = abs(width - target) < GRIPPER_REACHED_M
        return cls(position=width, effort=0.0 if reached else self._force(), stalled=not reached,
                   reached_goal=reached)

    def _force(self) -> float:
        return float(self.goal.command.max_effort or self.model.finger_force_n)

    def tick(self, now_s: float) -> None:
        """One physics tick."""
        srv = self.server
        if srv.is_new_goal_available():
            self.goal = srv.accept_new_goal()
            self.robot.command_gripper(self.goal.command.position, self._force())
            self._start_s = self._still_s = now_s
            self._width = self.robot.gripper_width()
        if self.goal is None:
            return
        if srv.is_preempt_requested():
            srv.set_preempted(self._state(self.msgs.GripperCommandResult))
            self.goal = None
            return
        width = self.robot.gripper_width()
        if abs(width - self._width) > 0.0003:
            self._width, self._still_s = width, now_s
        state = self._state(self.msgs.GripperCommandResult)
        still = now_s - self._still_s >= GRIPPER_STALL_S
        if state.reached_goal and still or still and now_s - self._start_s > 2 * GRIPPER_STALL_S \
                or now_s - self._start_s > GRIPPER_TIMEOUT_S:
            srv.set_succeeded(state)
            self.goal = None


class RobotSimPart(WorldPart):
    """The World behind control_msgs action servers, /joint_states and mocap topics."""

    name = "robot_sim"
    rate_hz = 200.0
    """Twice the joint states' rate, so a late loop does not drop one."""
    periods_s = {**PERIODS_S, "joints": 0.01, "mocap": 0.02}
    """/joint_states at 100 Hz (as ros_control publishes it), mocap at 50 Hz."""

    def __init__(self, spec: SceneSpec):
        super().__init__(spec)
        self.faults = Faults()
        self.arm = ArmController(self.world, self.model, self.faults)
        self.gripper = GripperController(self.world.robot, self.model)
        self.mocap = mocap_topics(spec)

    @property
    def joint_states_topic(self) -> str:
        """The topic the robot model names."""
        return self.model.ros.joint_states

    def start(self) -> None:
        """World topics, the action servers, mocap publishers and the fault service."""
        super().start()
        self.mocap_pubs = {name: rospy.Publisher(topic, geometry_msgs.TransformStamped,
                                                 queue_size=2)
                           for name, topic in self.mocap.items()}
        self.arm.start()
        self.gripper.start()
        serve(names.ROBOT_SIM_FAULT, "fault", self._fault)

    def _physics_step(self) -> None:
        now = self.world.time_s
        self.arm.tick(now)
        self.gripper.tick(now)
        self.world.step()

    def _joint_message(self, stamp: Any) -> Any:
        robot = self.world.robot
        fingers = self.model.gripper_positions(robot.gripper_width())
        return visual.joint_state([*self.model.arm_joints, *self.model.gripper_joints],
                                  [*robot.joint_positions(), *fingers], stamp,
                                  velocities=[*robot.joint_velocities(), *[0.0] * len(fingers)])

    def _publish(self) -> None:
        now = time.monotonic()
        if now < self.faults.silent_until:
            self._next_pub["joints"] = self.faults.silent_until  # silence: skip joint states
        super()._publish()
        if self._due("mocap", now):
            stamp = rospy.Time.now()
            for name, pub in self.mocap_pubs.items():
                pose = self.world.object_pose(name)
                pub.publish(transform(pose.position, pose.orientation, stamp,
                                      names.frame_name(name)))

    def _fault(self, d: dict[str, Any]) -> dict[str, Any]:
        """{"abort_after_s"?, "silence_s"?, "nudge_rad"?}: faults to inject from now on."""
        with self.lock:
            if "abort_after_s" in d:
                self.faults.abort_at_s = self.world.time_s + float(d["abort_after_s"])
            if "silence_s" in d:
                self.faults.silent_until = time.monotonic() + float(d["silence_s"])
            if "nudge_rad" in d:
                self.faults.nudge_rad = float(d["nudge_rad"])
        rospy.logwarn("fault injected: %s", d)
        return {}


def _sample(times: list[float], positions: list[list[float]],
            t: float) -> tuple[list[float], list[float]]:
    """Position and velocity at time t, linear between points (at rest past the end)."""
    if t >= times[-1]:
        return list(positions[-1]), [0.0] * len(positions[-1])
    i = max(0, bisect.bisect_right(times, t) - 1)
    t0, t1 = times[i], times[i + 1]
    a, b = positions[i], positions[i + 1]
    s = (t - t0) / (t1 - t0)
    return ([x + (y - x) * s for x, y in zip(a, b, strict=True)],
            [(y - x) / (t1 - t0) for x, y in zip(a, b, strict=True)])

