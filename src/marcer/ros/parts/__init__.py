"""The ROS parts, one module each; `marcer ros NODE` builds them (`ros/commands.py`'s
`parts_for`), and `ros/launch.py` starts them as processes."""
