"""The motion plans a planning part (sim or robot driver) has offered: numbered, the latest
KEEP_PLANS kept for /start, each shown on the planned-trajectory topic."""

from __future__ import annotations

import itertools
from typing import Any

from marcer.actions import Action
from marcer.errors import Failure
from marcer.manipulation.solution import Solution
from marcer.ros import names, visual
from marcer.ros.codec import failure_to_wire
from marcer.ros.env import rospy, trajectory_msgs

KEEP_PLANS = 16


class PlanBook:
    """Plans by id, as the /plan services answer them and /start looks them up."""

    def __init__(self, arm_joints: tuple[str, ...]):
        self.arm_joints = arm_joints
        self.plans: dict[int, Solution] = {}
        self._ids = itertools.count(1)
        self._pub: Any = None

    def start(self) -> None:
        """The latched planned-trajectory topic (needs a running node)."""
        self._pub = rospy.Publisher(names.PLANNED_TRAJECTORY, trajectory_msgs.JointTrajectory,
                                    queue_size=2, latch=True)

    def offer(self, action: Action, result: Solution | Failure) -> dict[str, Any]:
        """The /plan answer for a planning result: its failure (logged), or a new plan's id."""
        if isinstance(result, Failure):
            rospy.logwarn("no motion plan for %s: %s %s", action, result.code.value,
                          result.detail or result.what)
            return {"failure": failure_to_wire(result)}
        plan_id = next(self._ids)
        self.plans[plan_id] = result
        for old in [k for k in self.plans if k <= plan_id - KEEP_PLANS]:
            del self.plans[old]
        if self._pub is not None:
            self._pub.publish(visual.joint_trajectory(result, self.arm_joints,
                                                      rospy.Time.now()))
        return {"plan": plan_id, "task": result.task, "duration_s": result.duration_s}

    def get(self, plan_id: int) -> Solution:
        """The plan with this id, or a ValueError saying plans are kept only so long."""
        solution = self.plans.get(plan_id)
        if solution is None:
            raise ValueError(f"no plan {plan_id} (plans are kept for {KEEP_PLANS} requests)")
        return solution
