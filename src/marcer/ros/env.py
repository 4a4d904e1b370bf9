"""Import rospy and the standard messages, or fail with the command that installs them."""

from __future__ import annotations

try:
    import actionlib
    import actionlib_msgs.msg as actionlib_msgs
    import geometry_msgs.msg as geometry_msgs
    import rospy
    import sensor_msgs.msg as sensor_msgs
    import std_msgs.msg as std_msgs
    import tf2_msgs.msg as tf2_msgs
    import trajectory_msgs.msg as trajectory_msgs
    import visualization_msgs.msg as visualization_msgs
except ImportError as exc:  # pragma: no cover - depends on the machine
    raise ImportError(
        f"ROS 1 is not importable here ({exc}). Install it and link it into the project's "
        "environment with `make ros-setup` (Debian 12: ros-core, python3-rospy, "
        "python3-actionlib and the message packages; see docs/ros.md).") from exc

__all__ = ["actionlib", "actionlib_msgs", "geometry_msgs", "rospy", "sensor_msgs", "std_msgs",
           "tf2_msgs", "trajectory_msgs", "visualization_msgs"]
