"""Robot models by key: joints, limits, end effector, gripper, reach. Pure data: the scene
file names one, and the simulator, the interface and ROS build from it."""

from __future__ import annotations

from dataclasses import dataclass, field

from marcer.registry import Registry


@dataclass(frozen=True)
class RosControllers:
    """The ROS names and safety margins a real (or simulated) controller is reached by."""

    arm_action: str = "/arm_controller/follow_joint_trajectory"
    """control_msgs/FollowJointTrajectory action server for the arm joints."""
    gripper_action: str = "/gripper_controller/gripper_cmd"
    """control_msgs/GripperCommand action server for the gripper."""
    joint_states: str = "/joint_states"
    """sensor_msgs/JointState topic the arm's current positions are read from."""
    speed_scale: float = 0.3
    """Fraction of the velocity/acceleration limits trajectories are timed for on this path."""
    start_tolerance_rad: float = 0.05
    """A goal whose first point is farther than this from /joint_states (any joint) is refused."""
    joint_states_timeout_s: float = 0.5
    """No /joint_states for this long aborts the running goal."""


@dataclass(frozen=True)
class RobotModel:
    """What the rest of the system needs to know about one arm and its gripper."""

    key: str
    urdf: str
    """Path relative to pybullet_data."""
    arm_joints: tuple[str, ...]
    lower_limits: tuple[float, ...]
    upper_limits: tuple[float, ...]
    velocity_limits: tuple[float, ...]
    """rad/s, per arm joint."""
    effort_limits: tuple[float, ...]
    ee_link: str
    """The grasp point between the fingertips."""
    gripper_joints: tuple[str, ...]
    gripper_opening_m: float
    """Widest object the open gripper fits around."""
    finger_force_n: float
    home: tuple[float, ...]
    """The ready pose, arm joints in radians."""
    reach_m: float
    """Horizontal distance from the base within which objects may be placed in a scene."""
    acceleration_limits: tuple[float, ...] = ()
    """rad/s^2, per arm joint (empty: not known)."""
    ros: RosControllers = field(default_factory=RosControllers)
    """How the ROS controller interface reaches this arm."""


_ROBOTS: Registry[RobotModel] = Registry("robot")


def register(model: RobotModel) -> RobotModel:
    """Add a robot model; a key is registered once."""
    return _ROBOTS.add(model.key, model)


def get(key: str) -> RobotModel:
    """The robot model for a key, or a KeyError naming the known ones."""
    return _ROBOTS.get(key)


def keys() -> list[str]:
    """The registered robot keys."""
    return _ROBOTS.names()


PANDA = register(RobotModel(
    key="panda",
    urdf="franka_panda/panda.urdf",
    arm_joints=tuple(f"panda_joint{i}" for i in range(1, 8)),
    lower_limits=(-2.9671, -1.8326, -2.9671, -3.1416, -2.9671, -0.0873, -2.9671),
    upper_limits=(2.9671, 1.8326, 2.9671, 0.0, 2.9671, 3.8223, 2.9671),
    velocity_limits=(2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61),
    effort_limits=(87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0),
    ee_link="panda_grasptarget",
    gripper_joints=("panda_finger_joint1", "panda_finger_joint2"),
    gripper_opening_m=0.08,
    finger_force_n=40.0,
    home=(0.0, -0.6, 0.0, -2.4, 0.0, 1.8, 0.785),
    reach_m=0.85,
    # Franka's published joint acceleration limits.
    acceleration_limits=(15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0),
))
