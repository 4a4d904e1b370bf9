"""The ROS parts, one module each; `marcer ros NODE` picks them from PARTS in ros/launch.py."""
