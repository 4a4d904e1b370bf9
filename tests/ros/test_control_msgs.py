"""The generated control_msgs actions match the published noetic definitions."""

from __future__ import annotations

import pytest

pytest.importorskip("rospy")

from marcer.ros import control_msgs  # noqa: E402

# control_msgs 1.5 (noetic), as every generated client in other languages records them.
PUBLISHED = {
    "FollowJointTrajectoryAction": "bc4f9b743838566551c0390c65f1a248",
    "FollowJointTrajectoryGoal": "69636787b6ecbde4d61d711979bc7ecb",
    "GripperCommandAction": "950b2a6ebe831f5d4f4ceaba3d8be01e",
    "GripperCommandGoal": "86fd82f4ddc48a4cb6856cfa69217e43",
}


@pytest.mark.parametrize("name", sorted(PUBLISHED))
def test_md5_equals_the_published_one(name: str) -> None:
    cls = getattr(control_msgs.messages(), name)
    assert cls._type == f"control_msgs/{name}"
    assert cls._md5sum == PUBLISHED[name]


def test_a_goal_round_trips_through_serialisation() -> None:
    from io import BytesIO

    m = control_msgs.messages()
    goal = m.FollowJointTrajectoryGoal()
    goal.trajectory.joint_names = ["a", "b"]
    buf = BytesIO()
    goal.serialize(buf)
    back = m.FollowJointTrajectoryGoal()
    back.deserialize(buf.getvalue())
    assert back.trajectory.joint_names == ["a", "b"]
    assert m.FollowJointTrajectoryResult.PATH_TOLERANCE_VIOLATED == -4
