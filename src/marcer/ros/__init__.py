"""MARCER's parts as ROS 1 nodes: topics, services and versioned JSON payloads (docs/ros.md).

Nothing here is imported by the core; `marcer ros NODE` is the only way in.
"""
